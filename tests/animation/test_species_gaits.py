"""Every species and mix keeps the animation's rules; each gallops its own way; size sets timing."""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from kiosk import bodyplans
from kiosk.animation import animate
from kiosk.animation.body import BodyPlan
from kiosk.animation.gait import predicted_frequency
from kiosk.animation.model import Animation
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX, Skeleton
from kiosk.doodle.model import Segment
from kiosk.sketch.model import LEG_NAMES, Character
from tests.characters import make_cat

SEGMENTS = {
    "walk": Segment("walk", 0.0, 2.5, 650.0, 1250.0),
    "trot": Segment("trot", 0.0, 1.6, 650.0, 1300.0, footholds=(800.0, 950.0, 1100.0)),
    "gallop": Segment("gallop", 0.0, 1.8, 650.0, 2050.0, footholds=(950.0, 1350.0, 1750.0)),
}
BODIES = ("cat", "kitten", "dog", "dachshund", "horse", "cat:0.5,horse:0.5")


def _body(name: str) -> BodyPlan:
    return bodyplans.choose(mix=name) if ":" in name else bodyplans.body_for(name)


@cache
def _played(body: str, motion: str) -> Animation:
    return animate(make_cat(), [SEGMENTS[motion]], fps=60.0, body=_body(body))


def _contacts(animation: Animation) -> np.ndarray:
    return np.array([[p.contacts[leg] for leg in LEG_NAMES] for p in animation.frames])


def _nodes(animation: Animation) -> np.ndarray:
    return np.array([np.vstack([p.joints, p.ends]) for p in animation.frames])


def _lift_times(animation: Animation) -> list[np.ndarray]:
    contacts = _contacts(animation)
    times = np.array([p.t for p in animation.frames])
    return [times[1:][contacts[:-1, k] & ~contacts[1:, k]] for k in range(4)]


def _frequency(animation: Animation) -> float:
    intervals = [np.diff(t) for t in _lift_times(animation) if len(t) >= 2]
    return 1.0 / float(np.median(np.concatenate(intervals)))


@pytest.mark.parametrize("body", BODIES)
@pytest.mark.parametrize("motion", list(SEGMENTS))
def test_every_body_keeps_the_rules(body: str, motion: str) -> None:
    cat = make_cat()
    animation = _played(body, motion)
    nodes = _nodes(animation)
    contacts = _contacts(animation)
    skeleton = Skeleton.from_character(cat)
    # Bone lengths are the drawing's.
    parents = skeleton.parents
    for i in np.flatnonzero(parents >= 0):
        length = np.linalg.norm(nodes[:, i] - nodes[:, parents[i]], axis=1)
        assert np.allclose(length, skeleton.lengths[i], atol=1e-6)
    assert nodes[..., 1].max() <= cat.ground_y + 0.5
    for k, (_, _, toe, _) in enumerate(LEG_CHAINS.values()):
        held = contacts[1:, k] & contacts[:-1, k]
        steps = np.linalg.norm(np.diff(nodes[:, NODE_INDEX[toe]], axis=0), axis=1)
        assert steps[held].max(initial=0.0) <= 0.5
    if motion == "walk":
        assert contacts.sum(axis=1).min() >= 2
        assert contacts.mean() > 0.5
    if motion == "trot":
        assert np.array_equal(contacts[:, 0], contacts[:, 3])
        assert np.array_equal(contacts[:, 1], contacts[:, 2])
    if motion == "gallop":
        assert (contacts.sum(axis=1) == 0).any()  # suspension


@pytest.mark.parametrize("body", BODIES)
def test_planted_legs_keep_their_length_in_walk_and_trot(body: str) -> None:
    cat = make_cat()
    for motion in ("walk", "trot"):
        animation = _played(body, motion)
        nodes, contacts = _nodes(animation), _contacts(animation)
        ratios = []
        for k, (base, _, toe, _) in enumerate(LEG_CHAINS.values()):
            rest = np.linalg.norm(cat.joint(toe) - cat.joint(base))
            planted = contacts[:, k]
            length = nodes[planted, NODE_INDEX[toe]] - nodes[planted, NODE_INDEX[base]]
            ratios.extend(np.linalg.norm(length, axis=1) / rest)
        assert np.mean(np.array(ratios) >= 0.85) >= 0.95


