"""Linear blend skinning: the drawing rides on the skeleton and bends with the spine and tail."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.animation import animate
from kiosk.animation.model import Pose
from kiosk.animation.skinning import LEG_PARTS, Skin, _chain_weights, _thin, bind, deform
from kiosk.doodle.model import Segment
from kiosk.sketch.model import JOINT_INDEX, LEG_NAMES, PART_NAMES
from tests.characters import make_cat

CONTACTS = dict.fromkeys(LEG_NAMES, True)


def _rest_pose(cat) -> Pose:  # type: ignore[no-untyped-def]
    return Pose(0.0, 0, cat.joints.copy(), cat.ends.copy(), CONTACTS, direction=cat.direction)


def _bound_points(cat, skin: Skin) -> list[np.ndarray]:  # type: ignore[no-untyped-def]
    return [
        _thin(cat.strokes[layer.stroke].points, cat.strokes[layer.stroke].pressure, 5.0)[0]
        for layer in skin.layers
    ]


def test_rest_pose_gives_the_drawing_back() -> None:
    cat = make_cat()
    cat.annotations[0] = "head"  # any stroke may also be an annotation; here: bind it twice
    skin = bind(cat)
    for placed, drawn in zip(skin.deform(_rest_pose(cat)), _bound_points(cat, skin), strict=True):
        assert np.allclose(placed, drawn, atol=1e-9)


def test_layers_are_every_stroke_then_far_legs() -> None:
    cat = make_cat()
    skin = bind(cat)
    kinds = [layer.layer for layer in skin.layers]
    assert kinds == ["body"] * len(PART_NAMES) + ["far"] * len(LEG_PARTS)
    assert [layer.part for layer in skin.layers[len(PART_NAMES) :]] == list(LEG_PARTS)


@settings(max_examples=50, deadline=None)
@given(st.floats(-3.0, 3.0), st.floats(-500.0, 500.0), st.floats(-500.0, 500.0))
def test_a_rigid_motion_of_the_skeleton_moves_the_drawing_rigidly(
    angle: float, dx: float, dy: float
) -> None:
    cat = make_cat()
    skin = bind(cat)
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])

    def move(points: np.ndarray) -> np.ndarray:
        return points @ rotation.T + [dx, dy]

    pose = Pose(0.0, 0, move(cat.joints), move(cat.ends), CONTACTS, direction=1.0)
    for placed, drawn in zip(skin.deform(pose), _bound_points(cat, skin), strict=True):
        assert np.allclose(placed, move(drawn), atol=1e-6)


def test_a_turned_round_pose_mirrors_the_drawing() -> None:
    cat = make_cat()
    skin = bind(cat)
    mirror = np.array([-1.0, 1.0])
    pose = Pose(0.0, 0, cat.joints * mirror, cat.ends * mirror, CONTACTS, direction=-1.0)
    for placed, drawn in zip(skin.deform(pose), _bound_points(cat, skin), strict=True):
        assert np.allclose(placed, drawn * mirror, atol=1e-6)
    inferred = Pose(0.0, 0, pose.joints, pose.ends, CONTACTS)  # direction not given
    assert np.allclose(np.vstack(skin.deform(inferred)), np.vstack(skin.deform(pose)))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 400.0), min_size=1, max_size=30), st.floats(-50.0, 50.0))
def test_chain_weights_blend_neighbours_and_sum_to_one(xs: list[float], y: float) -> None:
    chain = np.array([[0.0, 0.0], [100.0, 0.0], [200.0, 0.0], [300.0, 0.0]])
    points = np.c_[np.array(xs), np.full(len(xs), y)]
    bones, weights = _chain_weights(points, chain)
    assert np.allclose(weights.sum(axis=1), 1.0)
    assert np.all(weights >= -1e-12)
    assert np.all(np.abs(bones[:, 1] - bones[:, 0]) == 1)
    # A point at a bone's middle belongs to that bone alone.
    middle, _ = _chain_weights(np.array([[150.0, 0.0]]), chain)
    assert 1 in middle[0]


def test_a_bending_spine_bends_the_torso_smoothly() -> None:
    cat = make_cat()
    skin = bind(cat)
    animation = animate(cat, [Segment("gallop", 0.0, 1.0, 650.0, 1650.0)])
    torso = next(i for i, layer in enumerate(skin.layers) if layer.part == "torso")
    rest_gaps = np.hypot(*np.diff(_bound_points(cat, skin)[torso], axis=0).T).max()
    for pose in animation.frames[::5]:
        points = skin.deform(pose)[torso]
        gaps = np.hypot(*np.diff(points, axis=0).T)
        assert gaps.max() < 2.5 * rest_gaps


def test_far_leg_copies_follow_the_far_legs_only() -> None:
    cat = make_cat()
    skin = bind(cat)
    joints = cat.joints.copy()
    joints[JOINT_INDEX["fore_far_toe"]] += [30.0, -20.0]
    pose = Pose(0.0, 0, joints, cat.ends.copy(), CONTACTS, direction=1.0)
    placed = skin.deform(pose)
    drawn = _bound_points(cat, skin)
    for i, layer in enumerate(skin.layers):
        moved = not np.allclose(placed[i], drawn[i])
        assert moved == (layer.layer == "far" and layer.part in ("fore_heel", "fore_toes"))


def test_annotations_ride_on_their_part() -> None:
    cat = make_cat()
    from kiosk.strokes import Stroke

    ear = Stroke.from_points([[880.0, 450.0], [890.0, 430.0], [900.0, 452.0]])
    cat.strokes = [*cat.strokes, ear]
    cat.annotations[len(cat.strokes) - 1] = "head"
    skin = bind(cat)
    layer = next(i for i, kind in enumerate(skin.layers) if kind.layer == "annotation")
    head = next(
        i for i, kind in enumerate(skin.layers) if kind.part == "head" and kind.layer == "body"
    )
    animation = animate(cat, [Segment("walk", 0.0, 1.5, 650.0, 1000.0)])
    for pose in animation.frames[::10]:
        placed = skin.deform(pose)
        # The ear keeps its distance from the head outline.
        gap = np.linalg.norm(placed[layer][:, None] - placed[head][None], axis=2).min()
        assert (
            abs(
                gap
                - np.linalg.norm(ear.points[:, None] - cat.strokes[0].points[None], axis=2).min()
            )
            < 1e-6
        )
    assert len(deform(cat, animation.frames[0], skin)) == len(skin.layers)
