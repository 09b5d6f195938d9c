"""Doodle interpretation: segment-type accuracy, jump apex and foothold errors, speed.

Run: ``.venv/bin/python benchmarks/doodle_interpret.py [--doodles 500]``.

Targets (issue 4): the right segment types in the right order on at least
98% of synthetic doodles; jump apex within 5% of the arc's height;
footholds within 3% of the torso length; a 5 s doodle interpreted in at
most 5 ms median. The speed is also given as a ratio against a baseline
measured in the same process (resampling and smoothing the same doodle, the
least any reading must do), so a slower machine does not hide a regression.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.interpret import read
from kiosk.doodle.path import prepare_path
from kiosk.errors import NotInterpretable
from tests.characters import make_cat
from tests.doodle.synthetic import DoodleBuilder, random_doodle


def accuracy(count: int, **drawing: Any) -> tuple[float, list[float], list[float], list[int]]:
    """Share of doodles read right, jump apex and foothold errors, the seeds read wrong."""
    cat = make_cat()
    correct = 0
    apex_errors: list[float] = []
    foothold_errors: list[float] = []
    wrong: list[int] = []
    for seed in range(count):
        doodle = random_doodle(seed, **drawing)
        try:
            segments = read(doodle.strokes, cat).segments
        except NotInterpretable:
            segments = ()
        types = [s.type for s in segments]
        if types != doodle.types:
            wrong.append(seed)
            continue
        correct += 1
        for got, want in zip(segments, doodle.expected, strict=True):
            if want.type == "jump" and got.apex_height is not None and want.apex_height:
                apex_errors.append(abs(got.apex_height - want.apex_height) / want.apex_height)
            if want.type in ("trot", "gallop") and len(got.footholds) == len(want.footholds):
                foothold_errors += [
                    abs(a - b) / cat.torso_length
                    for a, b in zip(got.footholds, want.footholds, strict=True)
                ]
            elif want.type in ("trot", "gallop"):
                foothold_errors.append(float("inf"))
    return correct / count, apex_errors, foothold_errors, wrong


#: Harder drawing conditions than the default (1.5 px jitter, 200 Hz, 400-800 px/s).
ROBUSTNESS: dict[str, dict[str, Any]] = {
    "irregular arcs (+-15%, tops off centre)": {"irregular": 0.15},
    "jitter 3 px": {"jitter": 3.0},
    "jitter 5 px": {"jitter": 5.0},
    "sampled at 133 Hz": {"rate": 133.0},
    "sampled at 60 Hz": {"rate": 60.0},
    "slow pen, 250-400 px/s": {"speed": (250.0, 400.0)},
    "fast pen, 800-1500 px/s": {"speed": (800.0, 1500.0)},
}


def five_second_doodle() -> list:
    builder = DoodleBuilder(jitter=1.5, speed=600.0)
    builder.trot(steps=3).jump().walk(steps=2).sit().trot(steps=2)
    doodle = builder.build()
    return doodle.strokes


def long_doodle() -> list:
    """About 30 s: what the kiosk re-reads while a slow visitor is still drawing."""
    builder = DoodleBuilder(jitter=1.5, speed=300.0)
    for _ in range(3):
        builder.trot(steps=3).jump().walk(steps=2).stand(0.6).sit().gallop(steps=2)
    return builder.build().strokes


def speed(repeats: int, strokes: list | None = None) -> tuple[float, float, float]:
    cat = make_cat()
    strokes = five_second_doodle() if strokes is None else strokes
    context = DoodleContext.from_character(cat)
    read(strokes, cat)
    timings, baseline = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        read(strokes, cat)
        timings.append(time.perf_counter() - start)
        start = time.perf_counter()
        prepare_path(strokes, context)
        baseline.append(time.perf_counter() - start)
    duration = float(strokes[-1].times[-1] - strokes[0].times[0])
    return duration, statistics.median(timings), statistics.median(baseline)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--doodles", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=200)
    args = parser.parse_args()
    rate, apex, feet, wrong = accuracy(args.doodles)
    print(f"segment types right: {rate:.1%} of {args.doodles} synthetic doodles (target >= 98%)")
    if wrong:
        print(f"  wrong seeds (first 10): {wrong[:10]}")
    if apex:
        print(
            f"jump apex error: median {np.median(apex):.2%}, max {max(apex):.2%} of the arc height "
            f"over {len(apex)} jumps (target <= 5%)"
        )
    if feet:
        print(
            f"foothold error: median {np.median(feet):.2%}, 99th percentile "
            f"{np.percentile(feet, 99):.2%}, max {max(feet):.2%} of the torso length over "
            f"{len(feet)} footholds (target <= 3%)"
        )
    print("robustness (200 doodles each: types right; apex, foothold error max):")
    for label, drawing in ROBUSTNESS.items():
        share, apex, feet, _ = accuracy(200, **drawing)
        print(
            f"  {label:<40} {share:6.1%}   apex {max(apex, default=0):.2%}"
            f"   footholds {max(feet, default=0):.2%}"
        )
    duration, median, baseline = speed(args.repeats)
    print(
        f"interpret a {duration:.1f} s doodle: median {median * 1000:.2f} ms (target <= 5 ms); "
        f"{median / baseline:.1f}x the resample-and-smooth baseline ({baseline * 1000:.2f} ms)"
    )
    duration, median, _ = speed(max(10, args.repeats // 10), long_doodle())
    print(f"interpret a {duration:.0f} s doodle: median {median * 1000:.2f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
