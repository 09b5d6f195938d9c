"""Footfall timing of the gaits (kiosk.animation.gait): fractional cycles, squeezed ends.

Property tests over every species' and form's gaits (``config/species``) and
any number of cycles the planner may lay.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from kiosk import bodyplans
from kiosk.animation import gait as G
from kiosk.animation.body import GAIT_NAMES, Gait, blend

GAITS: list[tuple[str, str, Gait]] = [
    (body, name, gait)
    for body in bodyplans.names()
    for name, gait in bodyplans.body_for(body).gaits.items()
]
IDS = [f"{body}-{name}" for body, name, _ in GAITS]


@pytest.mark.parametrize(("body", "name", "gait"), GAITS, ids=IDS)
def test_a_walk_steps_a_foot_at_a_time_a_trot_a_pair_a_gallop_a_whole_cycle(
    body: str, name: str, gait: Gait
) -> None:
    expected = {"walk": 0.25, "trot": 0.5, "gallop": 1.0, "canter": 1.0}[name]
    assert G.cycle_step(gait) == expected


@settings(max_examples=60, deadline=None)
@given(
    index=st.integers(0, len(GAITS) - 1),
    steps=st.integers(0, 24),
    share=st.floats(0.0, 1.0),
)
@example(index=IDS.index("horse-trot"), steps=1, share=0.0)
def test_the_lift_offs_of_any_count_of_cycles_are_a_sequence_of_whole_steps(
    index: int, steps: int, share: float
) -> None:
    """Any squeeze from none to the planner's (:func:`G._squeeze`; a horse's trot squeezed
    to 0.5 would lift a foot again 0.5 of a period after it lifted, before it landed)."""
    _, _, gait = GAITS[index]
    squeeze = 1.0 - share * (1.0 - G._squeeze(gait))
    step = G.cycle_step(gait)
    cycles = 1.0 + steps * step
    lifts = G._unpadded_lifts(gait, cycles, squeeze)
    finite = np.isfinite(lifts)
    counts = finite.sum(axis=1)
    # 4 * cycles footfalls in all, shared as evenly as the footfall order allows.
    assert counts.sum() == round(4 * cycles)
    assert counts.max() - counts.min() <= 1
    # Every foot lands before it lifts again (its swing is 1 - duty of a period).
    swing = 1.0 - gait.duty
    for k in range(lifts.shape[0]):
        own = lifts[k, finite[k]]
        assert own[0] >= 0.0
        assert np.all(np.diff(own) >= swing - 1e-9)
    # The first foot lifts at phase 0.
    assert lifts[finite].min() == pytest.approx(0.0)


@pytest.mark.parametrize(("body", "name", "gait"), GAITS, ids=IDS)
def test_the_ends_are_squeezed_no_further_than_the_steady_cycles_allow(
    body: str, name: str, gait: Gait
) -> None:
    squeeze = G._squeeze(gait)
    assert G.SQUEEZE <= squeeze <= 1.0
    steady_down, steady_flight = G._footing(gait, 1.0)
    down, flight = G._footing(gait, squeeze)
    assert down >= steady_down
    assert flight <= G.FLIGHT_SLACK * steady_flight + 0.01
    if name == "walk":  # three or two feet down: a walk never flies
        assert steady_flight == 0.0 and flight == 0.0


def test_a_trot_of_three_touches_takes_two_and_a_half_cycles_for_a_horse() -> None:
    """The doodle's three ground touches ask for 3/2 + 1 = 2.5 trot cycles, not 3."""
    from kiosk.doodle.model import Segment

    segment = Segment("trot", 0.0, 2.4, 650.0, 1450.0, footholds=(850.0, 1050.0, 1250.0))
    context = _segment_context(segment, "horse")
    gait, _ = G.gait_for(context, "trot")
    plan = G.plan_gait(context, gait)
    assert plan.notes["cycles"] == 2.5
    assert math.isclose(plan.notes["cycles"] / G.cycle_step(gait), 5.0)


