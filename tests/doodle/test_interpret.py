"""interpret / interpret_partial on synthetic doodles with known answers, and on bad doodles."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kiosk.doodle.interpret import (
    HINT,
    NO_MOTION,
    DoodleInterpreter,
    PartialInterpretation,
    interpret,
    interpret_partial,
    read,
)
from kiosk.doodle.model import DoodleSettings, Segment
from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.strokes import Stroke
from tests.characters import make_cat
from tests.doodle.synthetic import DoodleBuilder, ExpectedSegment, SyntheticDoodle, random_doodle

CAT = make_cat()
TORSO = CAT.torso_length
TIME_TOLERANCE = 0.04  # seconds
HOLD_TOLERANCE = 0.12  # seconds, at the ends of a stand


def check(doodle: SyntheticDoodle, segments: list[Segment] | None = None) -> list[Segment]:
    """Assert the interpreter finds the doodle's known segments; returns what it found."""
    found = interpret(doodle.strokes, CAT) if segments is None else segments
    assert [s.type for s in found] == doodle.types
    kinds = ["", *doodle.types, ""]
    for index, (got, want) in enumerate(zip(found, doodle.expected, strict=True)):
        # A hold begins where the pen slows into the still spread, a little before it stops.
        at_start = HOLD_TOLERANCE if "stand" in kinds[index : index + 2] else TIME_TOLERANCE
        at_end = HOLD_TOLERANCE if "stand" in kinds[index + 1 : index + 3] else TIME_TOLERANCE
        compare(got, want, at_start, at_end)
    for before, after in itertools.pairwise(found):
        assert before.t_end <= after.t_start + 1e-9
    return found


def compare(
    got: Segment,
    want: ExpectedSegment,
    at_start: float = TIME_TOLERANCE,
    at_end: float = TIME_TOLERANCE,
) -> None:
    assert got.t_start == pytest.approx(want.t_start, abs=at_start)
    assert got.t_end == pytest.approx(want.t_end, abs=at_end)
    if want.type != "stand":
        assert got.x_start == pytest.approx(want.x_start, abs=0.06 * TORSO)
        assert got.x_end == pytest.approx(want.x_end, abs=0.06 * TORSO)
    assert got.direction == want.direction
    if want.type == "jump":
        assert want.apex_height is not None and want.apex_x is not None
        assert got.apex_height == pytest.approx(want.apex_height, rel=0.05)
        assert got.apex_x == pytest.approx(want.apex_x, abs=0.03 * TORSO)
    if want.type in ("trot", "gallop"):
        assert len(got.footholds) == len(want.footholds)
        # The 3% is a target over many footholds (benchmarks/doodle_interpret.py
        # prints it); a single touch of an irregular, wavy arc may land a little further.
        np.testing.assert_allclose(got.footholds, want.footholds, atol=0.04 * TORSO)
    assert len(got.path) == len(got.path_times) > 1
    assert got.path_times[0] == pytest.approx(got.t_start)
    assert got.path_times[-1] == pytest.approx(got.t_end)


# -- every motion alone ----------------------------------------------------------------------


def test_walk_is_arcs_between_the_ground_band_and_the_jump_line() -> None:
    (walk,) = check(DoodleBuilder(height=0.3 * 295).walk(steps=4).build())
    assert walk.extra["steps"] == 4
    assert walk.footholds == ()
    assert 0.3 * 295 < walk.extra["max_height"] < CAT.standing_height


def test_trot_lands_the_feet_at_the_low_points() -> None:
    (trot,) = check(DoodleBuilder().trot(steps=4, stride=180).build())
    assert trot.to_json()["footholds"] == [pytest.approx(x, abs=3) for x in trot.footholds]
    assert np.diff(trot.footholds) == pytest.approx([180] * 4, abs=0.03 * TORSO)


def test_gallop_is_trot_with_touches_at_least_gallop_spacing_apart() -> None:
    check(DoodleBuilder().gallop(steps=3, stride=1.3 * TORSO).build())
    check(DoodleBuilder().trot(steps=3, stride=1.1 * TORSO).build())


