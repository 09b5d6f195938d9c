"""Holds, loops, ground contacts and arcs found on the pen path."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.path import prepare_path
from kiosk.doodle.pieces import analyse, find_contacts, find_holds, find_loops
from kiosk.strokes import Stroke
from tests.characters import make_cat
from tests.doodle.synthetic import DoodleBuilder, random_doodle

CONTEXT = DoodleContext.from_character(make_cat())


def path_of(builder: DoodleBuilder):
    return prepare_path(builder.build().strokes, CONTEXT)


@pytest.mark.parametrize(("duration", "found"), [(0.3, 0), (0.45, 1), (1.5, 1)])
def test_a_hold_lasts_at_least_stand_min_time(duration: float, found: int) -> None:
    builder = DoodleBuilder(jitter=1.0).trot(steps=1)
    builder.pause(duration)
    builder.trot(steps=1)
    holds = find_holds(path_of(builder), CONTEXT)
    assert len(holds) == found
    if found:
        path = path_of(builder)
        ((a, b),) = holds
        assert path.times[b] - path.times[a] == pytest.approx(duration, abs=0.06)


def test_slow_drawing_is_not_a_hold_but_creeping_is() -> None:
    slow = Stroke.from_points(
        np.c_[np.linspace(300, 500, 200), np.full(200, 700.0)], np.linspace(0, 2, 200)
    )
    assert find_holds(prepare_path([slow], CONTEXT), CONTEXT) == []
    creep = Stroke.from_points(
        np.c_[np.linspace(300, 310, 200), np.full(200, 700.0)], np.linspace(0, 2, 200)
    )
    assert len(find_holds(prepare_path([creep], CONTEXT), CONTEXT)) == 1


def test_a_loop_is_found_with_its_area() -> None:
    loops = find_loops(path_of(DoodleBuilder().trot(steps=1).sit(size=0.3).trot(steps=1)), CONTEXT)
    assert len(loops) == 1
    ((_, _, area, centre),) = loops
    assert area > 0.05 * 295**2
    assert 800 - 0.7 * 295 < centre[1] < 800


def test_a_retraced_line_is_not_a_loop() -> None:
    # Up and back down nearly the same line crosses itself but encloses a sliver.
    up = np.c_[np.linspace(500, 510, 60), np.linspace(790, 400, 60)]
    down = np.c_[np.linspace(510, 495, 60), np.linspace(400, 790, 60)]
    zigzag = np.vstack([up, down]) + np.c_[np.zeros(120), 4 * np.sin(np.arange(120))]
    path = prepare_path([Stroke.from_points(zigzag, np.linspace(0, 1.2, 120))], CONTEXT)
    assert find_loops(path, CONTEXT) == []


def test_a_wavy_ground_contact_is_one_touch_with_its_foothold_in_the_middle() -> None:
    builder = DoodleBuilder().trot(steps=3, stride=200, contact=60, wave=10)
    contacts = find_contacts(path_of(builder), CONTEXT)
    middles = [c.x for c in contacts]
    assert middles == pytest.approx([300, 530, 790, 1020], abs=6)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_pieces_tile_the_path_in_order(seed: int) -> None:
    doodle = analyse(random_doodle(seed).strokes, CONTEXT)
    pieces = doodle.pieces
    assert pieces[0].start == 0
    assert pieces[-1].end == len(doodle.path) - 1
    for before, after in itertools.pairwise(pieces):
        assert before.end == after.start
        assert before.start < before.end
    for piece in pieces:
        heights = doodle.path.heights[piece.start : piece.end + 1]
        assert piece.apex_height == pytest.approx(heights.max())
        assert piece.start <= piece.apex <= piece.end


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.1, 4.0))
def test_holds_are_the_samples_some_still_window_covers(seed: int, wander: float) -> None:
    from kiosk.doodle.path import PenPath

    rng = np.random.default_rng(seed)
    count = 150
    points = 500 + np.cumsum(rng.normal(0, wander, (count, 2)), axis=0)
    times = np.linspace(0, 1.5, count)
    path = PenPath(points, times, np.ones(count, dtype=bool), 800 - points[:, 1])
    window = int(np.ceil(0.4 / (times[1] - times[0]) - 1e-6))
    covered = np.zeros(count, dtype=bool)
    for i in range(count - window):
        extent = np.ptp(points[i : i + window + 1], axis=0)
        if np.hypot(*extent) <= CONTEXT.still_spread:
            covered[i : i + window + 1] = True
    expected = []
    for i in np.flatnonzero(covered):
        if expected and expected[-1][1] == i - 1:
            expected[-1] = (expected[-1][0], int(i))
        else:
            expected.append((int(i), int(i)))
    assert find_holds(path, CONTEXT) == expected


def test_the_analysed_doodle_gives_its_movements() -> None:
    doodle = analyse(DoodleBuilder().trot(steps=2).build().strokes, CONTEXT)
    directions = [m.direction for m in doodle.movements]
    assert {"up_right", "down_right"} <= set(directions)
    assert doodle.movements[0].start == 0 and doodle.movements[-1].end == len(doodle.path) - 1