@settings(max_examples=40, deadline=None)
@given(
    motion=st.sampled_from(["trot", "gallop"]),
    species=st.sampled_from(["cat", "horse"]),
    start=st.floats(-4.0, 4.0),
    end=st.floats(-4.0, 4.0),
)
def test_the_touches_a_segment_starts_and_ends_on_take_no_landing(
    motion: str, species: str, start: float, end: float
) -> None:
    """The doodle's pieces are bounded by its ground contacts, give or take a few pixels of
    smoothing: a touch a pixel inside the segment's end used to ask for one more landing
    (half a trot cycle, a whole gallop cycle) than the same touch a pixel outside."""
    from kiosk.doodle.model import Segment

    inner = (850.0, 1050.0, 1250.0)
    bare = _segment_context(Segment(motion, 0.0, 2.4, 650.0, 1450.0, footholds=inner), species)
    touched = _segment_context(
        Segment(motion, 0.0, 2.4, 650.0, 1450.0, footholds=(650.0 + start, *inner, 1450.0 + end)),
        species,
    )
    assert np.array_equal(touched.footholds, bare.footholds)
    assert np.allclose(bare.footholds, np.array(inner) - 650.0)
    gait, _ = G.gait_for(touched, motion)
    assert G.plan_gait(touched, gait).notes["cycles"] == G.plan_gait(bare, gait).notes["cycles"]


def _segment_context(segment, species: str, fps: float = 60.0):  # type: ignore[no-untyped-def]
    """``segment`` of the test cat drawing as ``species``, as ``animate`` sets it up."""
    from kiosk.animation.animate import _context
    from kiosk.animation.skeleton import Skeleton
    from tests.characters import make_cat

    body = bodyplans.body_for(species)
    skeleton = Skeleton.from_character(make_cat(), limits=body.joint_limits)
    mpp = body.standing_height_m / skeleton.standing_height
    duration = segment.duration
    times = np.arange(0.0, duration + 1e-9, 1 / fps)
    return _context(skeleton, segment, 0, times, duration, 1.0, 1.0, True, mpp, body)


def _walk_context(hips: float, duration: float, species: str):  # type: ignore[no-untyped-def]
    """A walk of the test cat drawing ``hips`` hip heights long over ``duration`` seconds."""
    from kiosk.doodle.model import Segment

    probe = _segment_context(Segment("walk", 0.0, 1.0, 650.0, 651.0), species, fps=1.0)
    hip_px = probe.hip_height_m / probe.metres_per_pixel
    return _segment_context(Segment("walk", 0.0, duration, 650.0, 650.0 + hips * hip_px), species)


def test_a_plan_notes_why_it_stepped_more_often_than_its_timing_asked() -> None:
    """A horse walking the cat drawing 2.5 hip heights in 1.2 s: its timing asks for fewer
    cycles than its legs can take (a planted foot would reach too far while the body starts
    or stops), so it takes more, and its notes say so; a long slow walk keeps its timing."""
    short = _walk_context(2.5, 1.2, "horse")
    gait = G._at_speed(short, "walk")  # (a horse would trot this: Froude 0.45)
    plan = G.plan_gait(short, gait)
    notes = plan.notes
    assert notes["timed_cycles"] == G.timed_cycles(short, gait)
    assert notes["touch_cycles"] == notes["timed_cycles"]  # no ground touches drawn
    assert notes["touch_reach"] > notes["reach_limit"]
    assert notes["cycles"] > notes["timed_cycles"]
    assert G._worst_reach(short, plan) < notes["touch_reach"]

    long = _walk_context(12.0, 12.0, "horse")
    gait, _ = G.gait_for(long, "walk")
    plan = G.plan_gait(long, gait)
    assert plan.notes["touch_reach"] <= plan.notes["reach_limit"]
    assert plan.notes["cycles"] == plan.notes["timed_cycles"]