def test_gallop_spacing_setting_moves_the_boundary() -> None:
    doodle = DoodleBuilder().trot(steps=3, stride=1.1 * TORSO).build()
    wide = interpret(doodle.strokes, CAT, DoodleSettings(gallop_spacing=1.0))
    assert [s.type for s in wide] == ["gallop"]


def test_jump_reports_apex_height_and_x_and_times_up_and_down() -> None:
    (jump,) = check(DoodleBuilder().jump(length=400, apex=1.6).build())
    body = jump.to_json()
    assert body["apex_height"] == pytest.approx(1.6 * 295, rel=0.05)
    assert body["apex_x"] == pytest.approx(500, abs=0.03 * TORSO)
    assert jump.extra["time_up"] == pytest.approx(jump.extra["time_down"], abs=0.03)
    assert jump.extra["time_up"] + jump.extra["time_down"] == pytest.approx(jump.duration)


def test_an_arc_below_the_jump_line_is_not_a_jump() -> None:
    (segment,) = interpret(DoodleBuilder().jump(apex=0.9).build().strokes, CAT)
    assert segment.type == "trot"


def test_jump_line_factor_setting_moves_the_jump_line() -> None:
    doodle = DoodleBuilder().jump(apex=1.3).build()
    assert [s.type for s in interpret(doodle.strokes, CAT)] == ["jump"]
    higher = interpret(doodle.strokes, CAT, DoodleSettings(jump_line_factor=1.5))
    assert [s.type for s in higher] == ["trot"]


def test_sit_is_a_loop() -> None:
    (sit,) = check(DoodleBuilder().sit(size=0.3).build())
    assert sit.extra["area"] > DoodleSettings().loop_min_area * 295**2


def test_stand_is_the_pen_held_still_and_lasts_that_long() -> None:
    stand, _trot = check(DoodleBuilder(jitter=1.0).stand(1.2).trot().build())
    assert stand.duration == pytest.approx(1.2, abs=TIME_TOLERANCE)


def test_a_hold_shorter_than_stand_min_time_is_a_hesitation_not_a_stand() -> None:
    builder = DoodleBuilder(jitter=1.0).trot(steps=2)
    builder.pause(0.25)
    builder.trot(steps=2)
    found = interpret(builder.build().strokes, CAT)
    assert [s.type for s in found] == ["trot"]
    assert len(found[0].footholds) == 5


def test_a_long_pen_lift_in_place_is_a_stand() -> None:
    doodle = DoodleBuilder().trot(steps=2).lift(1.0).trot(steps=2).build()
    assert len(doodle.strokes) == 2
    check(doodle)


# -- sequences, tolerance ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "build",
    [
        lambda b: b.trot().jump().trot(),
        lambda b: b.walk().stand().trot().gallop(),
        lambda b: b.gallop().sit().walk(),
        lambda b: b.stand().trot().jump().jump().sit(),
        lambda b: b.walk().jump().walk(),
        lambda b: b.trot(contact=40, wave=8).gallop(contact=30, wave=6).trot(),
    ],
    ids=[
        "trot-jump-trot",
        "walk-stand-trot-gallop",
        "gallop-sit-walk",
        "stand-...-sit",
        "w-j-w",
        "wavy",
    ],
)
@pytest.mark.parametrize("heading", [1.0, -1.0])
def test_sequences_in_both_directions_with_jitter(build, heading: float) -> None:
    start = 300.0 if heading > 0 else 2500.0
    builder = build(DoodleBuilder(x=start, heading=heading, jitter=1.5, seed=7))
    found = check(builder.build())
    moving = [s for s in found if s.type not in ("stand", "sit")]
    assert all(s.direction == heading for s in moving)
    assert all((s.x_end - s.x_start) * heading > 0 for s in moving)


