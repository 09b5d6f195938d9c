"""The animator over every motion and several body proportions: physics and gaits.

Each motion is played by cats of different sizes and facings; every frame
must keep bone lengths, stay above the ground line, keep planted feet still
and hold the joint limits. Gaits are checked by their footfalls.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from kiosk import bodyplans
from kiosk.animation import animate
from kiosk.animation.animate import _keep_tail_above_ground
from kiosk.animation.model import Animation
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX, NODE_NAMES, Skeleton
from kiosk.doodle.model import Segment
from kiosk.errors import UnusableInput
from kiosk.sketch.model import BONES, JOINT_INDEX, LEG_NAMES, Character
from tests.animation.conftest import MOTIONS
from tests.characters import make_cat

BODIES = [(1.0, "right"), (0.6, "right"), (1.4, "left")]
#: Joints a standing pose must give back exactly; a nearly straight drawn leg may come
#: back with its elbow on the anatomical side, a few pixels off.
STILL = [
    JOINT_INDEX[n]
    for n in (
        "root",
        "spine_3",
        "head",
        "tail_4",
        "fore_near_toe",
        "fore_far_toe",
        "rear_near_toe",
        "rear_far_toe",
    )
]


def _scaled(segments: list[Segment], scale: float, facing: str) -> list[Segment]:
    """The doodle drawn for a cat scaled about the origin and mirrored like ``make_cat``."""
    sign = 1.0 if facing == "right" else -1.0
    out = []
    for s in segments:
        out.append(
            Segment(
                s.type,
                s.t_start,
                s.t_end,
                sign * scale * s.x_start,
                sign * scale * s.x_end,
                apex_height=None if s.apex_height is None else scale * s.apex_height,
                apex_x=None if s.apex_x is None else sign * scale * s.apex_x,
                footholds=tuple(sign * scale * f for f in s.footholds),
                direction=sign * s.direction,
            )
        )
    return out


@cache
def _played(motion: str, scale: float, facing: str) -> Animation:
    cat = make_cat(scale=scale, facing=facing)
    return animate(cat, _scaled(MOTIONS[motion], scale, facing), fps=60.0)


def _nodes(animation: Animation) -> np.ndarray:
    return np.array([np.vstack([p.joints, p.ends]) for p in animation.frames])


def _contacts(animation: Animation) -> np.ndarray:
    return np.array([[p.contacts[leg] for leg in LEG_NAMES] for p in animation.frames])


@pytest.mark.parametrize("scale,facing", BODIES)
@pytest.mark.parametrize("motion", sorted(MOTIONS))
def test_physically_sane_in_every_frame(motion: str, scale: float, facing: str) -> None:
    _assert_sane(make_cat(scale=scale, facing=facing), _played(motion, scale, facing))


@settings(max_examples=30, deadline=None)
@given(
    motion=st.sampled_from(["walk", "trot", "gallop"]),
    species=st.sampled_from(["cat", "kitten", "dachshund", "horse"]),
    hips=st.floats(0.5, 6.0),
    pace=st.one_of(st.floats(0.3, 4.0), st.floats(4.0, 40.0)),
)
# Flicks that sank a walking or trotting body into the ground before a walk that fast ran.
@example(motion="walk", species="cat", hips=4.0, pace=12.0)
@example(motion="walk", species="horse", hips=6.0, pace=16.0)
@example(motion="trot", species="cat", hips=3.0, pace=24.0)
# A flicked gallop landing hind first, crouched low and pitched nose-up: the tail went 76 px
# through the ground (a dachshund's 95 px) before it was turned up onto the ground line.
@example(motion="gallop", species="cat", hips=5.5, pace=40.0)
@example(motion="gallop", species="dachshund", hips=5.0, pace=36.0)
def test_any_walk_trot_or_gallop_for_any_body_is_physically_sane(
    motion: str, species: str, hips: float, pace: float
) -> None:
    """``hips`` hip heights at ``pace`` hip heights a second, from standing to standing:
    short, fast segments included, where the planner may start and stop the body briskly
    instead of taking more steps (kiosk.animation.gait._SHAPES). Visitors' walk doodles
    go at most about 2 hip heights a second for a cat, but a flick goes 40: a walk that
    fast, which no leg could carry, is run (kiosk.animation.gait.gait_for); walked, its
    body sank to the ground and an elbow went 60 px below it. (A segment under two frames
    long shows no step at all: the body is where it ends a frame later.)"""
    seconds = hips / pace
    assume(seconds >= 2.0 / 60.0)
    cat = make_cat()
    hip = float(cat.joint("rear_near_toe")[1] - cat.joint("rear_near_hip")[1])
    segment = Segment(motion, 0.0, seconds, 650.0, 650.0 + hips * hip)
    body = bodyplans.body_for(species)
    animation = animate(cat, [segment], fps=60.0, body=body)
    _assert_sane(cat, animation, body.joint_limits)


def _assert_sane(
    cat: Character,
    animation: Animation,
    limits: dict[str, tuple[float, float]] | None = None,
    tolerance: float = 0.5,
) -> None:
    """Bone lengths, the ground line, planted feet still and on it, joint limits (the body
    plan's ``limits``, default the cat's), each to ``tolerance`` pixels."""
    nodes = _nodes(animation)
    # Bone lengths: those of the drawing, seen side-on (a pose turning round is projected
    # from its side view, Pose.turn, which has them).
    turning = np.array([p.turn is not None for p in animation.frames])
    side = np.array(
        [
            p.turn.side if p.turn is not None else np.vstack([p.joints, p.ends])
            for p in animation.frames
        ]
    )
    for parent, child in BONES:
        drawn = np.linalg.norm(cat.joint(child) - cat.joint(parent))
        vector = side[:, JOINT_INDEX[child]] - side[:, JOINT_INDEX[parent]]
        assert np.allclose(np.hypot(vector[:, 0], vector[:, 1]), drawn, atol=1e-6), (parent, child)
        vector = nodes[:, JOINT_INDEX[child]] - nodes[:, JOINT_INDEX[parent]]
        seen = np.hypot(vector[~turning, 0], vector[~turning, 1])
        assert np.allclose(seen, drawn, atol=1e-6), (parent, child)
    # Nothing below the ground line.
    assert nodes[..., 1].max() <= cat.ground_y + tolerance
    # Planted feet do not slide (in a turn round they pivot in place).
    contacts = _contacts(animation)
    same_facing = ~turning[1:] & ~turning[:-1]
    for k, (_, _, toe, toes_end) in enumerate(LEG_CHAINS.values()):
        both = contacts[1:, k] & contacts[:-1, k] & same_facing
        for node in (toe, toes_end):
            steps = np.linalg.norm(np.diff(nodes[:, NODE_INDEX[node]], axis=0), axis=1)
            assert steps[both].max(initial=0.0) <= tolerance, (LEG_NAMES[k], node)
        # ... and are on the ground.
        heights = cat.ground_y - nodes[:, NODE_INDEX[toe], 1]
        rest = cat.ground_y - cat.joint(toe)[1]
        assert np.allclose(heights[contacts[:, k]], rest, atol=tolerance)
    # Joint limits.
    skeleton = Skeleton.from_character(cat, limits=limits)
    angles = np.array([p.angles for p in animation.frames])
    assert np.all(angles >= skeleton.lower - 1e-9)
    assert np.all(angles <= skeleton.upper + 1e-9)


@pytest.mark.parametrize("motion", sorted(MOTIONS))
def test_frames_and_timing(motion: str) -> None:
    segments = MOTIONS[motion]
    animation = animate(make_cat(), segments, fps=30.0, speed=2.0)
    duration = sum(s.duration for s in segments) / 2.0
    assert animation.duration == pytest.approx(duration)
    assert len(animation.frames) == int(np.floor(duration * 30.0 + 1e-9)) + 1
    assert [p.t for p in animation.frames] == pytest.approx(
        [k / 30.0 for k in range(len(animation.frames))]
    )
    segment = [p.segment for p in animation.frames]
    assert segment == sorted(segment)
    assert set(segment) == set(range(len(segments)))


def _footfalls(animation: Animation) -> list[tuple[int, str]]:
    contacts = _contacts(animation)
    out = []
    for k, leg in enumerate(LEG_NAMES):
        for f in np.flatnonzero(contacts[1:, k] & ~contacts[:-1, k]) + 1:
            out.append((int(f), leg))
    return sorted(out)


def test_walk_is_a_four_beat_lateral_sequence() -> None:
    animation = _played("walk", 1.0, "right")
    order = [leg for _, leg in _footfalls(animation)]
    cycle = ["rear_near", "fore_near", "rear_far", "fore_far"]
    assert len(order) >= 8
    first = cycle.index(order[0])
    assert order == [cycle[(first + i) % 4] for i in range(len(order))]
    contacts = _contacts(animation)
    assert np.all(contacts.mean(axis=0) > 0.5)
    assert contacts.sum(axis=1).min() >= 2
    # The body gets to the end of the doodle.
    last = animation.frames[-1].joints
    centre = (last[JOINT_INDEX["root"]] + last[JOINT_INDEX["spine_3"]]) / 2.0
    assert centre[0] == pytest.approx(1250.0, abs=2.0)


def test_trot_moves_diagonal_pairs_together_and_lands_on_the_footholds() -> None:
    animation = _played("trot", 1.0, "right")
    contacts = _contacts(animation)
    near_fore, far_fore, near_rear, far_rear = contacts.T
    assert np.array_equal(near_fore, far_rear)
    assert np.array_equal(far_fore, near_rear)
    assert not np.array_equal(near_fore, far_fore)
    cat = make_cat()
    offset = cat.joint("fore_near_toe")[0] - (cat.joint("root")[0] + cat.joint("spine_3")[0]) / 2
    landings = [
        animation.frames[f].joints[JOINT_INDEX[f"{leg}_toe"], 0]
        for f, leg in _footfalls(animation)
        if leg.startswith("fore")
    ]
    for foothold in (800.0, 950.0, 1100.0):
        assert min(abs(x - offset - foothold) for x in landings) < 1.0


def test_gallop_is_rotary_with_a_suspension() -> None:
    animation = _played("gallop", 1.0, "right")
    contacts = _contacts(animation)
    steady = contacts[10:-10]
    assert (steady.sum(axis=1) == 0).any()
    order = [leg for _, leg in _footfalls(animation)]
    cycle = ["rear_near", "rear_far", "fore_far", "fore_near"]
    first = cycle.index(order[0])
    assert order == [cycle[(first + i) % 4] for i in range(len(order))]


def _body_centre(animation: Animation) -> np.ndarray:
    joints = np.array([p.joints for p in animation.frames])
    return (joints[:, JOINT_INDEX["root"]] + joints[:, JOINT_INDEX["spine_3"]]) / 2.0


@pytest.mark.parametrize("apex_height,apex_x", [(100.0, 800.0), (200.0, 850.0), (300.0, 900.0)])
def test_jump_follows_the_arc_under_gravity(apex_height: float, apex_x: float) -> None:
    cat = make_cat()
    segment = Segment("jump", 0.0, 1.2, 650.0, 1100.0, apex_height=apex_height, apex_x=apex_x)
    mpp = 0.3 / cat.standing_height
    animation = animate(cat, [segment], fps=120.0, metres_per_pixel=mpp)
    root = np.array([p.joints[JOINT_INDEX["root"]] for p in animation.frames])
    top = int(np.argmin(root[:, 1]))
    # The root rises by the doodle's apex height, about half-way between take-off and landing.
    assert cat.joint("root")[1] - root[top, 1] == pytest.approx(apex_height, rel=0.03)
    assert 650.0 < root[top, 0] < 1100.0
    # While no foot is down it follows a parabola under gravity at the animal's scale.
    contacts = _contacts(animation)
    flying = np.flatnonzero(contacts.sum(axis=1) == 0)
    assert len(flying) > 10
    times = np.array([p.t for p in animation.frames])[flying]
    fit = np.polyfit(times, root[flying, 1], 2, full=True)
    assert 2.0 * fit[0][0] * mpp == pytest.approx(9.80665, rel=0.02)
    assert np.sqrt(fit[1][0] / len(flying)) < 0.5  # pixels: a parabola, not a float
    # Front feet land first, at the arc's end.
    falls = _footfalls(animation)
    assert falls[0][1].startswith("fore")
    assert all(leg.startswith("fore") for _, leg in falls[:2])
    assert _body_centre(animation)[falls[0][0], 0] == pytest.approx(1100.0, abs=10.0)


def test_a_jump_drawn_slowly_does_not_float_and_one_drawn_fast_is_lower() -> None:
    cat = make_cat()
    mpp = 0.3 / cat.standing_height
    flights = []
    for duration in (1.0, 3.0):
        segment = Segment("jump", 0.0, duration, 650.0, 1000.0, apex_height=200.0, apex_x=825.0)
        animation = animate(cat, [segment], fps=120.0, metres_per_pixel=mpp)
        assert animation.duration == pytest.approx(duration)
        flying = _contacts(animation).sum(axis=1) == 0
        flights.append(flying.sum() / 120.0)
        assert all(animation.frames[-1].contacts.values())
    assert flights[1] == pytest.approx(flights[0], abs=0.02)  # same flight, more standing
    quick = Segment("jump", 0.0, 0.5, 650.0, 1000.0, apex_height=200.0, apex_x=825.0)
    animation = animate(cat, [quick], fps=120.0, metres_per_pixel=mpp)
    root = np.array([p.joints[JOINT_INDEX["root"], 1] for p in animation.frames])
    assert cat.joint("root")[1] - root.min() < 150.0


def test_higher_jump_crouches_deeper_and_takes_off_steeper() -> None:
    cat = make_cat()
    crouches, climbs, pitches = [], [], []
    for height in (80.0, 250.0, 400.0):
        segment = Segment("jump", 0.0, 1.0, 650.0, 1000.0, apex_height=height, apex_x=825.0)
        animation = animate(cat, [segment], fps=120.0)
        centre = _body_centre(animation)
        airborne = int(np.flatnonzero(_contacts(animation).sum(axis=1) == 0)[0])
        # The crouch is how low the hips go (the front rises about them before take-off).
        joints = np.array([p.joints for p in animation.frames])
        hips = joints[:, JOINT_INDEX["rear_near_hip"], 1]
        crouches.append(hips[:airborne].max() - hips[0])
        velocity = centre[airborne + 2] - centre[airborne]
        climbs.append(np.arctan2(-velocity[1], velocity[0]))
        joints = np.array([p.joints for p in animation.frames])
        body = joints[:, JOINT_INDEX["spine_3"]] - joints[:, JOINT_INDEX["root"]]
        pitches.append(np.arctan2(-body[:, 1], body[:, 0]).max())
    assert crouches[0] + 5.0 < crouches[1] <= crouches[2] + 0.5  # as deep as the legs allow
    assert climbs[0] < climbs[1] < climbs[2]
    assert pitches[0] < pitches[1] <= pitches[2] + 1e-3


def test_sit_lowers_the_pelvis_and_keeps_the_forelegs() -> None:
    cat = make_cat()
    animation = animate(cat, MOTIONS["sit"][:1])
    joints = np.array([p.joints for p in animation.frames])
    root_height = cat.ground_y - joints[-1, JOINT_INDEX["root"], 1]
    assert root_height <= 0.35 * (cat.ground_y - cat.joint("root")[1])
    for side in ("near", "far"):
        assert np.allclose(
            joints[:, JOINT_INDEX[f"fore_{side}_toe"]], cat.joint(f"fore_{side}_toe"), atol=0.5
        )
        assert all(p.contacts[f"fore_{side}"] for p in animation.frames)
    # The hind feet step forward under the body, then stay planted.
    assert not all(p.contacts["rear_near"] for p in animation.frames)
    assert all(animation.frames[-1].contacts.values())
    toe = joints[:, JOINT_INDEX["rear_near_toe"], 0]
    assert toe[-1] > cat.joint("rear_near_toe")[0] + 0.1 * cat.torso_length


def test_a_sit_holds_to_its_end_and_the_next_segment_gets_up() -> None:
    cat = make_cat()
    sit = Segment("sit", 0.0, 1.0, 650.0, 650.0)
    walk = Segment("walk", 1.0, 3.0, 650.0, 1250.0)
    animation = animate(cat, [sit, walk])
    rest_root = cat.ground_y - cat.joint("root")[1]
    height = np.array([cat.ground_y - p.joints[JOINT_INDEX["root"], 1] for p in animation.frames])
    times = np.array([p.t for p in animation.frames])
    seated = (times >= 0.7) & (times <= 1.0)
    assert np.all(height[seated] <= 0.35 * rest_root)
    # Getting up takes at least 0.3 s of the walk.
    up = times[np.flatnonzero(height >= 0.95 * rest_root - 2.0)]
    assert up[up > 0.5].min() >= 1.3
    # A stand after a sit is the pen held still: the animal keeps sitting.
    held = animate(cat, MOTIONS["sit"])
    last = held.frames[-1].joints
    assert cat.ground_y - last[JOINT_INDEX["root"], 1] <= 0.35 * rest_root


def test_moving_left_turns_the_cat_round() -> None:
    cat = make_cat()
    animation = animate(cat, [Segment("walk", 0.0, 2.0, 650.0, 200.0, direction=-1.0)])
    last = animation.frames[-1]
    assert last.direction == -1.0
    head, root = last.joints[JOINT_INDEX["head"]], last.joints[JOINT_INDEX["root"]]
    assert head[0] < root[0]
    assert _body_centre(animation)[-1, 0] == pytest.approx(200.0, abs=2.0)


def test_tail_follows_through_with_a_lag() -> None:
    cat = make_cat()
    animation = animate(cat, MOTIONS["jump"], fps=120.0)
    angles = np.array([p.angles for p in animation.frames])
    base = angles[:, NODE_INDEX["tail_1"]] - angles[0, NODE_INDEX["tail_1"]]
    tip = angles[:, NODE_INDEX["tail_end"]] - angles[0, NODE_INDEX["tail_end"]]
    lags = np.arange(0, 40)
    best = lags[np.argmax([np.dot(base[: len(base) - lag], tip[lag:]) for lag in lags])]
    assert best > 0


@pytest.mark.parametrize("motion", ["walk", "trot", "gallop"])
def test_getting_up_from_a_sit_to_go_back_the_other_way_moves_nothing_at_once(
    motion: str,
) -> None:
    """A sit ends with the body centre off the segment's origin (the test cat's sits back
    34 px); the next segment going the other way mirrors its frame about that origin. The
    whole animal jumped 68 px in the first frame of the walk, trot or gallop back."""
    cat = make_cat()
    segments = [
        Segment("sit", 0.0, 1.5, 650.0, 650.0),
        Segment(motion, 1.5, 3.0, 650.0, 250.0, direction=-1.0),
    ]
    animation = animate(cat, segments, fps=60.0)
    nodes = _nodes(animation)
    first = next(i for i, p in enumerate(animation.frames) if p.segment == 1)
    assert np.abs(nodes[first] - nodes[first - 1]).max() < 2.0
    _assert_sane(cat, animation)


_TAIL_NODES = [NODE_INDEX[n] for n in ("tail_1", "tail_2", "tail_3", "tail_4", "tail_end")]


@given(
    pitch=st.floats(-1.0, 1.0),
    drop=st.floats(0.0, 0.95),
    bend=st.floats(-0.8, 0.8),
)
def test_the_tail_lies_along_the_ground_rather_than_through_it(
    pitch: float, drop: float, bend: float
) -> None:
    """A body pitched ``pitch`` radians (nose up is negative in image coordinates), lowered
    ``drop`` of the way to the ground, its tail joints bent ``bend`` each: the tail is turned
    up, joint by joint, until no tail node is below the ground line (or a joint is at its
    limit); a tail already above it, and everything but the tail, are left as they were."""
    skeleton = Skeleton.from_character(make_cat())
    angles = skeleton.clip_angles(skeleton.rest_angles[None].copy())
    angles[0, NODE_INDEX["root"]] += pitch
    angles[0, _TAIL_NODES] += bend
    angles[:] = skeleton.clip_angles(angles)
    root = skeleton.node("root").copy()
    root[1] += drop * (skeleton.ground_y - root[1])
    roots = root[None]
    before = skeleton.forward(roots, angles)
    turned = angles.copy()
    _keep_tail_above_ground(skeleton, roots, turned)
    after = skeleton.forward(roots, turned)
    others = [i for i in range(len(NODE_NAMES)) if i not in _TAIL_NODES]
    assert np.array_equal(after[:, others], before[:, others])
    assert np.all(turned >= skeleton.lower - 1e-9) and np.all(turned <= skeleton.upper + 1e-9)
    if before[0, _TAIL_NODES, 1].max() <= skeleton.ground_y:
        assert np.array_equal(turned, angles)
    for node in _TAIL_NODES:
        at_limit = (
            min(
                abs(turned[0, node] - skeleton.lower[node]),
                abs(turned[0, node] - skeleton.upper[node]),
            )
            < 1e-9
        )
        parent_low = after[0, skeleton.parents[node], 1] > skeleton.ground_y + 1e-6
        assert after[0, node, 1] <= skeleton.ground_y + 1e-6 or at_limit or parent_low, node


def test_json_of_the_contract() -> None:
    cat = make_cat()
    animation = animate(cat, MOTIONS["walk"], fps=10.0)
    data = animation.to_json(cat.bones)
    assert data["fps"] == 10.0 and data["ground_y"] == 800.0
    frame = data["frames"][3]
    assert set(frame) >= {"t", "segment", "joints", "contacts"}
    assert len(frame["joints"]) == 26
    assert set(frame["contacts"]) == set(LEG_NAMES)


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize("motion", ["walk", "trot", "gallop", "jump", "sit", "stand"])
@pytest.mark.parametrize("species", ["cat", "horse"])
def test_a_flick_of_the_pen_animates(motion: str, species: str) -> None:
    """A segment a few frames long (an arc flicked in 40 ms is read as a walk) or none at
    all, going a long way: it used to stop the walk with a ValueError (the body's settling
    fade was longer than the segment) and warn of a division by zero in the jump."""
    cat = make_cat()
    for seconds in (0.0, 0.01, 0.04, 0.1):
        segment = (
            Segment(motion, 0.0, seconds, 650.0, 1250.0, apex_height=150.0, apex_x=950.0)
            if motion == "jump"
            else Segment(motion, 0.0, seconds, 650.0, 1250.0)
        )
        animation = animate(cat, [segment], fps=60.0, body=bodyplans.body_for(species))
        assert len(animation.frames) == int(seconds * 60.0 + 1e-9) + 1
        assert all(
            np.isfinite(p.joints).all() and np.isfinite(p.ends).all() for p in animation.frames
        )


def test_a_40_ms_flick_read_by_the_interpreter_animates() -> None:
    """examples/cat.inkml and an arc flicked in 40 ms: read as a walk, played in 3 frames."""
    from kiosk.doodle.interpret import interpret
    from kiosk.files.drawing import read_drawing
    from kiosk.sketch.recognize import recognize
    from kiosk.strokes import Stroke
    from tests.conftest import REPO

    cat = recognize(read_drawing(REPO / "examples" / "cat.inkml"))
    times = np.linspace(0.0, 0.04, 9)
    x = float(cat.joint("root")[0]) + np.linspace(0.0, 300.0, 9)
    y = cat.ground_y - 90.0 * np.sin(np.linspace(0.0, np.pi, 9))
    segments = interpret([Stroke.from_points(np.c_[x, y], times)], cat)
    assert [s.type for s in segments] == ["walk"]
    animation = animate(cat, segments, fps=60.0)
    assert len(animation.frames) == 3


def test_bad_arguments_are_unusable_input() -> None:
    cat = make_cat()
    with pytest.raises(UnusableInput):
        animate(cat, MOTIONS["walk"], fps=0.0)
    with pytest.raises(UnusableInput):
        animate(cat, MOTIONS["walk"], speed=-1.0)
    with pytest.raises(UnusableInput):
        animate(cat, [Segment("fly", 0.0, 1.0, 0.0, 1.0)])
    empty = animate(cat, [])
    assert len(empty.frames) == 1
    assert np.allclose(empty.frames[0].joints[STILL], cat.joints[STILL], atol=1e-6)


def test_walk_keeps_the_pace_of_the_pen() -> None:
    cat = make_cat()
    times = np.linspace(0.0, 3.0, 301)
    slow_then_fast = 650.0 + 600.0 * (times / 3.0) ** 2
    even = 650.0 + 600.0 * times / 3.0
    middles = []
    for xs in (slow_then_fast, even):
        path = np.c_[xs, 700.0 - 60.0 * np.abs(np.sin(times * np.pi * 4 / 3))]
        segment = Segment("walk", 0.0, 3.0, 650.0, 1250.0, path=path, path_times=times)
        animation = animate(cat, [segment])
        middles.append(_body_centre(animation)[len(animation.frames) // 2, 0])
        assert _body_centre(animation)[-1, 0] == pytest.approx(1250.0, abs=2.0)
    assert middles[0] < middles[1] - 40.0


@settings(max_examples=60, deadline=None)
@given(
    late=st.integers(0, 5),
    behind=st.floats(0.6, 12.0),
    height=st.floats(-0.4, 0.4),
    miss=st.floats(0.6, 1.5),
)
def test_a_foot_lands_when_it_reaches_its_goal_and_stands_when_it_nearly_does(
    late: int, behind: float, height: float, miss: float
) -> None:
    """A planned stance of 20 frames: a foot at the ground's height that comes in ``behind``
    its goal for the first ``late`` frames lands when it gets there; one that stays ``miss``
    pixels short of it the whole stance (a leg at its limits comes within about a pixel)
    stands all along; one held above its goal throughout never lands."""
    from types import SimpleNamespace

    from kiosk.animation.animate import _land_where_reached

    frames, leg = 30, LEG_NAMES.index("fore_near")
    toe = NODE_INDEX[LEG_CHAINS["fore_near"][2]]

    def landed(offsets: np.ndarray) -> np.ndarray:
        contacts = np.zeros((frames, 4), dtype=bool)
        contacts[5:25] = True
        goals = np.zeros((frames, 4, 2))
        goals[..., 1] = 100.0
        nodes = np.zeros((frames, len(NODE_NAMES), 2))
        nodes[:, toe] = goals[:, leg] + offsets
        plan = SimpleNamespace(contacts=contacts, goals=goals)
        _land_where_reached(plan, nodes, [0], None)  # type: ignore[arg-type]
        return np.asarray(plan.contacts[:, leg])

    offsets = np.zeros((frames, 2))
    offsets[5 : 5 + late] = (-behind, height)
    assert np.flatnonzero(landed(offsets))[[0, -1]].tolist() == [5 + late, 24]
    short = np.tile([-miss, abs(height)], (frames, 1))  # on the ground, not above its goal
    assert np.flatnonzero(landed(short))[[0, -1]].tolist() == [5, 24]
    above = np.tile([0.0, -miss], (frames, 1))
    assert not landed(above).any()
