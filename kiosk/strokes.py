"""Strokes: what the pen drew between one pen-down and the next pen-up.

A :class:`Stroke` holds its points, times and pressures as numpy arrays.
:class:`StrokeSegmenter` turns a stream of :class:`~drivers.sample.PenSample`
into strokes, tolerating hover samples, dropped and duplicated samples and a
tip that chatters at the threshold (pressure hysteresis plus a minimum pen-up
time).

Pure: numpy only; time comes in with the samples, never from a clock.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from drivers.sample import PenSample

__all__ = ["Stroke", "StrokeSegmenter", "strokes_from_samples"]


@dataclass(frozen=True, eq=False)
class Stroke:
    """One pen-down ... pen-up.

    ``points`` is ``(N, 2) float`` drawing-surface pixels (x right, y down),
    ``times`` ``(N,) float`` seconds (any origin, non-decreasing),
    ``pressure`` ``(N,) float`` in 0..1. N >= 1.
    """

    points: np.ndarray
    times: np.ndarray
    pressure: np.ndarray

    @classmethod
    def from_points(
        cls,
        points: Sequence[Sequence[float]] | np.ndarray,
        times: Sequence[float] | np.ndarray | None = None,
        pressure: Sequence[float] | np.ndarray | None = None,
        rate: float = 200.0,
    ) -> Stroke:
        """Build a stroke; missing times are spaced at ``rate`` Hz, missing pressure is 1."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        n = len(p)
        t = (
            np.arange(n, dtype=np.float64) / rate
            if times is None
            else np.asarray(times, dtype=np.float64).reshape(n)
        )
        f = (
            np.ones(n, dtype=np.float64)
            if pressure is None
            else np.asarray(pressure, dtype=np.float64).reshape(n)
        )
        return cls(p, t, f)

    def __len__(self) -> int:
        return len(self.points)

    @property
    def duration(self) -> float:
        return float(self.times[-1] - self.times[0]) if len(self.times) else 0.0

    @property
    def path_length(self) -> float:
        """Sum of the distances between consecutive points, in pixels."""
        if len(self.points) < 2:
            return 0.0
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())

    def translated(self, dx: float, dy: float) -> Stroke:
        return Stroke(self.points + np.array([dx, dy]), self.times, self.pressure)

    def shifted_in_time(self, dt: float) -> Stroke:
        return Stroke(self.points, self.times + dt, self.pressure)


