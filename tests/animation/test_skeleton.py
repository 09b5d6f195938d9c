"""Forward kinematics of the bone tree reproduces the drawing and keeps bone lengths."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.animation.skeleton import NODE_INDEX, Skeleton, held_leg, two_link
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


@settings(max_examples=80, deadline=None)
@given(
    first=st.floats(5.0, 80.0),
    second=st.floats(5.0, 80.0),
    angle=st.floats(-np.pi, np.pi),
    share=st.floats(0.0, 1.0),
    side=st.sampled_from([-1.0, 1.0]),
)
def test_two_link_reaches_any_target_in_range_with_its_own_link_lengths(
    first: float, second: float, angle: float, share: float, side: float
) -> None:
    shortest, longest = abs(first - second) + 1e-3, first + second - 1e-3
    distance = shortest + share * (longest - shortest)
    base = np.array([[10.0, -4.0]])
    target = base + distance * np.array([[np.cos(angle), np.sin(angle)]])
    direction, joint = two_link(base, target, first, second, side)
    assert np.allclose(np.hypot(*(joint - base).T), first)
    assert np.allclose(np.hypot(*(target - joint).T), second, atol=1e-6 * (first + second))
    assert np.allclose(joint, base + first * np.c_[np.cos(direction), np.sin(direction)])
    # The bend goes to ``side``: the joint lies on that side of the base-to-target line.
    (ax, ay), (bx, by) = (target - base)[0], (joint - base)[0]
    cross = ax * by - ay * bx
    assert np.sign(cross) == side or share > 0.999


def test_held_leg_keeps_the_third_joint_straight_and_reaches_the_goal() -> None:
    base = np.array([[0.0, 0.0], [3.0, 1.0]])
    goal = np.array([[5.0, 60.0], [-8.0, 55.0]])
    lengths, straight = (30.0, 22.0, 12.0), 0.2
    upper, lower = held_leg(base, goal, lengths, straight, side=1.0)
    elbow = base + lengths[0] * np.c_[np.cos(upper), np.sin(upper)]
    wrist = elbow + lengths[1] * np.c_[np.cos(lower), np.sin(lower)]
    heel = lower + straight
    toe = wrist + lengths[2] * np.c_[np.cos(heel), np.sin(heel)]
    assert np.allclose(toe, goal)
