"""HID report decoding speed: reports per second for every parser, on one core.

Target (issue 6): at least 50,000 reports a second per parser, about 200 times
what a 250 Hz tablet sends. Each parser decodes the pen reports of a real
recording (``tests/data/hid``) or, for the formats no recording here holds
(UC-Logic, UGEE v2, the early Wacom formats, Wacom's report 0x10), reports
synthesised from the wire format in the parser's docstring. The baseline,
measured in the same process on the same reports, is the least any decoder
must do: one ``int.from_bytes`` of the report and one tuple of three shifted
fields, with no object built; the ratio says how many such plain loops one
parser's decode costs.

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


def synthetic(make: Callable[[random.Random], bytes], count: int = 2000) -> list[bytes]:
    generator = random.Random(12)
    return [make(generator) for _ in range(count)]


def _le(value: int, size: int = 2) -> bytes:
    return value.to_bytes(size, "little")


def _graphire(g: random.Random, report_id: int = 2) -> bytes:
    pressure = g.randrange(512)
    return bytes([report_id, 0x81, *_le(g.randrange(16704)), *_le(g.randrange(12064))]) + bytes(
        [pressure & 255, pressure >> 8]
    )


def _dtus(g: random.Random) -> bytes:
    x, y, pressure = g.randrange(22096), g.randrange(13960), g.randrange(512)
    return (
        bytes([0x11, 0x90 | pressure >> 8, pressure & 255])
        + x.to_bytes(2, "big")
        + (y.to_bytes(2, "big") + bytes(4))
    )


def _ugee(g: random.Random) -> bytes:
    return bytes([2, 0xA1, *_le(g.randrange(50800)), *_le(g.randrange(31750))]) + (
        _le(g.randrange(8192)) + bytes([5, 250])
    )


#: A pen on Wacom's vendor page (report 0x10), as in tests/drivers/hid/test_wacom_generic.py.
WACOM_VENDOR_PEN = bytes.fromhex(
    "06 0d ff 09 02 a1 01 85 10 09 20 a1 00 09 42 09 44 09 5a 09 3c 09 45 09 32"
    " 15 00 25 01 75 01 95 06 81 02 95 02 81 03 0a 30 01 27 00 af 00 00 75 18 95 01 81 02"
    " 0a 31 01 27 a0 73 00 00 75 18 95 01 81 02 09 30 26 ff 1f 75 10 95 01 81 02 c0 c0"
)


def _wacom_0x10(g: random.Random) -> bytes:
    return (
        bytes([0x10, 0x21])
        + _le(g.randrange(44800), 3)
        + _le(g.randrange(29600), 3)
        + (_le(g.randrange(8192)))
    )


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
    small = AxisRanges(0, 16704, 0, 12064, 511)
    cases += [
        ("wacom-graphire (synthesised)", build_parser("wacom-graphire", ranges=small),
         synthetic(_graphire)),
        ("wacom-graphire-bt (synthesised)", build_parser("wacom-graphire-bt", ranges=small),
         synthetic(lambda g: _graphire(g, 3) + b"\x00")),
        ("wacom-dtu (synthesised)", build_parser("wacom-dtu", ranges=small),
         synthetic(lambda g: bytes([2, 0x21]) + _graphire(g)[2:])),
        ("wacom-dtus (synthesised)", build_parser("wacom-dtus", ranges=small), synthetic(_dtus)),
        ("wacom-pl (synthesised)", build_parser("wacom-pl", ranges=small),
         synthetic(lambda g: bytes([2, 0x40, g.randrange(128), g.randrange(128), 0x08,
                                    g.randrange(128), g.randrange(128), g.randrange(256)]))),
        ("wacom-ptu (synthesised)", build_parser("wacom-ptu", ranges=small),
         synthetic(lambda g: bytes([2, 0x21]) + _graphire(g)[2:])),
        ("wacom-penpartner (synthesised)", build_parser("wacom-penpartner", ranges=small),
         synthetic(lambda g: bytes([1, *_le(g.randrange(5040)), *_le(g.randrange(3780)), 0x80,
                                    g.randrange(256)]))),
        ("wacom-generic 0x10 (synthesised)",
         build_parser("wacom-generic", descriptor=WACOM_VENDOR_PEN), synthetic(_wacom_0x10)),
        ("uclogic-v1 (synthesised)", build_parser("uclogic-v1", ranges=small),
         synthetic(lambda g: bytes([7, 0x81]) + _graphire(g)[2:6] + _le(g.randrange(1024)))),
        ("ugee-v2 (synthesised)", build_parser("ugee-v2", ranges=small), synthetic(_ugee)),
    ]  # fmt: skip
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