def _first_landings(animation: Animation) -> list[str]:
    contacts = _contacts(animation)
    landed = []
    for f in range(1, len(contacts)):
        for k in range(4):
            if contacts[f, k] and not contacts[f - 1, k] and LEG_NAMES[k] not in landed:
                landed.append(LEG_NAMES[k])
    return landed


def test_a_horse_gallops_transverse_and_a_cat_rotary() -> None:
    # From the first hind landing: rotary LH RH RF LF, transverse LH RH LF RF.
    cat = _first_landings(_played("cat", "gallop"))
    horse = _first_landings(_played("horse", "gallop"))
    assert cat == ["rear_near", "rear_far", "fore_far", "fore_near"]
    assert horse == ["rear_near", "rear_far", "fore_near", "fore_far"]


def test_a_slow_horse_gallop_is_a_three_beat_canter() -> None:
    # Drawn clearly slowly for a horse (Froude number about 0.1: a horse would walk).
    segment = Segment("gallop", 0.0, 3.0, 650.0, 1250.0)
    animation = animate(make_cat(), [segment], body=bodyplans.body_for("horse"))
    contacts = _contacts(animation)
    # The right hind and the left fore (near) land together: three beats.
    assert np.array_equal(contacts[:, 0], contacts[:, 3])
    assert not np.array_equal(contacts[:, 1], contacts[:, 2])


def test_a_horse_strides_less_often_than_a_cat_and_a_mix_in_between() -> None:
    for motion in ("walk",):
        cat = _frequency(_played("cat", motion))
        horse = _frequency(_played("horse", motion))
        mix = _frequency(_played("cat:0.5,horse:0.5", motion))
        assert horse <= 0.7 * cat
        assert horse <= mix <= cat


def _strides_per_second(animation: Animation) -> float:
    """Lift-offs per foot over the animation's duration (a fractional count of strides)."""
    return float(np.mean([len(t) for t in _lift_times(animation)])) / animation.duration


def _example(
    doodle: str, species: str | None, mix: str | None = None
) -> tuple[Character, Animation]:
    """examples/cat.inkml and examples/``doodle``.inkml as ``animate`` loads them."""
    import argparse

    from kiosk.cli.animate import load
    from tests.conftest import REPO

    args = argparse.Namespace(
        cat=str(REPO / "examples" / "cat.inkml"),
        doodle=str(REPO / "examples" / f"{doodle}.inkml"),
        fps=60.0,
        speed=1.0,
        config=None,
        species=species,
        mix=mix,
    )
    return load(args)


@pytest.mark.parametrize("doodle", ["walk", "trot", "gallop"])
def test_on_the_example_doodles_a_horse_strides_at_most_0_7_times_as_often_as_a_cat(
    doodle: str,
) -> None:
    """The example drawing and doodle files, as --species cat / horse / --mix: the trot's
    drawn ground touches and a short walk both used to give the horse as many strides as the
    cat (whole cycles: 4 against 3 in the trot, 0.75)."""
    rates = {}
    for species, mix in (("cat", None), ("horse", None), (None, "cat:0.5,horse:0.5")):
        rates[species or "mix"] = _strides_per_second(_example(doodle, species, mix)[1])
    assert rates["horse"] <= 0.7 * rates["cat"], rates
    # In between (a gallop's whole cycles may give the mix the same count as one of them).
    assert rates["horse"] <= rates["mix"] <= rates["cat"], rates


