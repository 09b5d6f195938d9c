"""Footfall timing of the gaits (kiosk.animation.gait): fractional cycles, squeezed ends.

Property tests over every species' and form's gaits (``config/species``) and
any number of cycles the planner may lay.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk import bodyplans
from kiosk.animation import gait as G
from kiosk.animation.body import Gait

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
    squeeze=st.floats(0.5, 1.0),
)
def test_the_lift_offs_of_any_count_of_cycles_are_a_sequence_of_whole_steps(
    index: int, steps: int, squeeze: float
) -> None:
    _, _, gait = GAITS[index]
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
    from kiosk.animation.animate import _context
    from kiosk.animation.skeleton import Skeleton
    from kiosk.doodle.model import Segment
    from tests.characters import make_cat

    cat = make_cat()
    body = bodyplans.body_for("horse")
    skeleton = Skeleton.from_character(cat, limits=body.joint_limits)
    segment = Segment("trot", 0.0, 2.4, 650.0, 1450.0, footholds=(850.0, 1050.0, 1250.0))
    times = np.arange(0.0, 2.4 + 1e-9, 1 / 60)
    mpp = body.standing_height_m / skeleton.standing_height
    context = _context(skeleton, segment, 0, times, 2.4, 1.0, 1.0, True, mpp, body)
    gait, _ = G.gait_for(context, "trot")
    plan = G.plan_gait(context, gait)
    assert plan.notes["cycles"] == 2.5
    assert math.isclose(plan.notes["cycles"] / G.cycle_step(gait), 5.0)


def _walk_context(hips: float, duration: float, species: str):  # type: ignore[no-untyped-def]
    """A walk of the test cat drawing ``hips`` hip heights long over ``duration`` seconds."""
    from kiosk.animation.animate import _context
    from kiosk.animation.skeleton import Skeleton
    from kiosk.doodle.model import Segment
    from tests.characters import make_cat

    cat = make_cat()
    body = bodyplans.body_for(species)
    skeleton = Skeleton.from_character(cat, limits=body.joint_limits)
    mpp = body.standing_height_m / skeleton.standing_height
    probe = Segment("walk", 0.0, 1.0, 650.0, 651.0)
    one = _context(skeleton, probe, 0, np.zeros(1), 1.0, 1.0, 1.0, True, mpp, body)
    hip_px = one.hip_height_m / one.metres_per_pixel
    segment = Segment("walk", 0.0, duration, 650.0, 650.0 + hips * hip_px)
    times = np.arange(0.0, duration + 1e-9, 1 / 60)
    return _context(skeleton, segment, 0, times, duration, 1.0, 1.0, True, mpp, body)


def test_a_plan_notes_why_it_stepped_more_often_than_its_timing_asked() -> None:
    """A horse walking the cat drawing 2.5 hip heights in 1.2 s: its timing asks for fewer
    cycles than its legs can take (a planted foot would reach too far while the body starts
    or stops), so it takes more, and its notes say so; a long slow walk keeps its timing."""
    short = _walk_context(2.5, 1.2, "horse")
    gait, _ = G.gait_for(short, "walk")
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