@settings(max_examples=80, deadline=None)
@given(
    duration=st.floats(0.3, 8.0),
    distance=st.floats(1.0, 2000.0),
    period=st.floats(0.2, 2.0),
    index=st.integers(0, len(G._SHAPES) - 1),
)
def test_a_shaped_progress_waits_then_goes_forward_and_arrives_early(
    duration: float, distance: float, period: float, index: int
) -> None:
    shape = G._SHAPES[index]
    grid = np.linspace(0.0, duration, 257)
    progress = G._shaped_progress(grid, duration, distance, period, shape)
    assert progress[0] == 0.0
    assert progress[-1] == pytest.approx(distance)
    assert np.all(np.diff(progress) >= -1e-9)
    assert np.all((progress >= 0.0) & (progress <= distance + 1e-9))
    delay, early = shape[0] * period, shape[1] * period
    if delay + early < duration:
        assert np.all(progress[grid <= delay] == 0.0)
        assert np.allclose(progress[grid >= duration - early], distance)


@settings(max_examples=60, deadline=None)
@given(index=st.integers(0, len(GAITS) - 1), steps=st.integers(0, 16))
def test_each_foot_stands_from_its_landing_to_its_lift_off(index: int, steps: int) -> None:
    _, _, gait = GAITS[index]
    cycles = 1.0 + steps * G.cycle_step(gait)
    duration = 3.0
    period = G.period_of(duration, gait, cycles)
    starts = G._lift_times(gait, cycles, period)
    ends = starts + (1.0 - gait.duty) * period
    lands, lifts, counts = G._stance_windows(starts, ends, duration)
    assert counts.sum() == round(4 * cycles)
    assert np.all(lands <= lifts + 1e-9)
    assert np.all(lands[:, 0] == 0.0)
    for k, n in enumerate(counts):
        # n steps: n + 1 stances, the last lasting to the end; a swing between each two.
        assert lifts[k, n] == duration
        swings = lands[k, 1 : n + 1] - lifts[k, :n]
        assert np.allclose(swings, (1.0 - gait.duty) * period)


@pytest.mark.parametrize("species", ["cat", "horse"])
@pytest.mark.parametrize(("hips", "seconds"), [(2.6, 1.9), (4.0, 2.0), (6.0, 5.0)])
def test_a_shapes_estimated_reach_is_near_its_planned_one(
    species: str, hips: float, seconds: float
) -> None:
    context = _walk_context(hips, seconds, species)
    gait, _ = G.gait_for(context, "walk")
    cycles = G.timed_cycles(context, gait)
    pad = G.pad_for(context.duration, gait, cycles, G.wanted_period(context, gait))
    rough = G._shape_reaches(context, gait, cycles, pad)
    for shape, estimate in zip(G._SHAPES, rough, strict=True):
        planned = G._worst_reach(context, G._plan_cycles(context, gait, cycles, False, pad, shape))
        assert planned - 0.01 <= estimate <= planned + G.ROUGH_SLACK


def test_a_plans_kept_share_is_the_animations_stance(monkeypatch: pytest.MonkeyPatch) -> None:
    """The planner's measure of legs kept at their length is the one the animation shows
    (this walk folds some of a horse's legs, none of a cat's)."""
    from kiosk.animation import animate
    from kiosk.doodle.model import Segment
    from tests.animation.quality import stance_share
    from tests.characters import make_cat

    cat = make_cat()
    planner = G.plan_gait
    kept: list[float] = []

    def recording(context, gait, cycles=None, *, gallop=False):  # type: ignore[no-untyped-def]
        plan = planner(context, gait, cycles, gallop=gallop)
        kept.append(G._kept_share(context, plan))
        return plan

    monkeypatch.setattr(G, "plan_gait", recording)
    shares = {}
    for species, seconds in (("cat", 1.3), ("horse", 2.5)):
        kept.clear()
        segment = Segment("walk", 0.0, seconds, 650.0, 1550.0)
        animation = animate(cat, [segment], fps=60.0, body=bodyplans.body_for(species))
        shares[species] = stance_share(animation, cat)
        assert kept == [pytest.approx(shares[species], abs=0.02)]
    assert shares["horse"] < 0.99 < shares["cat"]


