"""Serial driver latency: from a report read to its PenSample in the input queue.

A fake ISDV4 tablet thread on a pseudo-terminal sends pen packets at 250 Hz
(the x coordinate carries a sequence number); :class:`SerialPenSource` reads,
decodes and maps them and puts each sample in a bounded queue
(``drivers.queue.SampleQueue`` when present, else a ``deque``). Figures:

* read → queue: ``sample.arrival - sample.time``, from the moment the bytes
  were read (``time.monotonic()``, taken by the driver) to the moment the
  sample was queued (``time.perf_counter()``; both are CLOCK_MONOTONIC on
  Linux). Target: p99 at most 1 ms.
* write → queue: from the fake tablet's ``os.write`` to the queue, which
  adds the pty and the reader thread's wake-up.

The baseline, in the same process, is an empty sink called straight from a
thread woken the same way (a pipe write to a blocked ``os.read``): what any
reader thread pays for its wake-up.

Run: ``.venv/bin/python benchmarks/driver_latency.py [--seconds S] [--rate HZ]``
"""

from __future__ import annotations

import argparse
import os
import statistics
import threading
import time
import tty
from collections import deque

from drivers.mapping import SurfaceMapping
from drivers.sample import PenSample
from drivers.serial import isdv4
from drivers.serial.device import SerialPenSource, SerialTablet

QUERY = isdv4.Isdv4Query(
    x_max=30000, y_max=20000, pressure_max=1023, tilt_x_max=0, tilt_y_max=0, version=1
)


def percentiles(values: list[float]) -> str:
    if len(values) < 2:
        return "too few samples"
    ordered = sorted(values)
    p50 = statistics.median(ordered) * 1000
    p99 = ordered[min(len(ordered) - 1, round(0.99 * (len(ordered) - 1)))] * 1000
    return f"p50 {p50:.3f} ms, p99 {p99:.3f} ms, max {ordered[-1] * 1000:.3f} ms (n={len(values)})"


def baseline(count: int, interval: float) -> list[float]:
    read_end, write_end = os.pipe()
    sent: list[float] = []
    received: list[float] = []

    def reader() -> None:
        for _ in range(count):
            os.read(read_end, 1)
            received.append(time.perf_counter())

    thread = threading.Thread(target=reader)
    thread.start()
    for _ in range(count):
        sent.append(time.perf_counter())
        os.write(write_end, b"x")
        time.sleep(interval)
    thread.join()
    os.close(read_end)
    os.close(write_end)
    return [r - s for s, r in zip(sent, received, strict=True)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=4.0)
    parser.add_argument("--rate", type=float, default=250.0)
    args = parser.parse_args()
    count = int(args.seconds * args.rate)
    interval = 1.0 / args.rate

    master, slave = os.openpty()
    tty.setraw(master)
    tty.setraw(slave)
    path = os.ttyname(slave)
    tablet = SerialTablet(
        protocol="isdv4", port=path, baudrate=38400, name="fake", ranges=QUERY.ranges(), query=QUERY
    )
    try:
        from drivers.queue import SampleQueue  # the loop's bounded queue, when merged

        queue: object = SampleQueue(4096)
        put = queue.put  # type: ignore[attr-defined]
        queue_name = "drivers.queue.SampleQueue"
    except ImportError:
        samples: deque[PenSample] = deque(maxlen=4096)

        def put(sample: PenSample) -> None:
            samples.append(sample.with_arrival(time.perf_counter()))

        queue = samples
        queue_name = "collections.deque"
    arrivals: list[PenSample] = []

    def sink(sample: PenSample) -> None:
        put(sample)
        if queue_name == "collections.deque":
            arrivals.append(samples[-1])
        else:
            arrivals.append(sample.with_arrival(time.perf_counter()))

    # A surface the size of the tablet: x in pixels is the sequence number.
    source = SerialPenSource(
        tablet, SurfaceMapping(QUERY.ranges(), (QUERY.x_max, QUERY.y_max)), silence_timeout=10.0
    )
    source.start(sink)
    time.sleep(0.1)
    written: dict[int, float] = {}
    for sequence in range(count):
        packet = isdv4.encode_pen_packet(sequence % 30000, 10000, 500, tip=True)
        written[sequence % 30000] = time.perf_counter()
        os.write(master, packet)
        time.sleep(interval)
    deadline = time.monotonic() + 2.0
    while len(arrivals) < count and time.monotonic() < deadline:
        time.sleep(0.01)
    source.stop()
    os.close(master)
    os.close(slave)

    read_to_queue = [s.arrival - s.time for s in arrivals]
    write_to_queue = [s.arrival - written[round(s.x)] for s in arrivals]
    wake = baseline(min(count, 500), interval)
    print(f"{len(arrivals)} of {count} packets at {args.rate:.0f} Hz, queue: {queue_name}")
    print(f"read -> queue:   {percentiles(read_to_queue)}   (target p99 <= 1 ms)")
    print(f"write -> queue:  {percentiles(write_to_queue)}")
    print(f"baseline wake-up (pipe -> thread): {percentiles(wake)}")
    p99 = sorted(read_to_queue)[round(0.99 * (len(read_to_queue) - 1))]
    p99_wake = sorted(wake)[round(0.99 * (len(wake) - 1))]
    print(f"ratio read->queue p99 / wake-up p99: x{p99 / p99_wake:.2f}")


if __name__ == "__main__":
    main()
