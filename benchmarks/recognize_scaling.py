"""Recognition against the number of strokes: recognize() alone, and the kiosk's worst tick.

Issue 14: one ``recognize()`` took 1.4 s at 300 strokes and 16.8 s at 800
(past the unit's 10 s watchdog), and a cat plus 800 dots needed more than
6 GB. For each stroke count (the example cat plus random short strokes and
dots up to 12, 50, 100, 300, 600, 800 strokes) this prints:

- ``recognize()`` wall time and its peak traced memory (tracemalloc), or
  that it was refused (more than ``kiosk.sketch.recognize.MAX_STROKES``
  strokes: a sentence, exit 3 on the command line);
- a visit through the real kiosk app (:class:`~kiosk.app.visit.KioskApp`
  with the real pipeline) fed those strokes as pen samples at the loop's
  tick rate: the worst tick (samples handled plus one ``update``; wall clock
  and the loop thread's CPU) with the drawing read in line (as headless
  replays do) and in the background (:class:`~kiosk.app.reader.SketchReader`,
  as the live kiosk does), how many ticks took longer than a frame (1/60 s),
  and how many strokes the visit kept (at most
  ``kiosk.app.visit.MAX_VISIT_STROKES``).

Run: ``.venv/bin/python benchmarks/recognize_scaling.py [--counts 12 50 100 300 600 800]``.
Timings depend on the machine's load; compare the columns, not the absolute figures.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

from drivers.sample import PenSample  # noqa: E402
from kiosk.app.pipeline import Pipeline  # noqa: E402
from kiosk.app.visit import KioskApp  # noqa: E402
from kiosk.config import KioskConfig  # noqa: E402
from kiosk.errors import MotionDoodlesError  # noqa: E402
from kiosk.files.drawing import read_drawing  # noqa: E402
from kiosk.sketch.recognize import recognize  # noqa: E402
from kiosk.strokes import Stroke  # noqa: E402

TICK = 1 / 120
FRAME = 1 / 60
SIZE = (1920, 1080)


def drawing(count: int, rng: np.random.Generator) -> list[Stroke]:
    """The example cat, then random short strokes and dots up to ``count`` strokes."""
    cat = read_drawing(REPO / "examples" / "cat.inkml")
    extra = []
    for _ in range(max(0, count - len(cat))):
        start = rng.uniform((0, 0), SIZE)
        points = start + np.cumsum(rng.normal(0, 4, (int(rng.integers(2, 30)), 2)), axis=0)
        extra.append(Stroke.from_points(points))
    return (cat + extra)[:count]


def time_recognize(strokes: list[Stroke]) -> tuple[float, float, str]:
    tracemalloc.start()
    started = time.perf_counter()
    try:
        recognize(strokes)
        outcome = "read"
    except MotionDoodlesError as error:
        outcome = getattr(error, "code", "unusable")
    elapsed = time.perf_counter() - started
    peak = tracemalloc.get_traced_memory()[1] / 1e6
    tracemalloc.stop()
    return elapsed, peak, outcome


def worst_tick(strokes: list[Stroke], background: bool) -> tuple[float, float, int, int]:
    """The worst tick (wall s, loop-thread CPU s), strokes kept, ticks over a frame (wall)."""
    app = KioskApp(
        KioskConfig(),
        SIZE,
        now=0.0,
        pipeline=Pipeline(),
        use_gallery=False,
        background_reading=background,
    )
    now = 0.0
    worst = worst_cpu = 0.0
    over = 0

    def tick(samples: list[PenSample]) -> None:
        nonlocal now, worst, worst_cpu, over
        now += TICK
        started, cpu = time.perf_counter(), time.thread_time()
        for sample in samples:
            app.handle_sample(sample)
        app.update(now, TICK)
        spent = time.perf_counter() - started
        worst = max(worst, spent)
        worst_cpu = max(worst_cpu, time.thread_time() - cpu)
        over += spent > FRAME
        if background:
            time.sleep(TICK / 4)  # a loop sleeps between ticks; the reader runs meanwhile

    tick([])
    for stroke in strokes:
        for index, (x, y) in enumerate(stroke.points.tolist()):
            tick([PenSample(now, x, y, 0.8, True, True, source="bench")] * (index < 1 or 1))
        x, y = stroke.points[-1].tolist()
        tick([PenSample(now, x, y, 0.0, False, True, source="bench")])
        for _ in range(6):  # the pen-up settles; recognition runs
            tick([])
    for _ in range(30):
        tick([])
    if app._reader is not None:
        app._reader.wait(60.0)
        tick([])
        app._reader.close()
    return worst, worst_cpu, len(app.strokes), over


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", type=int, nargs="+", default=[12, 50, 100, 300, 600, 800])
    parser.add_argument("--seed", type=int, default=14)
    args = parser.parse_args()
    import pygame

    pygame.font.init()
    print(
        "strokes  recognize() s  peak MB  outcome         "
        "| in line: worst tick ms (CPU)  > frame | background: worst tick ms (CPU)  > frame | kept"
    )
    for count in args.counts:
        strokes = drawing(count, np.random.default_rng(args.seed))
        elapsed, peak, outcome = time_recognize(strokes)
        line = f"{count:7d}  {elapsed:13.3f}  {peak:7.1f}  {outcome:15s}"
        for background in (False, True):
            worst, cpu, kept, over = worst_tick(strokes, background)
            line += f" | {worst * 1e3:17.1f} ({cpu * 1e3:6.1f})  {over:7d}"
        print(f"{line} | {kept:4d}", flush=True)
    print(f"(frame = {FRAME * 1e3:.1f} ms; tick = {TICK * 1e3:.1f} ms; CPU = the loop thread's)")


if __name__ == "__main__":
    main()
