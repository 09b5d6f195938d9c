"""Strokes: what the pen drew between one pen-down and the next pen-up.

A :class:`Stroke` holds its points, times and pressures as numpy arrays.
:class:`StrokeSegmenter` turns a stream of :class:`~drivers.sample.PenSample`
into strokes, tolerating hover samples, dropped and duplicated samples and a
tip that chatters at the threshold (pressure hysteresis plus a minimum pen-up
time).

Pure: numpy only; time comes in with the samples, never from a clock.
"""

from __future__ import annotations

from collections.abc import Sequence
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
    """Pen-down to pen-up segmentation of a sample stream (implemented in issue 2)."""

    def __init__(self) -> None:
        raise NotImplementedError


def strokes_from_samples(samples: Sequence[PenSample]) -> list[Stroke]:
    """Every complete stroke in ``samples`` (implemented in issue 2)."""
    raise NotImplementedError
