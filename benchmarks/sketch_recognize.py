"""How well and how fast the recogniser reads synthetic drawings with known answers.

Prints, against the targets of issue 3:

- label accuracy (all twelve labels, facing and annotations right) on
  synthetic cats (target >= 99%), over every proportion and drawing style
  (>= 97%) and on the structure cases (>= 90%);
- the median joint error as a percentage of the torso length (<= 5%);
- the median time to recognise twelve strokes of 300 samples (<= 5 ms on one
  core), with the ratio to a baseline measured in the same process: the
  principal axes alone (:func:`kiosk.sketch.geometry.link_geometries`).

Run: ``.venv/bin/python benchmarks/sketch_recognize.py [--drawings N]``. The
figures are printed as measured, below target or not. Timings depend on the
machine's load; run it on a quiet machine (``taskset -c 0`` pins one core).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kiosk.errors import NotInterpretable
from kiosk.sketch.geometry import link_geometries, resample
from kiosk.sketch.recognize import recognize
from kiosk.strokes import Stroke
from tests.sketch.synthetic import (
    PRESETS,
    STYLES,
    SyntheticDrawing,
    make_drawing,
    random_proportions,
)

Maker = Callable[[np.random.Generator], SyntheticDrawing]


def cats(rng: np.random.Generator) -> SyntheticDrawing:
    """The report's drawing: a cat of varied proportions, lines and ellipses, any order."""
    return make_drawing(
        rng,
        random_proportions(rng, "cat"),
        styles=("line", "ellipse"),
        torso_style=str(rng.choice(["ellipse", "line"])),
        head_style=str(rng.choice(["ellipse", "line"])),
        shuffle=True,
        reverse=True,
        scale=float(rng.uniform(0.4, 2.5)),
        offset=(float(rng.uniform(-500, 2000)), float(rng.uniform(-500, 1500))),
    )


def all_proportions_and_styles(rng: np.random.Generator) -> SyntheticDrawing:
    """Every preset (kitten to horse, dachshund, long-legged, long front legs), every style."""
    preset = str(rng.choice(sorted(PRESETS)))
    return make_drawing(
        rng,
        random_proportions(rng, preset),
        styles=STYLES,
        torso_style=None,
        head_style=None,
        shuffle=True,
        reverse=True,
        tilt=float(rng.uniform(-4, 4)),
        scale=float(rng.uniform(0.4, 2.5)),
        sloppy=float(rng.uniform(0.0, 1.0)),
    )


def structure_cases(rng: np.random.Generator) -> SyntheticDrawing:
    """Annotations at any moment, facing left, tail up, walking stance, and all at once."""
    preset = str(rng.choice(sorted(PRESETS)))
    proportions = random_proportions(rng, preset)
    case = int(rng.integers(0, 5))
    options: dict[str, object] = {"styles": STYLES, "torso_style": None, "head_style": None}
    options["shuffle"] = True
    if case in (0, 4):
        count = int(rng.integers(1, 6))
        kinds = ("ear", "ear", "whisker", "whisker", "eye", "stripe", "stripe")
        options["annotations"] = tuple(str(k) for k in rng.choice(kinds, count))
    if case in (1, 4):
        options["facing"] = "left"
    if case in (2, 4):
        proportions = replace(proportions, tail_angle=float(rng.uniform(75, 105)))
    if case in (3, 4):
        proportions = replace(proportions, lean=float(rng.uniform(10, 22)))
    return make_drawing(rng, proportions, **options)  # type: ignore[arg-type]


def score(maker: Maker, count: int, seed: int) -> tuple[float, list[float], dict[str, int]]:
    """Fraction read entirely right, joint errors (fraction of torso length), failures."""
    rng = np.random.default_rng(seed)
    right = 0
    errors: list[float] = []
    failures: dict[str, int] = {}
    for _ in range(count):
        drawing = maker(rng)
        try:
            character = recognize(drawing.strokes)
        except NotInterpretable as error:
            failures[error.code] = failures.get(error.code, 0) + 1
            continue
        if (
            character.parts == drawing.parts
            and character.facing == drawing.facing
            and character.annotations == drawing.annotations
        ):
            right += 1
            distance = np.linalg.norm(character.joints - drawing.joints, axis=1)
            errors.extend(distance / drawing.torso_length)
        else:
            failures["wrong labels"] = failures.get("wrong labels", 0) + 1
    return right / count, errors, failures


def median_time(function: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Median wall-clock and CPU seconds of one call (CPU time ignores a busy machine's waits)."""
    for _ in range(5):
        function()
    walls, cpus = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        function()
        cpus.append(time.process_time() - start_cpu)
        walls.append(time.perf_counter() - start)
    return float(np.median(walls)), float(np.median(cpus))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--drawings", type=int, default=300, help="drawings per batch")
    parser.add_argument("--repeats", type=int, default=300, help="timed recognitions")
    args = parser.parse_args()

    print(f"sketch recognition, {args.drawings} synthetic drawings per batch")
    all_errors: list[float] = []
    for name, maker, target, seed in (
        ("synthetic cats", cats, 0.99, 1),
        ("all proportions and styles", all_proportions_and_styles, 0.97, 2),
        ("structure cases", structure_cases, 0.90, 3),
    ):
        accuracy, errors, failures = score(maker, args.drawings, seed)
        all_errors.extend(errors)
        verdict = "ok" if accuracy >= target else "BELOW TARGET"
        extra = f"  ({', '.join(f'{k}: {v}' for k, v in sorted(failures.items()))})"
        print(
            f"  labels all right, {name:<28} {100 * accuracy:6.2f} %"
            f"   target >= {100 * target:.0f} %  {verdict}{extra if failures else ''}"
        )
    joint_error = 100 * float(np.median(all_errors))
    print(
        f"  median joint error                     {joint_error:6.2f} % of torso length"
        f"   target <= 5 %  {'ok' if joint_error <= 5 else 'BELOW TARGET'}"
    )
    p90 = 100 * float(np.percentile(all_errors, 90))
    print(f"  90th percentile joint error            {p90:6.2f} % of torso length")

    rng = np.random.default_rng(4)
    drawing = make_drawing(rng, styles=("line", "ellipse"))
    strokes = [
        Stroke.from_points(resample(s.points, 300), np.arange(300) / 200.0) for s in drawing.strokes
    ]
    wall, cpu = median_time(lambda: recognize(strokes), args.repeats)
    baseline_wall, baseline_cpu = median_time(lambda: link_geometries(strokes), args.repeats)
    for label, value, base in (
        ("wall clock", wall, baseline_wall),
        ("CPU time", cpu, baseline_cpu),
    ):
        print(
            f"  median recognition, 12 x 300 samples, {label:<10} {1000 * value:6.2f} ms"
            f"   target <= 5 ms  {'ok' if value <= 0.005 else 'BELOW TARGET'}"
            f"   (principal axes alone {1000 * base:.2f} ms, ratio {value / base:.1f})"
        )


if __name__ == "__main__":
    main()
