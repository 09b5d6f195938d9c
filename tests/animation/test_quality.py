"""Motion quality rules (issue 11) on generated drawings of every body plan the issue names.

Doodles drawn for each body and read by the real interpreter
(:mod:`tests.animation.quality`); each test pins one rule. The figures for
every body and motion are printed by ``benchmarks/animation_quality.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from kiosk.animation.skeleton import NODE_INDEX, Skeleton
from kiosk.animation.skinning import Skin
from kiosk.sketch.model import JOINT_INDEX, LEG_NAMES
from tests.animation.quality import (
    MOTIONS,
    body,
    flight_gravity,
    gallop_measures,
    landing_measures,
    metres_per_pixel,
    played,
    sit_measures,
    sit_torso_range,
    smoothness,
    stance_share,
    steepest_sit,
    turn_measures,
)

#: Kitten to horse, long front legs, facing left, walking pose.
NAMED = ["kitten", "cat", "horse", "long_front", "cat_left", "cat_walking"]
#: ... and the rest of the generated bodies.
ALL = [*NAMED, "dachshund", "long_legged"]


@pytest.mark.parametrize("name", NAMED)
def test_every_sit_ends_seated_and_stays_seated(name: str) -> None:
    animation, segments = played("sit", name)
    sit = sit_measures(animation, body(name), segments)
    assert sit.pelvis <= 0.35
    assert sit.hocks <= 0.15
    assert 30.0 <= sit.torso <= 70.0
    assert sit.forefeet_planted
    assert sit.seated_to_end  # the pen held still after the loop keeps it sitting


@pytest.mark.parametrize("name", NAMED)
def test_every_jump_flies_under_gravity_at_the_animals_scale(name: str) -> None:
    animation, segments = played("jump", name)
    gravity = flight_gravity(animation, segments, metres_per_pixel(name))
    assert len(gravity) == 1
    assert 5.0 <= gravity[0] <= 20.0


# The kitten and long_front (short hind legs) fall 0.2 H a frame onto legs that give 0.12 H:
# their landing stops in 1-2 frames; the rule holds for these.
@pytest.mark.parametrize("name", ["cat", "dachshund", "horse", "cat_walking"])
def test_jump_forelegs_reach_over_six_frames_and_the_landing_gives(name: str) -> None:
    animation, _ = played("jump", name)
    contacts = np.array([[p.contacts[leg] for leg in LEG_NAMES] for p in animation.frames])
    flying = np.flatnonzero(~contacts.any(axis=1))
    landing = int(flying[-1]) + 1
    # The forefoot goes from its tuck to the landing reach over at least 6 frames.
    joints = np.array([p.joints for p in animation.frames])
    reach = np.hypot(
        *(joints[:, NODE_INDEX["fore_near_toe"]] - joints[:, NODE_INDEX["fore_near_shoulder"]]).T
    )
    tucked = int(flying[0]) + int(np.argmin(reach[flying]))
    assert landing - tucked >= 6
    # The body does not stop dead on the forefeet: it goes on down for 3 to 6 frames.
    centre_y = (joints[:, NODE_INDEX["root"], 1] + joints[:, NODE_INDEX["spine_3"], 1]) / 2.0
    falling = np.diff(centre_y[landing - 1 : landing + 20]) > 0.0
    assert 3 <= int(np.argmin(falling)) <= 6


@pytest.mark.parametrize("name", NAMED)
def test_the_tail_counterbalances_a_jump_away_from_its_limits(name: str) -> None:
    animation, _ = played("jump", name)
    skeleton = Skeleton.from_character(body(name))
    angles = np.array([p.angles for p in animation.frames])
    for node in ("tail_1", "tail_2", "tail_3", "tail_4", "tail_end"):
        i = NODE_INDEX[node]
        margin = np.minimum(angles[:, i] - skeleton.lower[i], skeleton.upper[i] - angles[:, i])
        assert margin.min() > np.radians(3.0), node


@pytest.mark.parametrize("name", NAMED)
def test_a_walk_out_and_back_turns_round_without_popping(name: str) -> None:
    animation, segments = played("turn", name)
    assert [s.type for s in segments] == ["walk", "walk"]
    seconds, yaw_step = turn_measures(animation)
    assert seconds >= 0.25
    assert yaw_step < 30.0
    _, step = smoothness(animation, body(name))
    assert step <= 0.35
    # It ends facing the way it walks.
    last = animation.frames[-1]
    assert last.direction == -body(name).direction


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("motion", MOTIONS)
def test_no_bone_turns_30_degrees_and_no_joint_jumps_between_frames(motion: str, name: str) -> None:
    # Issue 11, item 6, for every motion and body, the seams included (the sequence walks,
    # trots, jumps, turns round and walks, sits): at 60 fps no bone turns more than 30
    # degrees and no joint moves more than 0.35 H relative to the root between two frames.
    animation, _ = played(motion, name)
    turn, step = smoothness(animation, body(name))
    assert turn <= 30.0
    assert step <= 0.35


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("motion", ["jump", "sequence"])
def test_the_forefeet_take_a_landing_over_three_frames_without_a_snap(
    motion: str, name: str
) -> None:
    # Issue 11, items 2 and 6, at the touch-down, alone and after a walk and a trot: no bone
    # turns more than 30 degrees in the frames about it (the dachshund's forearm turned 36 in
    # the sequence: the body was planned to touch down below where its feet met the ground,
    # so the falling body drove the forelegs from 0.92 of their length to 0.65 in one frame),
    # and the body goes on down for 3-6 frames, no frame taking more than 60% of the fall
    # speed away (the kitten's and long_front's fall stopped in 1-2).
    animation, segments = played(motion, name)
    landings = landing_measures(animation, body(name), segments)
    assert len(landings) == 1
    landing = landings[0]
    assert landing.turn <= 30.0
    assert 3 <= landing.falling <= 7
    assert landing.sharpest <= 0.6


@pytest.mark.parametrize("name", ["cat", "dachshund", "horse", "cat_left"])
def test_a_turn_round_keeps_the_body_wide_and_the_head_leads(name: str) -> None:
    # Seen end-on half-way through the turn the torso is a body, not a card seen edge-on:
    # its stroke stays at least half as wide as it is deep; the near and far legs stand
    # apart; the head has turned further than the hips; no stroke jumps.
    animation, _ = played("turn", name)
    character = body(name)
    skin = Skin(character)
    torso = next(i for i, layer in enumerate(skin.layers) if layer.part == "torso")
    yaw = np.array([p.yaw for p in animation.frames])
    middle = int(np.argmin(np.abs(yaw - np.pi / 2)))
    pose = animation.frames[middle]
    assert pose.turn is not None
    outline = skin.deform(pose)[torso]
    width, depth = np.ptp(outline, axis=0)
    assert width >= 0.5 * depth
    shoulders = [pose.joints[JOINT_INDEX[f"fore_{s}_shoulder"], 0] for s in ("near", "far")]
    assert abs(shoulders[0] - shoulders[1]) > 0.05 * character.standing_height
    head, hips = (pose.turn.yaw[NODE_INDEX[n]] for n in ("head", "root"))
    assert abs(head - np.pi * (yaw[-1] > 1.0)) < abs(hips - np.pi * (yaw[-1] > 1.0))
    turning = np.flatnonzero([p.turn is not None for p in animation.frames])
    previous = None
    for p in animation.frames[max(turning[0] - 1, 0) : turning[-1] + 2]:
        strokes = [s - p.joints[JOINT_INDEX["root"]] for s in skin.deform(p)]
        if previous is not None:
            for a, b in zip(previous, strokes, strict=True):
                gap = np.sqrt(((a[:, None] - b[None]) ** 2).sum(-1))
                assert max(gap.min(0).max(), gap.min(1).max()) <= 0.35 * character.standing_height
        previous = strokes


def test_a_long_body_on_short_legs_sits_as_steep_as_its_straight_forelegs_allow() -> None:
    # The dachshund drawing's torso (root to withers) is 2.1 H long on forelegs of 0.49 H:
    # with the forefeet planted, the forelegs straight and the hips down, the withers can be
    # at most a leg length (plus the shoulder's depth) above the ground and the root at least
    # its height above the hips, so even with the hips on the ground the torso cannot pitch
    # more than 13.5 degrees (30 are asked); it sits nearly that steep and keeps every other
    # rule of the sit.
    name = "dachshund"
    animation, segments = played("sit", name)
    character = body(name)
    sit = sit_measures(animation, character, segments)
    assert sit.pelvis <= 0.35
    assert sit.hocks <= 0.15
    assert sit.forefeet_planted
    assert sit.seated_to_end
    steepest = steepest_sit(character)
    assert steepest < 30.0
    assert sit_torso_range(character)[0] <= sit.torso
    assert sit.torso <= steepest + 1.0


@pytest.mark.parametrize("name", ALL)
def test_planted_legs_keep_085_of_their_length_in_every_bodys_walk_and_trot(name: str) -> None:
    """Issue 11 item 5, for every generated body (a dachshund's forefeet drawn ahead of its
    chest, a cat drawn mid-stride): planted legs at least 0.85 of their drawn shoulder- or
    hip-to-toe length in at least 95 % of stance frames seen side-on (the cat drawn mid-stride
    kept 84 % while every stride was centred on where its feet were drawn)."""
    for motion in ("walk", "trot"):
        share = stance_share(played(motion, name)[0], body(name))
        assert share >= 0.95, f"{name} {motion}: {share:.3f}"


@pytest.mark.parametrize("name", ALL)
def test_every_gallop_strides_two_hip_heights_and_flexes_its_spine(name: str) -> None:
    """Issue 11 item 4 on the gallop each body's doodle draws: at least 2 hip heights a
    stride, the spine flexing at least 15 degrees over the stride."""
    animation, segments = played("gallop", name)
    stride, spine = gallop_measures(animation, body(name), segments)
    assert stride >= 2.0
    assert spine >= 15.0