def test_several_strokes_read_as_one_doodle() -> None:
    builder = DoodleBuilder(jitter=1.0)
    builder.trot(steps=2).break_stroke(8).trot(steps=2).break_stroke(6).jump()
    doodle = builder.build()
    assert len(doodle.strokes) == 3
    found = interpret(doodle.strokes, CAT)
    assert [s.type for s in found] == ["trot", "jump"]
    assert len(found[0].footholds) == 5


@pytest.mark.parametrize("seed", range(8))
def test_turning_round_splits_the_gait_and_crossing_back_is_no_loop(seed: int) -> None:
    # Coming back over its own bumps, the path crosses itself around real areas.
    builder = DoodleBuilder(x=600.0, irregular=0.15, seed=seed, jitter=1.5).trot(steps=3)
    builder.heading = -1.0
    builder.trot(steps=3, stride=180)
    found = interpret(builder.build().strokes, CAT)
    assert [(s.type, s.direction) for s in found] == [("trot", 1.0), ("trot", -1.0)]


def test_a_segment_that_does_not_travel_keeps_the_direction_before_it() -> None:
    left_cat = make_cat(facing="left", offset=(1300.0, 0.0))
    doodle = DoodleBuilder(x=300).stand(0.8).trot().sit().build()
    stand, trot, sit = interpret(doodle.strokes, left_cat)
    assert (stand.direction, trot.direction, sit.direction) == (-1.0, 1.0, 1.0)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.sampled_from([0.0, 0.15]))
def test_random_sequences_have_the_right_segments_in_the_right_order(
    seed: int, irregular: float
) -> None:
    check(random_doodle(seed, irregular=irregular))


# -- properties -------------------------------------------------------------------------------


def _slowed(strokes: list[Stroke], factor: float) -> list[Stroke]:
    return [Stroke(s.points, s.times * factor, s.pressure) for s in strokes]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from([2.0, 1.5]))
def test_drawing_slower_stretches_every_segment_time(seed: int, factor: float) -> None:
    # Fast enough that even slowed down no stretch of it is slow enough to be a stand.
    doodle = random_doodle(seed, jitter=0.0, hesitations=False)
    fast = read(doodle.strokes, CAT).segments
    slow = read(_slowed(doodle.strokes, factor), CAT).segments
    assert [s.type for s in slow] == [s.type for s in fast]
    for a, b in zip(fast, slow, strict=True):
        assert b.t_start == pytest.approx(a.t_start * factor, abs=0.03)
        assert b.t_end == pytest.approx(a.t_end * factor, abs=0.03)
        assert b.x_start == pytest.approx(a.x_start, abs=0.02 * TORSO)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.floats(-800, 800))
def test_shifting_the_doodle_across_shifts_every_x(seed: int, dx: float) -> None:
    doodle = random_doodle(seed)
    here = read(doodle.strokes, CAT).segments
    there = read([s.translated(dx, 0.0) for s in doodle.strokes], CAT).segments
    assert [s.type for s in there] == [s.type for s in here]
    for a, b in zip(here, there, strict=True):
        assert (b.t_start, b.t_end) == pytest.approx((a.t_start, a.t_end))
        assert (b.x_start, b.x_end) == pytest.approx((a.x_start + dx, a.x_end + dx))
        assert b.footholds == pytest.approx(tuple(x + dx for x in a.footholds))
        if a.apex_x is not None:
            assert b.apex_x == pytest.approx(a.apex_x + dx)
            assert b.apex_height == pytest.approx(a.apex_height)


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 10_000), st.floats(-200, 200), st.floats(0.6, 1.6))
def test_the_doodle_is_read_against_the_characters_ground_and_size(
    seed: int, dy: float, scale: float
) -> None:
    # Drawn in the same time: bigger is faster, so no hesitation becomes a stand.
    doodle = random_doodle(seed, jitter=0.0, hesitations=False)
    cat = make_cat(scale=scale, offset=(0.0, 800.0 * (1 - scale) + dy))
    scaled = [
        Stroke(
            np.c_[s.points[:, 0] * scale, (s.points[:, 1] - 800.0) * scale + 800.0 + dy],
            s.times,
            s.pressure,
        )
        for s in doodle.strokes
    ]
    assert [s.type for s in interpret(scaled, cat)] == doodle.types


