"""Self-crossings, polygon areas, distance resampling and 8-way directions."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.doodle.geometry import (
    DIRECTION_NAMES,
    direction_codes,
    polygon_area,
    polyline_length,
    resample_by_distance,
    self_crossings,
)

coordinates = st.floats(-1000, 1000, allow_nan=False)
# Whole pixels: exact in floating point, so that touching and crossing are clear-cut.
pixels = st.integers(-1000, 1000)
polylines = st.lists(st.tuples(pixels, pixels), min_size=4, max_size=14).map(
    lambda p: np.array(p, dtype=float)
)


@given(st.integers(0, 7), st.floats(-22.0, 22.0), st.floats(0.1, 500))
def test_every_step_falls_in_the_sector_of_its_direction(
    sector: int, off: float, length: float
) -> None:
    angle = np.radians(sector * 45 + off)
    # y is down: "up" is toward smaller y.
    step = np.array([[length * np.cos(angle), -length * np.sin(angle)]])
    assert direction_codes(step)[0] == sector


def test_direction_names_follow_the_screen() -> None:
    steps = np.array([[1, 0], [1, -1], [0, -1], [-1, -1], [-1, 0], [-1, 1], [0, 1], [1, 1]])
    assert [DIRECTION_NAMES[c] for c in direction_codes(steps)] == list(DIRECTION_NAMES)
    assert DIRECTION_NAMES[direction_codes(np.array([[0.0, -5.0]]))[0]] == "up"


@given(st.floats(1, 500), st.floats(1, 500), coordinates, coordinates, st.booleans())
def test_the_area_of_a_rectangle(
    width: float, height: float, x: float, y: float, reverse: bool
) -> None:
    corners = np.array([[x, y], [x + width, y], [x + width, y + height], [x, y + height]])
    if reverse:
        corners = corners[::-1]
    assert polygon_area(corners) == pytest.approx(width * height, rel=1e-6)


def test_the_area_of_a_circle_and_degenerate_polygons() -> None:
    angle = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    circle = np.c_[100 + 50 * np.cos(angle), 50 * np.sin(angle)]
    assert polygon_area(circle) == pytest.approx(np.pi * 2500, rel=1e-4)
    assert polyline_length(np.vstack([circle, circle[:1]])) == pytest.approx(
        2 * np.pi * 50, rel=1e-4
    )
    assert polygon_area(circle[:2]) == 0.0
    assert polyline_length(circle[:1]) == 0.0


def _crosses(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> bool:
    """Plain, slow reference: do segments ab and cd properly cross?"""

    def side(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> float:
        return float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    return side(a, b, c) * side(a, b, d) < 0 and side(c, d, a) * side(c, d, b) < 0


@settings(max_examples=150)
@given(polylines)
def test_self_crossings_agree_with_a_plain_pairwise_check(points: np.ndarray) -> None:
    first, second, where = self_crossings(points)
    found = set(zip(first.tolist(), second.tolist(), strict=True))
    expected = {
        (k, m)
        for k, m in itertools.combinations(range(len(points) - 1), 2)
        if m >= k + 2 and _crosses(points[k], points[k + 1], points[m], points[m + 1])
    }
    # Touching at an end point is on the boundary of both definitions; compare the clear cases.
    assert expected <= found
    for (k, m), point in zip(zip(first, second, strict=True), where, strict=True):
        for i in (k, m):
            a, b = points[i], points[i + 1]
            cross = (b[0] - a[0]) * (point[1] - a[1]) - (b[1] - a[1]) * (point[0] - a[0])
            assert abs(cross) <= 1e-6 * max(1.0, float(np.hypot(*(b - a))) ** 2)


def test_a_loop_crosses_itself_once_where_it_closes() -> None:
    s = np.linspace(0, 2 * np.pi, 100)
    loop = np.c_[40 * s + 80 * np.sin(s), -80 * (1 - np.cos(s))]
    first, _second, where = self_crossings(loop)
    assert len(first) == 1
    assert where[0][1] < 0  # above the start
    assert self_crossings(np.c_[np.linspace(0, 100, 50), np.zeros(50)])[0].size == 0


@given(st.lists(st.tuples(coordinates, coordinates), min_size=1, max_size=60), st.floats(1, 200))
def test_distance_resampling_keeps_the_ends_and_spaces_the_rest(
    raw: list[tuple[float, float]], spacing: float
) -> None:
    points = np.array(raw)
    chosen = resample_by_distance(points, spacing)
    assert chosen[0] == 0 and chosen[-1] == len(points) - 1
    assert np.all(np.diff(chosen) > 0)
    along = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))))
    gaps = np.diff(along[chosen])
    steps = np.diff(along)
    longest = steps.max() if len(steps) else 0.0
    assert np.all(gaps[:-1] <= spacing + longest + 1e-6)


def test_a_resting_pen_collapses_to_one_point() -> None:
    still = np.tile([[10.0, 20.0]], (50, 1))
    assert resample_by_distance(still, 5.0).tolist() == [0, 49]
    assert resample_by_distance(still[:1], 5.0).tolist() == [0]
