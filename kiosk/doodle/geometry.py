"""Plane geometry the doodle parser needs: self-crossings, polygon area, 8-way directions.

Pure numpy; works in drawing pixels (x right, y down). Knows nothing about
motions, characters or settings.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

__all__ = [
    "DIRECTION_NAMES",
    "direction_codes",
    "polygon_area",
    "polyline_length",
    "resample_by_distance",
    "self_crossings",
]

#: The eight movement directions, indexed by :func:`direction_codes`; counter-clockwise on
#: screen starting toward +x ("up" is toward smaller y).
DIRECTION_NAMES: tuple[str, ...] = (
    "right",
    "up_right",
    "up",
    "up_left",
    "left",
    "down_left",
    "down",
    "down_right",
)


def direction_codes(steps: np.ndarray) -> np.ndarray:
    """``(N,) int`` index into :data:`DIRECTION_NAMES` of each ``(N, 2) float`` step.

    Each step falls in the 45-degree sector centred on its direction; y down,
    so a step toward smaller y is "up".
    """
    steps = np.asarray(steps, dtype=np.float64).reshape(-1, 2)
    angle = np.arctan2(-steps[:, 1], steps[:, 0])
    return np.asarray(np.round(angle / (np.pi / 4)).astype(np.int64) % 8)


def polyline_length(points: np.ndarray) -> float:
    """Sum of the lengths of the steps of an ``(N, 2) float`` polyline."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(points) < 2:
        return 0.0
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def polygon_area(points: np.ndarray) -> float:
    """Unsigned area enclosed by the closed ``(N, 2) float`` polygon (shoelace formula)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(points) < 3:
        return 0.0
    x, y = points[:, 0], points[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def resample_by_distance(points: np.ndarray, spacing: float) -> np.ndarray:
    """``(K,) int`` indices of ``(N, 2) float`` points about ``spacing`` pixels apart along it.

    The first and last indices are always kept; a pen resting in one place
    collapses to one index. Memory is bounded by the number of points, not by
    the path's length.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(points) == 0:
        return np.zeros(0, dtype=np.int64)
    along = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))))
    if spacing <= 0:
        return np.arange(len(points), dtype=np.int64)
    if along[-1] <= 0:
        return np.unique(np.array([0, len(points) - 1], dtype=np.int64))
    if not math.isfinite(along[-1]):
        return np.arange(len(points), dtype=np.int64)
    marks_count = math.ceil(along[-1] / spacing)
    if marks_count <= 4 * len(points) + 16:
        marks = np.arange(0.0, along[-1], spacing)
        chosen = np.unique(np.searchsorted(along, marks, side="left"))
    else:
        # Far more marks than points (a far coordinate): the same choice without the
        # marks, so memory is bounded by the points, never by the distance. Point i is
        # chosen when a mark k * spacing (k < marks_count) lies in (along[i-1], along[i]].
        scaled = along / spacing
        first_mark = np.floor(scaled[:-1]) + 1.0
        hit = (first_mark <= scaled[1:]) & (first_mark <= marks_count - 1)
        chosen = np.concatenate(([0], np.flatnonzero(hit) + 1))
    chosen = chosen[chosen < len(points)]
    if chosen[-1] != len(points) - 1:
        chosen = np.append(chosen, len(points) - 1)
    return chosen.astype(np.int64)


def self_crossings(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the ``(N, 2) float`` polyline crosses itself.

    Returns ``(first, second, where)``: ``(K,) int`` indices ``k < m - 1`` of
    the steps ``points[k] -> points[k + 1]`` and ``points[m] -> points[m + 1]``
    that properly intersect, sorted by ``k`` then ``m``, and the ``(K, 2)
    float`` crossing points. Neighbouring steps, which always share a point,
    are not crossings; touching without crossing (collinear overlap) is not
    reported either.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 2)))
    if len(points) < 4:
        return empty
    start = points[:-1]
    step = points[1:] - start
    # Two steps can only cross when their middles are closer than the longer of them:
    # a k-d tree finds those few pairs instead of testing all of them.
    lengths = np.hypot(step[:, 0], step[:, 1])
    reach = float(lengths.max())
    if reach <= 0:
        return empty
    pairs = cKDTree(start + step / 2).query_pairs(reach * (1 + 1e-9), output_type="ndarray")
    if len(pairs) == 0:
        return empty
    pairs = np.sort(pairs, axis=1)
    pairs = pairs[pairs[:, 1] >= pairs[:, 0] + 2]
    first, second = pairs[:, 0], pairs[:, 1]
    if len(first) == 0:
        return empty
    p, r = start[first], step[first]
    q, s = start[second], step[second]
    denominator = r[:, 0] * s[:, 1] - r[:, 1] * s[:, 0]
    offset = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        along_first = (offset[:, 0] * s[:, 1] - offset[:, 1] * s[:, 0]) / denominator
        along_second = (offset[:, 0] * r[:, 1] - offset[:, 1] * r[:, 0]) / denominator
    proper = (
        (denominator != 0)
        & (along_first >= 0)
        & (along_first < 1)
        & (along_second >= 0)
        & (along_second < 1)
    )
    first, second = first[proper], second[proper]
    where = p[proper] + along_first[proper, None] * r[proper]
    order = np.lexsort((second, first))
    return first[order], second[order], where[order]
