"""Recognition against the number of strokes: recognize() alone, and the kiosk's worst tick.

Issue 14: one ``recognize()`` took 1.4 s at 300 strokes and 16.8 s at 800
(past the unit's 10 s watchdog), and a cat plus 800 dots needed more than
6 GB. For each stroke count (the example cat plus random short strokes and
dots up to 12, 50, 100, 300, 600, 800 strokes) this prints:

- ``recognize()`` wall time and its peak traced memory (tracemalloc), or
  that it was refused (more than ``kiosk.sketch.recognize.MAX_STROKES``
  strokes: a sentence, exit 3 on the command line);
- a pen-up's reading as the kiosk does it (``describe_progress``, then
  ``recognize`` when that found no animal): wall time and peak memory; the
  contact table is kept between the two (``kiosk.sketch.geometry``), so
  this is less than twice ``recognize()``;
- the contact table alone (``kiosk.sketch.geometry.contact_table``, dense in
  blocks of links) against its sample-to-link distances computed with one
  ``scipy.spatial.cKDTree`` per link (exact too, ``M log M`` instead of
  ``M^2`` per pair of links): the table holds every distance of every sample
  to every link, which the labeller reads for far links too, so no exact
  table is sub-quadratic in strokes, and with 32 samples a link the trees
  lose to the dense blocks;
- a visit through the real kiosk app (:class:`~kiosk.app.visit.KioskApp`
  with the real pipeline) fed those strokes as pen samples at the loop's
  tick rate: the worst tick (samples handled plus one ``update``; wall clock
  and the loop thread's CPU) with the drawing read in line (as headless
  replays do) and in the background (:class:`~kiosk.app.reader.SketchReader`,
  as the live kiosk does), how many ticks took longer than a frame (1/60 s),
  and how many strokes the visit kept (at most
  ``kiosk.app.visit.MAX_VISIT_STROKES``).

Run: ``.venv/bin/python benchmarks/recognize_scaling.py [--counts 12 50 100 300 600 800]
[--no-visit]`` (``--no-visit``: recognition only, without the kiosk's ticks).
Timings depend on the machine's load; compare the columns, not the absolute figures.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
import tracemalloc
from collections.abc import Callable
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
from kiosk.sketch.progress import describe_progress  # noqa: E402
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


def _forget() -> None:
    """Drop kept contact tables, so that each figure computes its own."""
    from kiosk.sketch import geometry

    forget = getattr(geometry, "forget_contacts", None)  # absent before issue 14's cache
    if forget is not None:
        forget()


def _measured(job: Callable[[], object]) -> tuple[float, float]:
    """``job``'s wall time (untraced: tracemalloc slows Python code several times) and its
    peak traced memory in MB (a second run, traced), each from no kept contact table."""
    _forget()
    started = time.perf_counter()
    job()
    elapsed = time.perf_counter() - started
    _forget()
    tracemalloc.start()
    job()
    peak = tracemalloc.get_traced_memory()[1] / 1e6
    tracemalloc.stop()
    return elapsed, peak


def time_recognize(strokes: list[Stroke]) -> tuple[float, float, str]:
    outcome = "read"

    def job() -> None:
        nonlocal outcome
        try:
            recognize(strokes)
        except MotionDoodlesError as error:
            outcome = getattr(error, "code", "unusable")

    elapsed, peak = _measured(job)
    return elapsed, peak, outcome


def time_reading(strokes: list[Stroke]) -> tuple[float, float]:
    """A pen-up's reading, as ``KioskApp._read`` does it: the progress, then recognition."""

    def job() -> None:
        progress = describe_progress(strokes)
        if progress.character is None and len(strokes) >= 12:
            with contextlib.suppress(MotionDoodlesError):
                recognize(strokes)

    return _measured(job)


def time_tables(strokes: list[Stroke]) -> tuple[float, float]:
    """Seconds for the contact table (dense, in blocks) and for its distances by cKDTree."""
    from scipy.spatial import cKDTree

    from kiosk.sketch.geometry import contact_table, link_geometries

    links = link_geometries(strokes)
    _forget()
    started = time.perf_counter()
    table = contact_table(links)
    dense = time.perf_counter() - started
    started = time.perf_counter()
    flat = np.concatenate([link.samples for link in links])
    by_tree = np.stack([cKDTree(link.samples).query(flat)[0] for link in links], axis=-1)
    trees = time.perf_counter() - started
    # The same numbers where no closed stroke's area replaces them (the table's own rule).
    open_links = [not link.area_like for link in links]
    expected = table.point_distance[:, :, open_links].reshape(-1, sum(open_links))
    assert np.allclose(by_tree[:, open_links], expected, rtol=0, atol=1e-9)
    return dense, trees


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
    parser.add_argument("--no-visit", action="store_true", help="recognition only, no ticks")
    args = parser.parse_args()
    import pygame

    pygame.font.init()
    header = (
        "strokes  recognize() s  peak MB  outcome         | reading s  peak MB | table s  cKDTree s"
    )
    if not args.no_visit:
        header += (
            " | in line: worst tick ms (CPU)  > frame"
            " | background: worst tick ms (CPU)  > frame | kept"
        )
    print(header)
    for count in args.counts:
        strokes = drawing(count, np.random.default_rng(args.seed))
        elapsed, peak, outcome = time_recognize(strokes)
        reading, reading_peak = time_reading(strokes)
        line = f"{count:7d}  {elapsed:13.3f}  {peak:7.1f}  {outcome:15s}"
        line += f" | {reading:9.3f}  {reading_peak:7.1f}"
        dense, trees = time_tables(strokes)
        line += f" | {dense:7.3f}  {trees:9.3f}"
        if args.no_visit:
            print(line, flush=True)
            continue
        for background in (False, True):
            worst, cpu, kept, over = worst_tick(strokes, background)
            line += f" | {worst * 1e3:17.1f} ({cpu * 1e3:6.1f})  {over:7d}"
        print(f"{line} | {kept:4d}", flush=True)
    print(f"(frame = {FRAME * 1e3:.1f} ms; tick = {TICK * 1e3:.1f} ms; CPU = the loop thread's)")


if __name__ == "__main__":
    main()
