"""Peaks of a 1-D signal by prominence, in numpy: what the doodle and gait code need of find_peaks.

``scipy.signal`` takes most of a second to import, more than everything else a
command line call needs; this module gives the same answer as
``scipy.signal.find_peaks(x, prominence=p)`` for the one use made of it (a
minimum prominence, no other condition), in a few lines of numpy. A test
checks it against scipy on random signals with plateaus.

Pure: numpy only.
"""

from __future__ import annotations

import numpy as np

__all__ = ["find_peaks", "local_maxima", "prominences"]


def local_maxima(x: np.ndarray) -> np.ndarray:
    """Indices ``(K,) int`` of the samples (or flat runs) higher than both neighbours.

    A flat run counts once, at its middle sample (rounded down), as scipy does;
    the first and last samples are never maxima.
    """
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 1 or len(x) < 3:
        return np.zeros(0, dtype=np.intp)
    change = np.flatnonzero(x[1:] != x[:-1]) + 1
    starts = np.concatenate(([0], change))
    ends = np.concatenate((change - 1, [len(x) - 1]))
    values = x[starts]
    if len(values) < 3:
        return np.zeros(0, dtype=np.intp)
    higher = (values[1:-1] > values[:-2]) & (values[1:-1] > values[2:])
    runs = np.flatnonzero(higher) + 1
    return ((starts[runs] + ends[runs]) // 2).astype(np.intp)


def _previous_higher(x: np.ndarray) -> np.ndarray:
    """``(N,) int``: per sample, the nearest earlier index with a strictly higher value, or -1."""
    out = np.full(len(x), -1, dtype=np.intp)
    stack: list[int] = []
    values = x.tolist()
    for i, value in enumerate(values):
        while stack and values[stack[-1]] <= value:
            stack.pop()
        if stack:
            out[i] = stack[-1]
        stack.append(i)
    return out


def prominences(x: np.ndarray, peaks: np.ndarray) -> np.ndarray:
    """``(K,) float``: how far each peak stands above the higher of its two bases.

    A base is the lowest sample between the peak and the nearest higher sample on
    that side (or the signal's end), as in ``scipy.signal.peak_prominences``.
    """
    x = np.asarray(x, dtype=np.float64)
    peaks = np.asarray(peaks, dtype=np.intp)
    if len(peaks) == 0:
        return np.zeros(0)
    left_higher = _previous_higher(x)[peaks]
    # The same from the right; none higher gives len(x), the end.
    right_higher = len(x) - 1 - _previous_higher(x[::-1])[len(x) - 1 - peaks]
    out = np.empty(len(peaks))
    for k, (peak, left, right) in enumerate(zip(peaks, left_higher, right_higher, strict=True)):
        left_base = x[left + 1 : peak + 1].min()
        right_base = x[peak:right].min()
        out[k] = x[peak] - max(left_base, right_base)
    return out


def find_peaks(x: np.ndarray, prominence: float = 0.0) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The local maxima of ``x`` (``(N,) float``) whose prominence is at least ``prominence``.

    Returns ``(peaks, {"prominences": ...})``: ``(K,) int`` indices in increasing
    order and their ``(K,) float`` prominences, like ``scipy.signal.find_peaks``.
    """
    x = np.asarray(x, dtype=np.float64)
    peaks = local_maxima(x)
    found = prominences(x, peaks)
    keep = found >= prominence
    return peaks[keep], {"prominences": found[keep]}
