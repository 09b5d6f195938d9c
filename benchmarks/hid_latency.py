"""HID reader-thread latency: from a report's read to its sample reaching the sink.

Target (issue 6): at most 1 ms at p99 from the report read to its sample in
the loop's queue. A fake hidapi device hands out the N-trig pen reports of
``tests/data/hid`` at about 250 Hz (the reader blocks in ``read`` between
them, as with a real tablet); :class:`drivers.hid.device.HidPenSource`
timestamps each at read with ``time.perf_counter`` and the sink records when
the mapped sample arrives. The baseline, in the same process, is the same
thread doing nothing but reading and handing over the raw report.

Run: ``.venv/bin/python benchmarks/hid_latency.py [--reports 1500]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import threading
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from drivers.hid.descriptor import parse_report_descriptor  # noqa: E402
from drivers.hid.device import HidPenSource  # noqa: E402
from drivers.hid.digitizer import DigitizerParser  # noqa: E402
from drivers.hidrecorder import parse_hid_recording  # noqa: E402
from drivers.mapping import mapping_factory  # noqa: E402
from drivers.sample import PenSample  # noqa: E402


class PacedDevice:
    """Returns one report every ``interval`` seconds, then unplugs (OSError)."""

    def __init__(self, reports: list[bytes], interval: float) -> None:
        self._reports = list(reports)
        self._interval = interval
        self._next = time.perf_counter()

    def read(self, size: int, timeout_ms: int = 0) -> list[int]:
        if not self._reports:
            raise OSError("unplugged")
        self._next += self._interval
        delay = self._next - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        return list(self._reports.pop(0))

    def close(self) -> None:
        pass


def percentiles(values: list[float]) -> tuple[float, float, float]:
    ordered = sorted(values)
    cut = statistics.quantiles(ordered, n=100)
    return cut[49] * 1000, cut[98] * 1000, ordered[-1] * 1000


def run_source(reports: list[bytes], descriptor: bytes, interval: float) -> list[float]:
    latencies: list[float] = []

    def put(sample: PenSample) -> None:
        latencies.append(time.perf_counter() - sample.time)

    device = PacedDevice(reports, interval)
    source = HidPenSource(
        name="N-trig",
        opener=lambda: device,
        parser=DigitizerParser(parse_report_descriptor(descriptor)),
        mapping_factory=mapping_factory((1920.0, 1080.0)),
        clock=time.perf_counter,
    )
    source.start(put)
    assert source._thread is not None
    source._thread.join()
    return latencies


def run_baseline(reports: list[bytes], interval: float) -> list[float]:
    latencies: list[float] = []
    device: Any = PacedDevice(reports, interval)

    def loop() -> None:
        try:
            while True:
                data = device.read(64, 100)
                read_at = time.perf_counter()
                bytes(data)
                latencies.append(time.perf_counter() - read_at)
        except OSError:
            pass

    thread = threading.Thread(target=loop)
    thread.start()
    thread.join()
    return latencies


def main() -> int:
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--reports", type=int, default=1500, help="reports to send")
    options.add_argument("--rate", type=float, default=250.0, help="reports per second")
    arguments = options.parse_args()
    path = REPO / "tests" / "data" / "hid" / "n-trig_1b96_1000.hid"
    with path.open() as handle:
        (interface,) = parse_hid_recording(handle)
    pen = [r for _, r in interface.reports if r[0] == 1]
    reports = (pen * (arguments.reports // len(pen) + 1))[: arguments.reports]
    interval = 1.0 / arguments.rate
    measured = run_source(reports, interface.descriptor, interval)
    plain = run_baseline(reports, interval)
    p50, p99, worst = percentiles(measured)
    b50, b99, bworst = percentiles(plain)
    print(f"HID read -> sample in sink, {len(measured)} samples at {arguments.rate:.0f} Hz")
    print(f"  HidPenSource: p50 {p50:.3f} ms  p99 {p99:.3f} ms  max {worst:.3f} ms")
    print(f"  baseline (read, pass bytes): p50 {b50:.3f} ms  p99 {b99:.3f} ms  max {bworst:.3f} ms")
    verdict = "ok" if p99 <= 1.0 else "MISSED"
    print(f"  p99 ratio to baseline: {p99 / b99:.1f}; target p99 <= 1 ms: {verdict}")
    return 0 if p99 <= 1.0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