def test_interpret_is_deterministic() -> None:
    doodle = random_doodle(3)
    first = [s.to_json() for s in interpret(doodle.strokes, CAT)]
    assert [s.to_json() for s in interpret(doodle.strokes, CAT)] == first


# -- bad doodles ------------------------------------------------------------------------------


def test_an_empty_doodle_is_unusable() -> None:
    with pytest.raises(UnusableInput, match="empty"):
        interpret([], CAT)
    with pytest.raises(UnusableInput, match="empty"):
        interpret([Stroke.from_points(np.zeros((0, 2)))], CAT)


def test_a_single_tap_is_unusable() -> None:
    with pytest.raises(UnusableInput, match="single tap"):
        interpret([Stroke.from_points([[500, 700]])], CAT)
    with pytest.raises(UnusableInput, match="single tap"):
        interpret([Stroke.from_points([[500, 700], [502, 701], [501, 699]])], CAT)


def test_nan_coordinates_are_unusable() -> None:
    doodle = DoodleBuilder().trot().build()
    points = doodle.strokes[0].points.copy()
    points[10, 1] = np.nan
    with pytest.raises(UnusableInput, match="NaN"):
        interpret([Stroke.from_points(points, doodle.strokes[0].times)], CAT)


def test_a_doodle_entirely_off_the_surface_is_unusable() -> None:
    doodle = DoodleBuilder(x=2500).trot().build()
    with pytest.raises(UnusableInput, match="off the drawing surface"):
        interpret(doodle.strokes, CAT, surface=(1920, 1080))
    partly = DoodleBuilder(x=1700).trot().build()
    assert [s.type for s in interpret(partly.strokes, CAT, surface=(1920, 1080))] == ["trot"]


def test_a_doodle_that_matches_nothing_gets_the_hint() -> None:
    # A flat line above the jump line: in the sky, no arc, no loop.
    sky = Stroke.from_points(np.c_[np.linspace(300, 900, 200), np.full(200, 300.0)])
    with pytest.raises(NotInterpretable) as caught:
        interpret([sky], CAT)
    assert caught.value.message == HINT
    assert caught.value.code == "no_motion"


def test_a_scribble_too_small_to_mean_anything_gets_the_hint() -> None:
    angle = np.linspace(0, 6 * np.pi, 300)
    wiggle = np.c_[500 + 6 * np.cos(angle) + angle / 2, 650 + 6 * np.sin(3 * angle)]
    with pytest.raises(NotInterpretable):
        interpret([Stroke.from_points(wiggle, np.linspace(0, 0.3, 300))], CAT)


# -- while the visitor draws ------------------------------------------------------------------


def test_partial_reading_grows_with_the_drawing() -> None:
    doodle = DoodleBuilder().trot(steps=3).jump().build()
    (stroke,) = doodle.strokes
    half = len(stroke) * 2 // 5
    early = interpret_partial(
        [Stroke(stroke.points[:half], stroke.times[:half], stroke.pressure[:half])], CAT
    )
    assert [s.type for s in early] == ["trot"]
    assert early.last_may_grow
    done = interpret_partial(doodle.strokes, CAT, finished=True)
    assert [s.type for s in done] == ["trot", "jump"]
    assert not done.last_may_grow
    assert done.hint is None and done.problem is None


def test_partial_reading_never_raises_for_the_drawing() -> None:
    assert interpret_partial([], CAT).problem is not None
    assert list(interpret_partial([], CAT)) == []
    sky = Stroke.from_points(np.c_[np.linspace(300, 900, 200), np.full(200, 300.0)])
    result = interpret_partial([sky], CAT)
    assert isinstance(result, PartialInterpretation)
    assert result.hint == NO_MOTION and NO_MOTION.english == HINT and not result.segments
    assert result.unmatched and result.unmatched[0][1] > result.unmatched[0][0]