class StrokeSegmenter:
    """Pen-down to pen-up segmentation of a live sample stream.

    Feed samples in arrival order with :meth:`feed`; it returns a
    :class:`Stroke` when one is complete. The pen is *down* when the driver
    says ``tip_down`` and the pressure has reached ``press_threshold``; it
    stays down until the tip lifts or the pressure falls below
    ``release_threshold`` (hysteresis, so a pressure hovering at one threshold
    does not toggle). A device that has never reported a pressure above zero
    (a mouse, a pressureless digitizer) is taken at its ``tip_down`` alone, and
    its points get pressure 1. ``pressure_sensing`` True or False says so
    instead of finding out.

    A pen-up is only final once the pen has stayed up for ``min_up_time``
    seconds of sample time: a tip that chatters at the threshold (up for a
    few milliseconds, then down again) continues the same stroke, so a stroke
    is returned by the first sample that arrives ``min_up_time`` after the
    lift, or by :meth:`flush`.

    Tolerated: hover samples (they only advance the clock), duplicated
    samples (same time and position as the previous one: dropped), dropped
    samples (nothing to repair), a clock that steps back slightly (clamped to
    the last time seen, so times stay non-decreasing) and non-finite
    coordinates (the sample is ignored).
    """

    def __init__(
        self,
        press_threshold: float = 0.02,
        release_threshold: float = 0.01,
        min_up_time: float = 0.03,
        *,
        pressure_sensing: bool | None = None,
    ) -> None:
        if not 0.0 <= release_threshold <= press_threshold:
            raise ValueError("need 0 <= release_threshold <= press_threshold")
        if min_up_time < 0.0:
            raise ValueError("min_up_time must not be negative")
        self.press_threshold = press_threshold
        self.release_threshold = release_threshold
        self.min_up_time = min_up_time
        self.pressure_sensing = pressure_sensing
        self.reset()

    def reset(self) -> None:
        """Forget everything, including a stroke in progress."""
        self._points: list[tuple[float, float]] = []
        self._times: list[float] = []
        self._pressure: list[float] = []
        self._down = False
        # Time of the first sample with the pen up after a stroke, while the
        # lift may still turn out to be chatter; None when no stroke is pending.
        self._up_since: float | None = None
        self._last_time: float | None = None
        self._last_key: tuple[float, float, float, bool] | None = None
        self._has_pressure = bool(self.pressure_sensing)

    @property
    def pen_down(self) -> bool:
        """True while the pen is down by the hysteresis rule (chatter not yet settled)."""
        return self._down

    @property
    def in_stroke(self) -> bool:
        """True while a stroke is being drawn or its pen-up has not yet settled."""
        return bool(self._points)

    def _is_down(self, sample: PenSample) -> bool:
        if not sample.tip_down or not sample.in_range:
            return False
        if not self._has_pressure:
            return True
        threshold = self.release_threshold if self._down else self.press_threshold
        return sample.pressure >= threshold

    def feed(self, sample: PenSample) -> Stroke | None:
        """Take one sample; return the stroke it completes, if any."""
        if not (math.isfinite(sample.x) and math.isfinite(sample.y) and math.isfinite(sample.time)):
            return None
        time = sample.time
        if self._last_time is not None and time < self._last_time:
            time = self._last_time
        key = (time, sample.x, sample.y, sample.tip_down)
        if key == self._last_key:
            return None
        self._last_key = key
        self._last_time = time
        if sample.pressure > 0.0 and self.pressure_sensing is None:
            self._has_pressure = True

        down = self._is_down(sample)
        finished: Stroke | None = None
        if down:
            if (
                self._up_since is not None
                and time - self._up_since >= self.min_up_time
                and self._points
            ):
                finished = self._finish()
            self._up_since = None
            self._down = True
            self._points.append((sample.x, sample.y))
            self._times.append(time)
            self._pressure.append(
                min(1.0, max(0.0, sample.pressure)) if self._has_pressure else 1.0
            )
            return finished
        if self._down:
            self._down = False
            self._up_since = time
        if (
            self._up_since is not None
            and self._points
            and time - self._up_since >= self.min_up_time
        ):
            finished = self._finish()
        return finished

    def _finish(self) -> Stroke:
        stroke = Stroke(
            np.array(self._points, dtype=np.float64).reshape(-1, 2),
            np.array(self._times, dtype=np.float64),
            np.array(self._pressure, dtype=np.float64),
        )
        self._points, self._times, self._pressure = [], [], []
        self._up_since = None
        return stroke

    def current_points(self) -> np.ndarray:
        """The stroke in progress as ``(N, 2) float`` (N = 0 when none), for live drawing."""
        return np.array(self._points, dtype=np.float64).reshape(-1, 2)

    def current_pressure(self) -> np.ndarray:
        """Pressures ``(N,) float`` of the stroke in progress, matching :meth:`current_points`."""
        return np.array(self._pressure, dtype=np.float64)

    def current_stroke(self) -> Stroke | None:
        """The stroke in progress (or awaiting its settled pen-up) as a Stroke, or None."""
        if not self._points:
            return None
        return Stroke(self.current_points(), np.array(self._times), self.current_pressure())

    def flush(self) -> Stroke | None:
        """End the stream: return the stroke in progress (if any) as complete."""
        self._down = False
        if not self._points:
            self._up_since = None
            return None
        return self._finish()


def strokes_from_samples(
    samples: Iterable[PenSample],
    press_threshold: float = 0.02,
    release_threshold: float = 0.01,
    min_up_time: float = 0.03,
) -> list[Stroke]:
    """Every stroke in ``samples`` (in order), the last one ended by the end of the stream."""
    segmenter = StrokeSegmenter(press_threshold, release_threshold, min_up_time)
    strokes = [s for s in (segmenter.feed(sample) for sample in samples) if s is not None]
    last = segmenter.flush()
    if last is not None:
        strokes.append(last)
    return strokes