def test_on_the_example_walk_a_horse_takes_the_steps_its_timing_asks_and_keeps_its_legs() -> None:
    """examples/cat.inkml walking examples/walk.inkml as a horse: 2.6 hip heights in 1.9 s
    from standing to standing. Its timing asks for two cycles; with the body easing in
    and out over the whole segment the far hind foot landed 0.76 leg ahead of where it
    stands while the body came on, so the planner took a quarter cycle more, and still
    stretched a foreleg 0.92 of its drawn length ahead of its shoulder, the withers down to
    0.44 of their height (stance 0.94). A body that starts and stops briskly keeps two
    cycles."""
    from tests.animation.quality import stance_share

    character, animation = _example("walk", "horse")
    assert [len(t) for t in _lift_times(animation)] == [2, 2, 2, 2]
    assert stance_share(animation, character) >= 0.95
    nodes, contacts = _nodes(animation), _contacts(animation)
    for k, (base, _, toe, _) in enumerate(LEG_CHAINS.values()):
        drawn = np.linalg.norm(character.joint(toe) - character.joint(base))
        ahead = np.abs(nodes[:, NODE_INDEX[toe], 0] - nodes[:, NODE_INDEX[base], 0])[contacts[:, k]]
        height = (nodes[:, NODE_INDEX[toe], 1] - nodes[:, NODE_INDEX[base], 1])[contacts[:, k]]
        standing = character.joint(toe)[1] - character.joint(base)[1]
        assert ahead.max() <= 0.8 * drawn, base
        assert height.min() >= 0.6 * standing, base


def test_stride_frequency_follows_dynamic_similarity() -> None:
    from kiosk.animation.animate import _context

    skeleton = Skeleton.from_character(make_cat())
    for body in BODIES:
        plan = _body(body)
        for motion in ("walk", "trot"):
            segment = SEGMENTS[motion]
            context = _context(
                skeleton,
                segment,
                0,
                np.zeros(1),
                segment.duration,
                1.0,
                1.0,
                True,
                plan.standing_height_m / skeleton.standing_height,
                plan,
            )
            predicted = predicted_frequency(context)
            measured = _frequency(_played(body, motion))
            assert 1 / 1.6 <= measured / predicted <= 1.6, (body, motion)


def test_a_horse_keeps_its_carpus_straight_in_stance() -> None:
    animation = _played("horse", "walk")
    contacts = _contacts(animation)
    angles = np.array([p.angles for p in animation.frames])
    rest = Skeleton.from_character(make_cat()).rest_angles
    for k, leg in enumerate(("fore_near", "fore_far")):
        carpus = NODE_INDEX[LEG_CHAINS[leg][1][2]]
        planted = contacts[:, k]
        assert np.abs(angles[planted, carpus] - rest[carpus]).max() < 0.03


