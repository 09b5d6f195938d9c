"""Joints between links: where the axes cross, or the midpoint when they are nearly parallel."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.sketch.geometry import link_geometry
from kiosk.sketch.model import RecognitionSettings
from kiosk.sketch.skeleton import joint_between
from kiosk.strokes import Stroke


def _line(a: np.ndarray, b: np.ndarray) -> Stroke:
    return Stroke.from_points(a + np.outer(np.linspace(0, 1, 40), b - a))


@settings(max_examples=100, deadline=None)
@given(
    st.floats(min_value=25.0, max_value=155.0),
    st.floats(min_value=0.0, max_value=360.0),
    st.floats(min_value=20.0, max_value=400.0),
)
def test_links_at_an_angle_join_where_their_axes_cross(
    angle: float, turn: float, length: float
) -> None:
    joint = np.array([50.0, 80.0])
    first = np.array([np.cos(np.radians(turn)), np.sin(np.radians(turn))])
    second_angle = np.radians(turn + angle)
    second = np.array([np.cos(second_angle), np.sin(second_angle)])
    # A small gap between the two links: the axes still cross at the joint.
    a = link_geometry(_line(joint + first * 0.05 * length, joint + first * length))
    b = link_geometry(_line(joint + second * 0.05 * length, joint + second * length))
    found = joint_between(a, b, joint, RecognitionSettings())
    np.testing.assert_allclose(found, joint, atol=1e-6 * length + 1e-6)


def test_nearly_parallel_links_join_at_the_midpoint_of_their_nearest_ends() -> None:
    a = link_geometry(_line(np.array([0.0, 0.0]), np.array([100.0, 0.0])))
    b = link_geometry(_line(np.array([110.0, 5.0]), np.array([210.0, 25.0])))  # 11 degrees
    found = joint_between(a, b, np.array([105.0, 2.5]), RecognitionSettings())
    np.testing.assert_allclose(found, [105.0, 2.5], atol=1e-6)