@pytest.mark.parametrize("species", ["kitten", "cat", "dachshund", "dog", "horse"])
def test_a_walk_faster_than_any_walk_trots_and_a_trot_faster_than_a_trot_gallops(
    species: str,
) -> None:
    """No animal walks above Froude number 1 or trots far above 2.5: a walk drawn faster is
    trotted, a trot galloped; slower, each is played as drawn. Setting a threshold to 0
    plays the drawn gait at any speed."""
    from dataclasses import replace

    body = bodyplans.body_for(species)
    slow = _walk_context(3.0, 3.0, species)
    assert slow.froude < body.trot_above_froude  # a visitor's walk: 1 hip height a second
    assert [G.gait_for(slow, name)[1] for name in ("walk", "trot", "gallop")] == [
        "walk",
        "trot",
        "canter" if body.canter_below_froude > slow.froude else "gallop",
    ]
    for hips_a_second, walked, trotted in ((9.0, "trot", "trot"), (30.0, "gallop", "gallop")):
        # The test cat at 9 and 30 hip heights a second: Froude over 1, then over 2.5,
        # for every body from the kitten to the horse.
        fast = _walk_context(hips_a_second, 1.0, species)
        if hips_a_second == 9.0 and fast.froude > body.gallop_above_froude:
            walked = trotted = "gallop"  # a dog or horse at 9 is already past trotting
        assert body.trot_above_froude < fast.froude
        assert G.gait_for(fast, "walk")[1] == walked
        assert G.gait_for(fast, "trot")[1] == trotted
        assert G.gait_for(fast, "gallop")[1] == "gallop"
        off = replace(fast, body=replace(body, trot_above_froude=0.0, gallop_above_froude=0.0))
        assert [G.gait_for(off, name)[1] for name in ("walk", "trot")] == ["walk", "trot"]
        # The plan of a walk run as a trot or gallop says so.
        plan = G.plan_drawn(fast, "walk")
        assert GAIT_NAMES[int(plan.notes["gait"])] == walked


def test_the_run_thresholds_are_the_species_files_and_a_mix_blends_them() -> None:
    # Cats and dogs walk up to where no walk goes (Froude 1); horses trot from 0.35, the
    # Froude number of their walk-trot transition at every size (Griffin et al. 2004).
    walks_up_to = {"cat": 1.0, "kitten": 1.0, "dog": 1.0, "dachshund": 1.0, "horse": 0.35}
    for species in bodyplans.names():
        body = bodyplans.body_for(species)
        assert (body.trot_above_froude, body.gallop_above_froude) == (walks_up_to[species], 2.5)
    text = (bodyplans.package_data("kiosk", "species") / "dog.toml").read_text()
    goat = bodyplans.parse_species(
        text.replace('species = "dog"', 'species = "goat"').replace(
            "trot_above_froude = 1.0", "trot_above_froude = 0.6"
        ),
        "goat.toml",
    )
    goat_body = next(iter(goat.forms.values()))
    assert goat_body.trot_above_froude == 0.6
    cat = bodyplans.body_for("cat")
    mix = blend([(cat, 0.5), (goat_body, 0.5)])
    assert mix.trot_above_froude == pytest.approx(0.8)
    assert mix.gallop_above_froude == pytest.approx(2.5)


def test_a_walk_a_horse_would_trot_is_trotted_by_a_horse_and_walked_by_a_cat() -> None:
    """The test cat drawing walking 900 px in 1.9 s: Froude 0.1 at a cat's size, 0.5 at a
    horse's, past the horse's walk (0.35) but well inside what any walk could do (1)."""
    from kiosk.doodle.model import Segment

    segment = Segment("walk", 0.0, 1.9, 650.0, 1550.0)
    cat, horse = (_segment_context(segment, species) for species in ("cat", "horse"))
    assert cat.froude < 0.35 < horse.froude < 1.0
    assert GAIT_NAMES[int(G.plan_drawn(cat, "walk").notes["gait"])] == "walk"
    assert GAIT_NAMES[int(G.plan_drawn(horse, "walk").notes["gait"])] == "trot"


