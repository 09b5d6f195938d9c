"""Forward kinematics of the bone tree reproduces the drawing and keeps bone lengths."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.animation.skeleton import NODE_INDEX, Skeleton
from tests.characters import make_cat


def _rest_nodes(skeleton: Skeleton) -> np.ndarray:
    root = skeleton.node("root")[None]
    return skeleton.forward(root, skeleton.rest_angles[None])[0]


def test_rest_pose_reproduces_the_drawing() -> None:
    cat = make_cat()
    skeleton = Skeleton.from_character(cat)
    nodes = _rest_nodes(skeleton)
    assert np.allclose(nodes[:26], cat.joints, atol=1e-9)
    assert np.allclose(nodes[26:], cat.ends, atol=1e-9)


def test_left_facing_cat_is_canonical_right() -> None:
    right = Skeleton.from_character(make_cat())
    left = Skeleton.from_character(make_cat(facing="left"))
    assert left.mirror == -1.0
    assert np.allclose(left.rest, right.rest)
    assert np.allclose(left.rest_angles, right.rest_angles)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-0.5, 0.5), min_size=32, max_size=32),
    st.floats(0.5, 2.0),
)
def test_bone_lengths_do_not_depend_on_angles(offsets: list[float], scale: float) -> None:
    skeleton = Skeleton.from_character(make_cat(scale=scale))
    angles = skeleton.rest_angles + np.array(offsets)
    nodes = skeleton.forward(np.array([[10.0, 20.0]]), angles[None])[0]
    parents = skeleton.parents
    child = np.flatnonzero(parents >= 0)
    lengths = np.linalg.norm(nodes[child] - nodes[parents[child]], axis=1)
    assert np.allclose(lengths, skeleton.lengths[child], atol=1e-9)
    assert np.allclose(nodes[NODE_INDEX["root"]], [10.0, 20.0])


def test_limits_contain_the_rest_pose() -> None:
    skeleton = Skeleton.from_character(make_cat())
    assert np.all(skeleton.lower <= skeleton.rest_angles)
    assert np.all(skeleton.rest_angles <= skeleton.upper)
    assert np.array_equal(skeleton.clip_angles(skeleton.rest_angles), skeleton.rest_angles)
