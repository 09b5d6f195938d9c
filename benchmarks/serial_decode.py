"""ISDV4 and Protocol IV decoding speed: packets per second on one core.

Target: at least 50,000 ISDV4 packets per second (about 200 times what a
250 Hz tablet sends). The baseline, measured in the same process, is the
least any decoder must do: slice a clean stream at fixed 9-byte offsets and
unpack the coordinates into a tuple, with no resynchronisation and no
frame objects. The ratio says what resynchronising and building frames cost.

Run: ``.venv/bin/python benchmarks/serial_decode.py [--packets N]``
"""

from __future__ import annotations

import argparse
import random
import time
from collections.abc import Callable

from drivers.serial import isdv4, protocol4

TARGET = 50_000


def isdv4_stream(count: int, seed: int = 1) -> bytes:
    rng = random.Random(seed)
    return b"".join(
        isdv4.encode_pen_packet(
            rng.randrange(0, 26000), rng.randrange(0, 16000), rng.randrange(0, 1024), tip=True
        )
        for _ in range(count)
    )


def protocol4_stream(count: int, seed: int = 2) -> bytes:
    rng = random.Random(seed)
    return b"".join(
        protocol4.encode_packet(
            rng.randrange(0, 20000), rng.randrange(0, 15000), rng.randrange(0, 256), tip=True
        )
        for _ in range(count)
    )


def baseline(stream: bytes) -> int:
    """Fixed offsets, no checks, tuples: the floor."""
    count = 0
    for start in range(0, len(stream), 9):
        d = stream[start : start + 9]
        _ = (
            (d[1] & 0x7F) << 9 | (d[2] & 0x7F) << 2 | (d[6] & 0x60) >> 5,
            (d[3] & 0x7F) << 9 | (d[4] & 0x7F) << 2 | (d[6] & 0x18) >> 3,
            (d[5] & 0x7F) | (d[6] & 0x07) << 7,
        )
        count += 1
    return count


def chunked(feed: Callable[[bytes, float], list[object]], stream: bytes, chunk: int) -> int:
    count = 0
    for start in range(0, len(stream), chunk):
        count += len(feed(stream[start : start + chunk], 0.0))
    return count


def rate(work: Callable[[], int], repeats: int = 3) -> tuple[float, int]:
    best = float("inf")
    count = 0
    for _ in range(repeats):
        started = time.perf_counter()
        count = work()
        best = min(best, time.perf_counter() - started)
    return count / best, count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--packets", type=int, default=100_000)
    args = parser.parse_args()
    stream = isdv4_stream(args.packets)
    p4 = protocol4_stream(args.packets)

    base, _ = rate(lambda: baseline(stream))
    print(f"baseline (fixed offsets, tuples): {base:12,.0f} packets/s")
    for chunk in (9, 64, 4096, len(stream)):
        label = "whole stream" if chunk == len(stream) else f"{chunk}-byte reads"
        speed, count = rate(lambda chunk=chunk: chunked(isdv4.Isdv4Decoder().feed, stream, chunk))
        assert count == args.packets, count
        print(
            f"ISDV4, {label:>16}: {speed:12,.0f} packets/s   "
            f"x{speed / base:.2f} of baseline, x{speed / TARGET:.1f} of the 50,000/s target"
        )
    garbage = bytes(random.Random(3).randrange(0, 128) for _ in range(9))
    dirty = (
        b"".join(garbage + stream[start : start + 9] for start in range(0, len(stream), 9 * 10))
        + stream
    )
    speed, _ = rate(lambda: chunked(isdv4.Isdv4Decoder().feed, dirty, 64))
    print(f"ISDV4, garbage every 10th packet, 64-byte reads: {speed:12,.0f} packets/s")
    speed, count = rate(lambda: chunked(protocol4.Protocol4Decoder().feed, p4, 64))
    assert count == args.packets, count
    print(f"Protocol IV, 64-byte reads: {speed:12,.0f} packets/s   x{speed / TARGET:.1f} of target")


if __name__ == "__main__":
    main()
