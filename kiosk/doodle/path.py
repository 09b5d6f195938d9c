"""The doodle's strokes as one even, smoothed pen path in time, and its 8-way movements.

:func:`prepare_path` checks the strokes (empty, NaN, a single tap, off the
drawing surface, a point absurdly far away, a pause or a length no doodle
has: :class:`~kiosk.errors.UnusableInput`), joins them into one
path, resamples it evenly in time and smooths the pen's jitter away. Between
two strokes the path runs straight from the pen-up to the next pen-down point
in the time the pen was lifted, so a short lift is part of the neighbouring
motion and a long lift in place reads as the pen held still (a stand).

:func:`movements` cuts the path into runs of one of the eight directions.

Pure numpy/scipy; time comes with the strokes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.geometry import DIRECTION_NAMES, direction_codes, resample_by_distance
from kiosk.errors import UnusableInput
from kiosk.strokes import Stroke

__all__ = [
    "MAX_COORDINATE",
    "MAX_DURATION",
    "MAX_GAP",
    "MAX_LIFT",
    "MAX_PATH_SAMPLES",
    "Movement",
    "PenPath",
    "movements",
    "prepare_path",
]

#: The longest doodle read, in seconds of pen time (a visit's doodle takes seconds).
MAX_DURATION = 300.0
#: The longest pause between two samples of one stroke, in seconds: a pen held down
#: longer is a broken clock, not a stand.
MAX_GAP = 60.0
#: A pen lifted longer than this between two strokes counts as lifted this long, seconds.
MAX_LIFT = 10.0
#: The farthest a doodle point may be from the origin, in pixels (far off any screen).
MAX_COORDINATE = 1e6
#: The most samples the even path holds, whatever the duration and the sample rate.
MAX_PATH_SAMPLES = 100_000


@dataclass(frozen=True, eq=False)
class PenPath:
    """The doodle resampled evenly in time.

    ``points`` is ``(M, 2) float`` drawing pixels (smoothed), ``times``
    ``(M,) float`` seconds from the doodle's first sample (``times[0] == 0``),
    ``pen_down`` ``(M,) bool`` (False where the path bridges a pen lift),
    ``heights`` ``(M,) float`` pixels above the ground line (``ground_y - y``).
    """

    points: np.ndarray
    times: np.ndarray
    pen_down: np.ndarray
    heights: np.ndarray

    def __len__(self) -> int:
        return len(self.times)


@dataclass(frozen=True)
class Movement:
    """A run of the path in one of the eight directions, from index ``start`` to ``end``.

    ``start_point`` and ``end_point`` are where it begins and ends, in
    drawing pixels.
    """

    direction: str
    start: int
    end: int
    start_point: tuple[float, float]
    end_point: tuple[float, float]


def _checked_strokes(doodle: Sequence[Stroke]) -> list[Stroke]:
    strokes = [s for s in doodle if len(s) > 0]
    if not strokes:
        raise UnusableInput("the motion doodle is empty: draw the path the animal should follow")
    for number, stroke in enumerate(strokes, start=1):
        if not (np.all(np.isfinite(stroke.points)) and np.all(np.isfinite(stroke.times))):
            raise UnusableInput(f"the motion doodle has NaN or infinite values in stroke {number}")
        if float(np.abs(stroke.points).max()) > MAX_COORDINATE:
            raise UnusableInput(
                f"the motion doodle has a point more than {MAX_COORDINATE:g} pixels away "
                f"in stroke {number}"
            )
    return strokes


def _joined(strokes: list[Stroke]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All samples in order: ``(N, 2)`` points, ``(N,)`` strictly increasing times, stroke spans.

    Strokes are taken in the given order; a stroke that starts before the
    previous one ended (clocks of different files, no T channel) is moved
    later so that time only runs forward, and one that starts more than
    :data:`MAX_LIFT` seconds after it earlier, to that lift.
    """
    points, times, spans = [], [], []
    clock_end = -np.inf
    for stroke in strokes:
        t = np.maximum.accumulate(np.asarray(stroke.times, dtype=np.float64))
        if t[0] <= clock_end:
            t = t + (clock_end - t[0]) + 1e-3
        elif np.isfinite(clock_end) and t[0] - clock_end > MAX_LIFT:
            t = t - (t[0] - clock_end - MAX_LIFT)  # a long lift is a stand, not hours of one
        # Equal timestamps (duplicated reports) would make interpolation ambiguous.
        t = t + np.arange(len(t)) * 1e-9
        spans.append((t[0], t[-1]))
        points.append(np.asarray(stroke.points, dtype=np.float64).reshape(-1, 2))
        times.append(t)
        clock_end = float(t[-1])
    all_times = np.concatenate(times)
    origin = all_times[0]
    return np.concatenate(points), all_times - origin, np.array(spans) - origin