@pytest.mark.parametrize("body", ["cat", "horse"])
def test_the_gallop_spine_flexes_as_the_feet_gather(body: str) -> None:
    animation = _played(body, "gallop")
    nodes = _nodes(animation)
    first = nodes[:, NODE_INDEX["spine_1"]] - nodes[:, NODE_INDEX["root"]]
    last = nodes[:, NODE_INDEX["spine_3"]] - nodes[:, NODE_INDEX["spine_2"]]
    flexion = np.degrees(np.arctan2(first[:, 1], first[:, 0]) - np.arctan2(last[:, 1], last[:, 0]))
    middle = slice(len(flexion) // 5, 4 * len(flexion) // 5)
    assert np.ptp(flexion[middle]) >= 15.0
    fore = (nodes[:, NODE_INDEX["fore_near_toe"], 0] + nodes[:, NODE_INDEX["fore_far_toe"], 0]) / 2
    hind = (nodes[:, NODE_INDEX["rear_near_toe"], 0] + nodes[:, NODE_INDEX["rear_far_toe"], 0]) / 2
    spread = fore - hind
    # Flexed (arched up) when the feet gather under the body, extended when they reach out.
    middle_y = (nodes[:, NODE_INDEX["spine_1"], 1] + nodes[:, NODE_INDEX["spine_2"], 1]) / 2
    chord_y = (nodes[:, NODE_INDEX["root"], 1] + nodes[:, NODE_INDEX["spine_3"], 1]) / 2
    arch = chord_y - middle_y
    assert np.corrcoef(spread[middle], arch[middle])[0, 1] < -0.5


def _duty(animation: Animation) -> float:
    """Share of the stepping time (first lift-off to last landing) the feet are down."""
    contacts = _contacts(animation)
    moving = np.flatnonzero(~contacts.all(axis=1))
    return float(contacts[moving[0] : moving[-1] + 1].mean())


@pytest.mark.parametrize("body", ["cat", "horse"])
@pytest.mark.parametrize("motion", ["walk", "trot", "gallop"])
def test_the_duty_factor_falls_as_speed_rises(body: str, motion: str) -> None:
    plan = _body(body)
    slow = animate(make_cat(), [Segment(motion, 0.0, 3.0, 650.0, 1250.0)], body=plan)
    # A fast walk at 1.5 hip heights a second over 2.8 s (a horse's Froude number 0.3): a
    # horse trots from 0.35 (kiosk.animation.gait.gait_for), and much shorter it could walk
    # it only in a scurry, and trots (kiosk.animation.gait.plan_drawn).
    if motion == "walk":
        fast = animate(make_cat(), [Segment(motion, 0.0, 2.8, 650.0, 1650.0)], body=plan)
    else:
        fast = animate(make_cat(), [Segment(motion, 0.0, 1.2, 650.0, 1850.0)], body=plan)
    assert _duty(fast) < _duty(slow) - 0.02
    if motion == "walk":
        assert _duty(fast) > 0.5


def test_a_walk_the_legs_could_take_only_in_a_scurry_is_trotted() -> None:
    """A horse walking the test cat 2.6 hip heights a second for 1.2 s (Froude number 0.9):
    its legs can keep their reach only in quick short steps, 1.8 times the rate dynamic
    similarity gives its size, so it trots at about its own rate; the cat walks it."""
    from kiosk.animation.body import GAIT_NAMES
    from kiosk.animation.gait import SCURRY
    from kiosk.animation.plan import CONTROLLERS

    segment = Segment("walk", 0.0, 1.2, 650.0, 1400.0)
    played: dict[str, dict[str, float]] = {}
    walk = CONTROLLERS["walk"]
    for name in ("cat", "horse"):
        animation = animate(make_cat(), [segment], body=bodyplans.body_for(name))
        notes = walk(_context_of(segment, name)).notes
        played[name] = notes
        rate = 1.0 / (notes["period"] * notes["predicted_frequency"])
        assert rate <= SCURRY, name
        contacts = _contacts(animation)
        # Diagonal pairs (near fore and far hind, far fore and near hind) step together.
        together = min(
            float(np.mean(contacts[:, 0] == contacts[:, 3])),
            float(np.mean(contacts[:, 1] == contacts[:, 2])),
        )
        if name == "horse":
            assert GAIT_NAMES[int(notes["gait"])] == "trot"
            assert together >= 0.95
        else:
            assert GAIT_NAMES[int(notes["gait"])] == "walk"
            assert together < 0.9
    assert played["horse"]["froude"] > 0.8


def _context_of(segment: Segment, species: str):  # type: ignore[no-untyped-def]
    """``segment`` of the test cat as ``species``, as ``animate`` sets it up."""
    from kiosk.animation.animate import _context

    body = bodyplans.body_for(species)
    skeleton = Skeleton.from_character(make_cat(), limits=body.joint_limits)
    mpp = body.standing_height_m / skeleton.standing_height
    times = np.arange(0.0, segment.duration + 1e-9, 1 / 60)
    return _context(skeleton, segment, 0, times, segment.duration, 1.0, 1.0, True, mpp, body)


def test_a_horse_gallop_drawn_at_a_doodles_usual_pace_is_transverse() -> None:
    # About 2 body lengths a second for the drawing (Froude number about 0.37 for a horse):
    # slow for a horse, but a gallop all the same; only a clearly slow one canters.
    segment = Segment("gallop", 0.0, 2.5, 650.0, 1650.0)
    animation = animate(make_cat(), [segment], body=bodyplans.body_for("horse"))
    assert _first_landings(animation) == ["rear_near", "rear_far", "fore_near", "fore_far"]


@pytest.mark.parametrize("body", BODIES)
def test_a_gallop_strides_about_two_hip_heights_or_more(body: str) -> None:
    # Issue 11 asks for 2 hip heights; issue 10 for timing within 1.6x of dynamic
    # similarity. Whole cycles over a 1.8 s segment give the cat-sized bodies 3 strides of
    # 1.86 h (2 strides would be 2.1x too slow for their size; 1.94 h while the first and
    # last cycle still started and stopped with one long leap); the dog takes them too (the
    # doodle's three ground touches ask for a third cycle); the larger ones take 2 h+.
    cat = make_cat()
    hip = cat.ground_y - cat.joint("rear_near_hip")[1]
    segment = SEGMENTS["gallop"]
    speed = (segment.x_end - segment.x_start) / segment.duration
    stride = speed / _frequency(_played(body, "gallop")) / hip
    assert stride >= (2.0 if body in ("horse", "cat:0.5,horse:0.5") else 1.85)


@pytest.mark.parametrize("name", ["kitten", "cat", "dachshund", "horse", "long_front"])
def test_the_head_is_held_steady_in_a_gallop(name: str) -> None:
    from tests.animation.quality import body as drawn
    from tests.animation.quality import played

    animation, _ = played("gallop", name)
    head = np.array([p.joints[NODE_INDEX["head"], 1] for p in animation.frames])
    middle = head[len(head) // 4 : 3 * len(head) // 4]
    assert np.ptp(middle) <= 0.15 * drawn(name).standing_height


@pytest.mark.parametrize("body", ["cat", "horse"])
@pytest.mark.parametrize("motion", ["walk", "trot", "gallop"])
def test_a_gait_starts_from_the_same_standing_pose_whatever_follows(body: str, motion: str) -> None:
    # A live animation shows the first frame before the segment is fully read: the leg
    # smoothing must not make it depend on the rest of the segment.
    short = Segment(motion, 0.0, 0.8, 650.0, 900.0, footholds=(750.0, 850.0))
    long = Segment(motion, 0.0, 1.5, 650.0, 1100.0, footholds=(750.0, 850.0, 1000.0))
    plan = _body(body)
    first = [animate(make_cat(), [s], fps=60.0, body=plan).frames[0] for s in (short, long)]
    assert np.array_equal(first[0].joints, first[1].joints)
    assert np.array_equal(first[0].ends, first[1].ends)


def _longest_flight(animation: Animation) -> float:
    """Seconds of the longest stretch with no foot on the ground."""
    off = ~_contacts(animation).any(axis=1)
    longest = run = 0
    for frame_off in off:
        run = run + 1 if frame_off else 0
        longest = max(longest, run)
    return longest / animation.fps


@pytest.mark.parametrize("body", BODIES)
def test_a_gallop_or_trot_starts_and_stops_without_a_long_leap(body: str) -> None:
    """The first and last cycle bring the feet's lift-offs together (an animal setting off
    steps with all four feet sooner) but not into one leap: a horse's trot started with all
    four feet off the ground for 0.55 s, its gallop for 0.7 s (a real one flies 0.1-0.2 s)."""
    trot = _longest_flight(_played(body, "trot"))
    assert trot <= 0.15, trot  # was 0.27 s for the horse
    gallop = _longest_flight(_played(body, "gallop"))
    # Was 0.35 s for the dog; a horse's steady strides here fly 0.17 s, its first 0.37 s.
    assert gallop <= (0.4 if "horse" in body else 0.25), gallop


def test_a_gallop_after_a_sit_gets_up_without_floating() -> None:
    """Getting up from a sit lifted every foot that moved at all during the get-up, so a
    gallop (whose feet all swing soon) got up with all four feet off the ground for most of
    a second; now only a foot the sit drew elsewhere steps."""
    segments = [
        Segment("sit", 0.0, 1.0, 650.0, 650.0),
        Segment("gallop", 1.0, 2.8, 650.0, 2050.0, footholds=(950.0, 1350.0, 1750.0)),
    ]
    for body, most in (("cat", 0.25), ("horse", 0.4)):
        animation = animate(make_cat(), segments, fps=60.0, body=_body(body))
        assert _longest_flight(animation) <= most, body
