"""Link geometry: principal axes, boxes, contacts, for any shape, direction and position."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.sketch.geometry import contact_table, link_geometry, resample
from kiosk.strokes import Stroke

angles = st.floats(min_value=0.0, max_value=2 * np.pi, allow_nan=False)
lengths = st.floats(min_value=5.0, max_value=2000.0, allow_nan=False)
coordinates = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False)


def _line(start: np.ndarray, angle: float, length: float, count: int = 50) -> Stroke:
    direction = np.array([np.cos(angle), np.sin(angle)])
    return Stroke.from_points(start + np.outer(np.linspace(0, length, count), direction))


@settings(max_examples=100, deadline=None)
@given(angles, lengths, coordinates, coordinates)
def test_a_line_has_its_direction_and_length(
    angle: float, length: float, x: float, y: float
) -> None:
    start = np.array([x, y])
    link = link_geometry(_line(start, angle, length))
    direction = np.array([np.cos(angle), np.sin(angle)])
    assert abs(abs(float(link.axis @ direction)) - 1.0) < 1e-6
    assert np.isclose(link.length, length, rtol=1e-6)
    assert link.roundness < 1e-6
    assert not link.area_like
    ends = link.ends
    end = start + length * direction
    assert (
        min(np.linalg.norm(ends[0] - start), np.linalg.norm(ends[1] - start)) < 1e-6 * length + 1e-6
    )
    assert min(np.linalg.norm(ends[0] - end), np.linalg.norm(ends[1] - end)) < 1e-6 * length + 1e-6


@settings(max_examples=100, deadline=None)
@given(angles, st.floats(min_value=0.1, max_value=0.6), lengths)
def test_a_closed_ellipse_covers_its_area(angle: float, ratio: float, length: float) -> None:
    t = np.linspace(0, 2 * np.pi, 80)
    axis = np.array([np.cos(angle), np.sin(angle)])
    normal = np.array([-axis[1], axis[0]])
    points = np.outer(np.cos(t) * length / 2, axis) + np.outer(
        np.sin(t) * ratio * length / 2, normal
    )
    link = link_geometry(Stroke.from_points(points + 100.0))
    assert abs(abs(float(link.axis @ axis)) - 1.0) < 1e-3
    assert np.isclose(link.length, length, rtol=0.02)
    assert np.isclose(link.roundness, ratio, rtol=0.05)
    assert link.area_like
    assert link.area_distance(np.array([[100.0, 100.0]]))[0] == 0.0
    far = 100.0 + normal * length * 2
    assert link.area_distance(far[None, :])[0] > length


@settings(max_examples=60, deadline=None)
@given(st.integers(min_value=0, max_value=2**31 - 1))
def test_reversing_a_stroke_changes_nothing(seed: int) -> None:
    rng = np.random.default_rng(seed)
    points = np.cumsum(rng.normal(0, 5, (60, 2)), axis=0)
    forward = link_geometry(Stroke.from_points(points))
    backward = link_geometry(Stroke.from_points(points[::-1]))
    np.testing.assert_allclose(forward.axis, backward.axis, atol=1e-9)
    np.testing.assert_allclose(forward.centre, backward.centre, atol=1e-6)
    assert np.isclose(forward.length, backward.length)
    assert np.isclose(forward.half_width, backward.half_width)


def test_resampling_is_even_along_the_path() -> None:
    points = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 30.0]])
    samples = resample(points, 9)
    steps = np.linalg.norm(np.diff(samples, axis=0), axis=1)
    np.testing.assert_allclose(steps, 5.0)


def test_a_dot_is_degenerate() -> None:
    link = link_geometry(Stroke.from_points([[3.0, 4.0]]))
    assert link.degenerate
    assert np.all(np.isfinite(link.ends))


def test_contacts_of_a_leg_starting_inside_the_body() -> None:
    t = np.linspace(0, 2 * np.pi, 100)
    body = Stroke.from_points(np.c_[200 * np.cos(t), 60 * np.sin(t)])
    leg = Stroke.from_points(np.c_[np.full(30, 100.0), np.linspace(20, 150, 30)])
    far = Stroke.from_points(np.c_[np.linspace(600, 700, 20), np.zeros(20)])
    links = [link_geometry(s) for s in (body, leg, far)]
    contacts = contact_table(links)
    assert contacts.gap[0, 1] == 0.0 and contacts.gap[1, 0] == 0.0
    assert contacts.gap[0, 2] > 300
    # The leg meets the body at its top end, the body at its right half.
    top = int(np.argmin(links[1].ends[:, 1]))
    assert contacts.end_side[1, 0] == (-1.0 if top == 0 else 1.0)
    assert contacts.position[0, 1] > 0.2