def test_doodle_interpreter_collects_points_as_they_come() -> None:
    doodle = DoodleBuilder().trot(steps=2).lift(0.8).jump().build()
    interpreter = DoodleInterpreter(CAT)
    for stroke in doodle.strokes:
        interpreter.begin_stroke()
        for chunk in range(0, len(stroke), 25):
            interpreter.add_points(
                stroke.points[chunk : chunk + 25], stroke.times[chunk : chunk + 25]
            )
            interpreter.reading()
        interpreter.end_stroke()
    reading = interpreter.reading(finished=True)
    assert [s.type for s in reading] == ["trot", "stand", "jump"]
    assert reading is interpreter.reading(finished=True)
    assert len(interpreter.strokes()) == 2
    interpreter.clear()
    assert interpreter.reading().problem is not None


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.floats(0.1, 0.9))
def test_what_partial_reading_settles_is_what_the_finished_doodle_reads(
    seed: int, drawn: float
) -> None:
    doodle = random_doodle(seed)
    final = [s.type for s in interpret(doodle.strokes, CAT)]
    cut = doodle.strokes[0].times[0] + drawn * (
        doodle.strokes[-1].times[-1] - doodle.strokes[0].times[0]
    )
    so_far = [
        Stroke(s.points[s.times <= cut], s.times[s.times <= cut], s.pressure[s.times <= cut])
        for s in doodle.strokes
        if (s.times <= cut).any()
    ]
    reading = interpret_partial(so_far, CAT)
    types = [s.type for s in reading]
    settled = types[:-1] if reading.last_may_grow else types
    assert settled == final[: len(settled)]


def test_a_trot_after_a_stand_on_the_ground_starts_from_where_it_stood() -> None:
    # The doodle's ground a little above the cat's ground line, still within the band.
    cat = make_cat(offset=(0.0, 16.0))
    stand, trot = interpret(DoodleBuilder(jitter=1.0).stand(0.8).trot(steps=2).build().strokes, cat)
    assert trot.footholds == pytest.approx((300, 500, 700), abs=0.03 * TORSO)
    assert stand.type == "stand"


def test_a_walk_that_comes_down_for_a_take_off_stays_a_walk() -> None:
    # The last walk arc falls onto the ground, then the jump leaves from there: no one-bump
    # trot between them (a trot arc starts and ends on the ground).
    builder = DoodleBuilder(x=650.0, height=0.3 * 295.0, speed=600.0, jitter=1.0, seed=5)
    builder.walk(steps=2).trot(steps=1).jump()
    segments = interpret(builder.build().strokes, make_cat())
    assert [s.type for s in segments] == ["walk", "jump"]
    # ... but bumps that go on along the ground are a trot, the first one from the air too.
    builder = DoodleBuilder(x=650.0, height=0.3 * 295.0, speed=600.0, jitter=1.0, seed=5)
    builder.walk(steps=2).trot(steps=3)
    segments = interpret(builder.build().strokes, make_cat())
    assert [s.type for s in segments] == ["walk", "trot"]


def test_a_leftover_after_a_loop_joins_the_sit() -> None:
    builder = DoodleBuilder(x=650.0, height=0.3 * 295.0, speed=600.0, jitter=1.0, seed=6)
    builder.walk(steps=2).sit()
    # A few samples more, the pen moving on and up for 0.12 s: no 0.12 s walk that gets the
    # cat up.
    rise = np.array([builder.height, builder.height + 40.0])
    builder._emit(np.array([builder.x, builder.x + 60.0]), rise, 0.12)
    segments = interpret(builder.build().strokes, make_cat())
    assert [s.type for s in segments] == ["walk", "sit"]
    assert segments[-1].t_end == pytest.approx(builder.t, abs=0.01)
    assert all(s.duration >= 0.2 for s in segments)
