"""Generated hostile visits (issue 14): session recordings a replay must play to the end.

Three reproducer classes, each a whole visit as the kiosk records it
(``docs/contract.md``, session recordings): a character phase, then a motion
phase with a short doodle.

- :func:`random_visit`: hundreds of random short strokes and dots all over
  the surface, drawn at a visitor's pace (0.2-1.5 s between strokes);
- :func:`out_of_order_visit`: a drawing whose timestamps step backwards
  (shuffled within each stroke, strokes starting before the previous ended)
  and jump by hours;
- :func:`huge_coordinate_visit`: strokes at coordinates from 1e6 to 1e300
  (once a SIGSEGV inside pygame's drawing).

Same seed, same file. Used by ``tests/app/test_hostile_replay.py`` (small
sizes) and ``benchmarks/replay_hostile.py`` (the full sizes).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

__all__ = [
    "CANVAS",
    "SURFACE",
    "huge_coordinate_visit",
    "out_of_order_visit",
    "random_visit",
    "write_visit",
]

#: The surface the visits are recorded on (the kiosk's default).
SURFACE = (1920, 1080)


def _header(surface: tuple[int, int]) -> str:
    return json.dumps(
        {
            "format": "motion-doodles-session",
            "version": 1,
            "device": {"name": "hostile visit"},
            "surface": {"width": surface[0], "height": surface[1]},
        }
    )


def _sample(t: float, x: float, y: float, pressure: float, down: bool) -> str:
    return json.dumps({"s": [round(t, 6), round(x, 2), round(y, 2), pressure, int(down), 1]})


def _stroke(points: np.ndarray, times: np.ndarray) -> list[str]:
    """A stroke's lines: tip-down samples at ``(K, 2)`` points and ``(K,)`` times, then pen-up."""
    lines = [
        _sample(float(t), float(x), float(y), 0.6, True)
        for (x, y), t in zip(points, times, strict=True)
    ]
    lines.append(_sample(float(times[-1]) + 0.005, *map(float, points[-1]), 0.0, False))
    return lines


def _doodle(start: float, surface: tuple[int, int]) -> list[str]:
    """The motion phase: a mark, then one walking arc along the bottom of the surface."""
    t = np.linspace(0.0, 1.0, 60)
    width, height = surface
    points = np.stack(
        [width * (0.15 + 0.5 * t), height * (0.83 - 0.11 * np.abs(np.sin(np.pi * 2 * t)))], axis=1
    )
    return [json.dumps({"phase": "motion", "t": start}), *_stroke(points, start + 0.3 + t)]


def _visit(strokes: list[list[str]], end: float, surface: tuple[int, int]) -> str:
    lines = [_header(surface), json.dumps({"phase": "character", "t": 0.0})]
    for stroke in strokes:
        lines.extend(stroke)
    lines.extend(_doodle(end + 1.0, surface))
    return "\n".join(lines) + "\n"


#: Where random strokes start, as fractions of the surface: the canvas, clear of the
#: buttons below it, the checklist beside it and the hidden corner.
CANVAS = ((0.03, 0.12), (0.77, 0.84))


def random_visit(count: int, seed: int = 14, surface: tuple[int, int] = SURFACE) -> str:
    """A visit of ``count`` random short strokes and dots on the canvas, at a visitor's pace."""
    rng = np.random.default_rng(seed)
    strokes = []
    clock = 0.2
    size_xy = np.array(surface, dtype=float)
    low, high = np.array(CANVAS[0]) * size_xy, np.array(CANVAS[1]) * size_xy
    step = 6.0 * size_xy[0] / SURFACE[0]
    for _ in range(count):
        size = int(rng.integers(1, 30))
        start = rng.uniform(low, high)
        points = np.clip(start + np.cumsum(rng.normal(0, step, (size, 2)), axis=0), low, high)
        times = clock + np.arange(size) * 0.01
        strokes.append(_stroke(points, times))
        clock = float(times[-1]) + float(rng.uniform(0.2, 1.5))
    return _visit(strokes, clock, surface)


def out_of_order_visit(count: int, seed: int = 15, surface: tuple[int, int] = SURFACE) -> str:
    """A visit whose timestamps step backwards and jump by hours (a broken device clock)."""
    rng = np.random.default_rng(seed)
    strokes = []
    clock = 20.0  # steps back stay after the character phase's mark at 0
    width, height = surface
    for k in range(count):
        size = int(rng.integers(5, 40))
        start = rng.uniform((0.1 * width, 0.2 * height), (0.9 * width, 0.8 * height))
        points = start + np.cumsum(rng.normal(0, 5, (size, 2)), axis=0)
        times = clock + np.arange(size) * 0.01
        rng.shuffle(times)  # samples out of order within the stroke
        strokes.append(_stroke(points, times))
        if k % 3 == 0:
            clock -= float(rng.uniform(0.5, 2.0))  # the next stroke starts before this one
        elif k % 7 == 0:
            clock += 3600.0 * float(rng.uniform(1, 24))  # a jump of hours
        else:
            clock += 0.5
    return _visit(strokes, clock, surface)


def huge_coordinate_visit(count: int = 10, surface: tuple[int, int] = SURFACE) -> str:
    """A visit of ``count`` strokes at coordinates from 1e6 up to 1e300 (and their negatives)."""
    exponents = np.linspace(6, 300, count)
    strokes = []
    clock = 0.2
    for k, exponent in enumerate(exponents):
        scale = 10.0 ** float(exponent) * (-1 if k % 2 else 1)
        points = np.array([[scale * (1 + i), scale * 0.5 + i] for i in range(8)])
        times = clock + np.arange(8) * 0.01
        strokes.append(_stroke(points, times))
        clock = float(times[-1]) + 0.4
    return _visit(strokes, clock, surface)


def write_visit(path: Path, text: str) -> Path:
    """Write one generated visit to ``path``; ``path``."""
    path.write_text(text, encoding="utf-8")
    return path
