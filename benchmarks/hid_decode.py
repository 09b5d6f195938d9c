"""HID report decoding speed: reports per second for every parser, on one core.

Target (issue 6): at least 50,000 reports a second per parser, about 200 times
what a 250 Hz tablet sends. Each parser decodes the pen reports of a real
recording (``tests/data/hid``) or, for UC-Logic, reports synthesised from the
documented layout. The baseline, measured in the same process on the same
reports, is the least any decoder must do: one ``int.from_bytes`` of the
report and one tuple of three shifted fields, with no object built; the ratio
says how many such plain loops one parser's decode costs.

Run: ``.venv/bin/python benchmarks/hid_decode.py [--seconds 1.0]``.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from collections.abc import Callable
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from drivers.hid.descriptor import parse_report_descriptor  # noqa: E402
from drivers.hid.digitizer import DigitizerParser  # noqa: E402
from drivers.hid.parsers import ReportParser, build_parser  # noqa: E402
from drivers.hid.profiles import default_profiles  # noqa: E402
from drivers.hidrecorder import parse_hid_recording  # noqa: E402
from drivers.raw import AxisRanges  # noqa: E402

TARGET = 50_000


DATA = REPO / "tests" / "data"


def recorded_reports(name: str, report_id: int) -> tuple[bytes, list[bytes]]:
    with (DATA / "hid" / name).open() as handle:
        interfaces = parse_hid_recording(handle)
    for interface in interfaces:
        reports = [r for _, r in interface.reports if r and r[0] == report_id]
        if reports:
            return interface.descriptor, reports
    raise SystemExit(f"{name}: no reports with id {report_id}")


def synthetic_uclogic_v2(count: int) -> list[bytes]:
    generator = random.Random(6)
    reports = []
    for _ in range(count):
        x, y, pressure = (
            generator.randrange(1 << 17),
            generator.randrange(1 << 17),
            generator.randrange(8192),
        )
        reports.append(
            bytes(
                [
                    8,
                    0x81,
                    x & 255,
                    x >> 8 & 255,
                    y & 255,
                    y >> 8 & 255,
                    pressure & 255,
                    pressure >> 8,
                    x >> 16,
                    y >> 16,
                    5,
                    250,
                ]
            )
        )
    return reports


def rate(decode: Callable[[bytes, float], object], reports: list[bytes], seconds: float) -> float:
    """Reports per second, best of three runs of about ``seconds`` / 3 each."""
    best = 0.0
    for _ in range(3):
        done = 0
        start = time.perf_counter()
        deadline = start + seconds / 3
        while time.perf_counter() < deadline:
            for report in reports:
                decode(report, 0.0)
            done += len(reports)
        best = max(best, done / (time.perf_counter() - start))
    return best


def baseline(report: bytes, time_stamp: float) -> object:
    number = int.from_bytes(report, "little")
    return (number >> 16) & 0xFFFF, (number >> 32) & 0xFFFF, (number >> 48) & 0xFFFF


def main() -> int:
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--seconds", type=float, default=1.5, help="time per parser")
    seconds = options.parse_args().seconds
    profiles = {p.product_id: p for p in default_profiles() if p.vendor_id == 0x056A}
    cases: list[tuple[str, ReportParser, list[bytes]]] = []
    descriptor, reports = recorded_reports("n-trig_1b96_1000.hid", 1)
    cases.append(
        (
            "generic-digitizer (N-trig pen)",
            DigitizerParser(parse_report_descriptor(descriptor)),
            reports,
        )
    )
    _, reports = recorded_reports("Wacom_Intuos_S_056a_030E.hid", 2)
    cases.append(
        (
            "wacom-bamboo (Intuos S)",
            build_parser("wacom-bamboo", ranges=profiles[0x030E].ranges),
            reports,
        )
    )
    _, reports = recorded_reports("Wacom_Bamboo_Pen_056a_00D4.hid", 2)
    cases.append(
        (
            "wacom-bamboo (Bamboo Pen)",
            build_parser("wacom-bamboo", ranges=profiles[0x00D4].ranges),
            reports,
        )
    )
    _, reports = recorded_reports("Wacom_Intuos_Pro_S_056a_0314.hid", 2)
    cases.append(
        (
            "wacom-intuos (Intuos Pro S)",
            build_parser("wacom-intuos", ranges=profiles[0x0314].ranges),
            reports,
        )
    )
    cases.append(
        (
            "uclogic-v2 (synthesised)",
            build_parser("uclogic-v2", ranges=AxisRanges(0, 1 << 17, 0, 1 << 17, 8191)),
            synthetic_uclogic_v2(2000),
        )
    )
    print(f"HID report decoding, one core, target >= {TARGET:,} reports/s per parser")
    print(f"{'parser':34} {'reports/s':>12} {'baseline/s':>12} {'cost ratio':>10}  target")
    failed = False
    for label, parser, reports in cases:
        measured = rate(parser.decode, reports, seconds)
        plain = rate(baseline, reports, seconds)
        ok = measured >= TARGET
        failed |= not ok
        verdict = "ok" if ok else "MISSED"
        print(f"{label:34} {measured:12,.0f} {plain:12,.0f} {plain / measured:10.1f}  {verdict}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
