"""Key frames and their Catmull-Rom interpolation.

A key frame track holds values (joint angles, or any vector) at key times;
between two keys the value follows the Catmull-Rom spline through the
previous, current, next and following key frames: a cubic Hermite segment
whose tangents are the central differences of the neighbours (the
non-uniform form, so unevenly spaced keys do not overshoot). The ends repeat
the first and last key, so the curve starts and stops at rest. Sampling is
vectorised over any number of times.

Pure: numpy only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["KeyFrames", "catmull_rom"]


def catmull_rom(key_times: np.ndarray, key_values: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Values at ``times`` ``(F,)`` of the spline through ``(K, D)`` values at ``(K,)`` times.

    ``key_times`` must increase strictly. Times outside the keys hold the end
    values. Returns ``(F, D) float`` (``(F,)`` when ``key_values`` is 1-D).
    """
    key_times = np.asarray(key_times, dtype=np.float64)
    values = np.asarray(key_values, dtype=np.float64)
    flat = values.ndim == 1
    if flat:
        values = values[:, None]
    times = np.asarray(times, dtype=np.float64)
    count = len(key_times)
    if count == 1:
        out = np.broadcast_to(values[0], (len(times), values.shape[1])).copy()
        return out[:, 0] if flat else out
    # Central-difference tangents (dvalue/dtime); one-sided at the ends would make the
    # curve leave the end keys moving, so the ends are held still instead.
    tangents = np.zeros_like(values)
    if count > 2:
        tangents[1:-1] = (values[2:] - values[:-2]) / (key_times[2:] - key_times[:-2])[:, None]
    clamped = np.clip(times, key_times[0], key_times[-1])
    index = np.clip(np.searchsorted(key_times, clamped, side="right") - 1, 0, count - 2)
    t0 = key_times[index]
    span = key_times[index + 1] - t0
    s = ((clamped - t0) / span)[:, None]
    s2 = s * s
    s3 = s2 * s
    h00 = 2 * s3 - 3 * s2 + 1
    h10 = s3 - 2 * s2 + s
    h01 = -2 * s3 + 3 * s2
    h11 = s3 - s2
    out = (
        h00 * values[index]
        + h10 * span[:, None] * tangents[index]
        + h01 * values[index + 1]
        + h11 * span[:, None] * tangents[index + 1]
    )
    return out[:, 0] if flat else out


@dataclass(frozen=True, eq=False)
class KeyFrames:
    """A track of key frames: ``times`` ``(K,) float`` seconds, ``values`` ``(K, D) float``."""

    times: np.ndarray
    values: np.ndarray

    @classmethod
    def of(cls, keys: Sequence[tuple[float, Any]]) -> KeyFrames:
        """A track from ``(time, value)`` pairs (sorted by time here)."""
        keys = sorted(keys, key=lambda k: float(k[0]))
        times = np.array([k[0] for k in keys], dtype=np.float64)
        values = np.array([np.atleast_1d(np.asarray(k[1], dtype=np.float64)) for k in keys])
        # Keys at the same time would divide by zero: keep the last one.
        keep = np.r_[np.diff(times) > 1e-9, True]
        return cls(times[keep], values[keep])

    def sample(self, times: np.ndarray) -> np.ndarray:
        """``(F, D) float`` values at ``times`` ``(F,)``."""
        return catmull_rom(self.times, self.values, times)