def _grid(duration: float, rate: float) -> np.ndarray:
    """``(M,)`` even sample times from 0: every ``1 / rate`` seconds up to ``duration``.

    The grid does not depend on the duration (only where it stops), so a doodle
    read again with more drawn has the same samples, at the same times, where
    it had them before: the pieces, and the segments made from them, of what
    was drawn earlier do not move as the pen goes on (the live playback relies
    on it). The last sample is at ``duration`` itself (or a hundredth of a step
    before it), less than ``1 / rate`` after the one before it when the
    duration is not a whole number of steps.
    Bounded by count, not by time: a faster rate or a longer doodle gets
    coarser (then evenly spread up to ``duration``), not bigger.
    """
    steps = int(np.floor(duration * rate + 1e-6))
    if steps < 1 or steps + 2 > MAX_PATH_SAMPLES:
        return np.linspace(0.0, duration, min(max(steps + 1, 2), MAX_PATH_SAMPLES))
    times = np.arange(steps + 1, dtype=np.float64) / rate
    if duration - times[-1] > 0.01 / rate:  # (a hundredth of a step short of it is at it)
        times = np.append(times, duration)
    return times


def prepare_path(
    doodle: Sequence[Stroke],
    context: DoodleContext,
    surface: tuple[float, float] | None = None,
) -> PenPath:
    """The strokes of ``doodle`` as one :class:`PenPath`, or ``UnusableInput``.

    ``surface`` (width, height) in pixels, when given, rejects a doodle drawn
    entirely off the drawing surface.
    """
    settings = context.settings
    strokes = _checked_strokes(doodle)
    raw_points, raw_times, spans = _joined(strokes)
    if surface is not None:
        width, height = surface
        inside = (
            (raw_points[:, 0] >= 0)
            & (raw_points[:, 0] <= width)
            & (raw_points[:, 1] >= 0)
            & (raw_points[:, 1] <= height)
        )
        if not inside.any():
            raise UnusableInput(
                f"the motion doodle is entirely off the drawing surface "
                f"({width:g} x {height:g} pixels)"
            )
    spread = float(np.hypot(*(raw_points.max(axis=0) - raw_points.min(axis=0))))
    duration = float(raw_times[-1])
    if spread <= context.still_spread and duration < settings.stand_min_time:
        raise UnusableInput(
            "the motion doodle is a single tap: draw the path the animal should follow"
        )
    if duration < 1e-3:
        raise UnusableInput("the motion doodle has no timing: all its samples have the same time")
    gap = float(np.max(np.diff(raw_times), initial=0.0))
    if gap > MAX_GAP:
        raise UnusableInput(
            f"the motion doodle pauses for {gap:.3g} s; a pause longer than {MAX_GAP:g} s "
            "is a broken clock"
        )
    if duration > MAX_DURATION:
        raise UnusableInput(
            f"the motion doodle lasts {duration:.3g} s; at most {MAX_DURATION:g} s is read"
        )
    times = _grid(duration, settings.sample_rate)
    x = np.interp(times, raw_times, raw_points[:, 0])
    y = np.interp(times, raw_times, raw_points[:, 1])
    sigma = settings.smoothing / float(times[1] - times[0])
    if sigma > 0.3:
        x = gaussian_filter1d(x, sigma, mode="nearest")
        y = gaussian_filter1d(y, sigma, mode="nearest")
    # A grid time is pen-down when it falls inside some stroke's time span.
    slot = np.searchsorted(spans[:, 0], times, side="right") - 1
    pen_down = (slot >= 0) & (times <= spans[np.clip(slot, 0, None), 1] + 1e-9)
    points = np.column_stack([x, y])
    return PenPath(points, times, pen_down, context.ground_y - y)


def movements(path: PenPath, spacing: float) -> tuple[Movement, ...]:
    """The path cut into runs of one 8-way direction, stepping about ``spacing`` pixels.

    Steps shorter than ``spacing`` are merged first, so jitter and a pen at
    rest make no movements of their own.
    """
    chosen = resample_by_distance(path.points, spacing)
    if len(chosen) < 2:
        return ()
    codes = direction_codes(np.diff(path.points[chosen], axis=0))
    change = np.flatnonzero(np.diff(codes)) + 1
    starts = np.concatenate(([0], change))
    ends = np.concatenate((change, [len(codes)]))
    points = path.points
    return tuple(
        Movement(
            DIRECTION_NAMES[int(codes[a])],
            int(chosen[a]),
            int(chosen[b]),
            (float(points[chosen[a], 0]), float(points[chosen[a], 1])),
            (float(points[chosen[b], 0]), float(points[chosen[b], 1])),
        )
        for a, b in zip(starts, ends, strict=True)
    )
