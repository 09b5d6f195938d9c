"""Read and write throughput of InkML and of the session recording.

Prints points per second and MB per second for a drawing of 12 strokes of
300 points (the kiosk's largest character), for each InkML encoding and for
the session recording, and ratios against a baseline measured in this
process: ElementTree parsing the same document plus ``numpy`` turning its
explicit trace text into floats (the least any InkML reader must do).
Times are the best CPU time (``time.process_time``) of the repeats.

Run: ``.venv/bin/python benchmarks/files_inkml.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import io
import tempfile
import time
import xml.etree.ElementTree as ElementTree
from collections.abc import Callable
from pathlib import Path

import numpy as np

from kiosk.files.inkml import read_inkml, write_inkml
from kiosk.files.session import SessionWriter, read_session, samples_from_strokes
from kiosk.strokes import Stroke


def drawing(strokes: int = 12, points: int = 300) -> list[Stroke]:
    rng = np.random.default_rng(1)
    result = []
    t = 0.0
    for _ in range(strokes):
        steps = rng.normal(0, 3, size=(points, 2)).cumsum(axis=0) + rng.uniform(200, 1700, 2)
        times = t + np.arange(points) * 0.005
        t = float(times[-1]) + 0.4
        result.append(Stroke(steps, times, rng.uniform(0.2, 1.0, points)))
    return result


def best_of(repeat: int, action: Callable[[], object]) -> float:
    """The least CPU time of ``repeat`` runs (CPU, so other busy processes barely matter)."""
    best = float("inf")
    for _ in range(repeat):
        start = time.process_time()
        action()
        best = min(best, time.process_time() - start)
    return best


def baseline_read(data: bytes) -> None:
    root = ElementTree.fromstring(data)
    for trace in root.iter("{http://www.w3.org/2003/InkML}trace"):
        text = trace.text or ""
        np.array([p.split() for p in text.split(",")], dtype=np.float64)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    strokes = drawing()
    points = sum(len(s) for s in strokes)
    print(f"drawing: {len(strokes)} strokes, {points} points; best of {args.repeat}")

    explicit = io.BytesIO()
    write_inkml(strokes, explicit)
    baseline = best_of(args.repeat, lambda: baseline_read(explicit.getvalue()))
    print(
        f"  baseline ElementTree + numpy read: {baseline * 1e3:7.2f} ms"
        f"  {points / baseline / 1e6:6.2f} Mpoints/s"
    )

    for encoding in ("explicit", "difference"):
        buffer = io.BytesIO()
        write_inkml(strokes, buffer, encoding=encoding)  # type: ignore[arg-type]
        data = buffer.getvalue()
        megabytes = len(data) / 1e6
        write = best_of(
            args.repeat,
            lambda encoding=encoding: write_inkml(strokes, io.BytesIO(), encoding=encoding),  # type: ignore[misc]
        )
        read = best_of(args.repeat, lambda data=data: read_inkml(data))  # type: ignore[misc]
        print(
            f"  InkML {encoding:10s} {len(data) / 1024:7.1f} KiB"
            f"  write {write * 1e3:7.2f} ms ({points / write / 1e6:5.2f} Mpoints/s, "
            f"{megabytes / write:5.1f} MB/s)"
            f"  read {read * 1e3:7.2f} ms ({points / read / 1e6:5.2f} Mpoints/s, "
            f"{megabytes / read:5.1f} MB/s)  read/baseline {read / baseline:5.2f}x"
        )

    samples = samples_from_strokes(strokes)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "session.jsonl"

        def write_session_file() -> None:
            with SessionWriter(path, {"name": "benchmark"}, (1920, 1080)) as writer:
                for sample in samples:
                    writer.sample(sample)

        write = best_of(args.repeat, write_session_file)
        size = path.stat().st_size / 1e6
        read = best_of(args.repeat, lambda: read_session(path))
        segment = best_of(args.repeat, lambda: read_session(path).strokes())
        print(
            f"  session JSONL     {size * 1e3 / 1.024:7.1f} KiB"
            f"  write {write * 1e3:7.2f} ms ({len(samples) / write / 1e3:5.0f} ksamples/s, "
            f"{write / len(samples) * 1e6:5.2f} us/sample)"
            f"  read {read * 1e3:7.2f} ms ({len(samples) / read / 1e3:5.0f} ksamples/s)"
            f"  read+strokes {segment * 1e3:7.2f} ms"
        )


if __name__ == "__main__":
    main()