@pytest.mark.parametrize("species", ["cat", "dog", "horse"])
def test_a_candidate_dropped_early_for_its_reach_is_one_the_full_plan_would_drop(
    species: str,
) -> None:
    """The planner gives up on a candidate before working out its height and key frames when a
    planted foot is out of reach; that reach is the finished plan's, and a candidate it keeps
    is the finished plan."""
    context = _walk_context(2.6, 1.2, species)
    gait, _ = G.gait_for(context, "walk")
    period = G.wanted_period(context, gait)
    limit = max(gait.reach, G.COMFORTABLE_REACH)
    dropped = kept = 0
    for cycles in (1.5, 2.0, 2.5, 3.0):
        pad = G.pad_for(context.duration, gait, cycles, period)
        for shape in [None, *G._SHAPES]:
            full = G._plan_cycles(context, gait, cycles, False, pad, shape)
            early = G._plan_cycles(context, gait, cycles, False, pad, shape, within=limit)
            if G._worst_reach(context, full) > limit:
                assert early is None
                dropped += 1
            else:
                assert early is not None
                assert np.array_equal(early.body, full.body)
                assert np.array_equal(early.goals, full.goals)
                assert np.array_equal(early.angles, full.angles)
                kept += 1
    assert dropped and kept  # both sides are tried


def test_cached_lift_offs_cannot_be_changed_by_a_caller() -> None:
    gait = bodyplans.body_for("horse").gait("walk")
    lifts = G._unpadded_lifts(gait, 2.25, G._squeeze(gait))
    with pytest.raises(ValueError):
        lifts[0, 0] = 1.0
    assert np.array_equal(lifts, G._unpadded_lifts(gait, 2.25, G._squeeze(gait)))


@pytest.mark.parametrize("species", ["kitten", "cat", "dog", "horse"])
def test_a_slow_gallop_keeps_its_period_within_the_stretch_of_dynamic_similarity(
    species: str,
) -> None:
    """A gallop drawn slowly for the body strides longer than dynamic similarity's stride (at
    most GALLOP_STRETCH times), and its whole cycles keep the period within that stretch
    too: examples/gallop.inkml's 5.3 hip heights at 1.7 a second took three cat strides of
    0.93 s, 1.62 times the cat's 0.58 s, where four strides keep 1.2 times."""
    from kiosk.doodle.model import Segment

    probe = _segment_context(Segment("gallop", 0.0, 1.0, 650.0, 651.0), species, fps=1.0)
    hip_px = probe.hip_height_m / probe.metres_per_pixel
    checked = 0
    for hips in (3.0, 5.3, 8.0):
        for pace in (0.8, 1.2, 1.7, 2.5, 4.0):
            segment = Segment("gallop", 0.0, hips / pace, 650.0, 650.0 + hips * hip_px)
            context = _segment_context(segment, species)
            gait, name = G.gait_for(context, "gallop")
            cycles = G.timed_cycles(context, gait, gallop=True)
            quicker = _planned_period(context, gait, cycles + G.cycle_step(gait))
            if quicker < gait.min_period or quicker * (1 - gait.duty) < G.MIN_SWING:
                continue  # no quicker count to take
            stretch = _planned_period(context, gait, cycles) * G.predicted_frequency(context)
            assert stretch <= G.GALLOP_STRETCH, (hips, pace, name)
            checked += 1
    assert checked >= 8


def _planned_period(context, gait, cycles: float) -> float:  # type: ignore[no-untyped-def]
    """The period ``cycles`` cycles of a gallop or canter take over the segment."""
    wanted = G.wanted_period(context, gait, gallop=True)
    pad = G.pad_for(context.duration, gait, cycles, wanted)
    return G.period_of(context.duration, gait, cycles, pad)
