"""prepare_path: checks, joining strokes, even resampling; movements: 8-way runs."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.model import DoodleSettings
from kiosk.doodle.path import movements, prepare_path
from kiosk.errors import UnusableInput
from kiosk.strokes import Stroke
from tests.characters import make_cat

CONTEXT = DoodleContext.from_character(make_cat())


def line(
    start: tuple[float, float], end: tuple[float, float], t0: float, t1: float, n: int = 50
) -> Stroke:
    u = np.linspace(0, 1, n)
    points = np.outer(1 - u, start) + np.outer(u, end)
    return Stroke.from_points(points, t0 + (t1 - t0) * u)


def test_times_run_from_the_first_sample_evenly() -> None:
    path = prepare_path([line((100, 700), (500, 700), 12.0, 13.0)], CONTEXT)
    assert path.times[0] == 0.0
    assert path.times[-1] == pytest.approx(1.0)
    step = 1 / DoodleSettings().sample_rate
    assert np.diff(path.times) == pytest.approx(np.full(len(path) - 1, step))
    assert path.heights == pytest.approx(np.full(len(path), 100.0))


def test_a_pen_lift_is_bridged_and_marked_pen_up() -> None:
    first = line((100, 700), (300, 700), 0.0, 0.5)
    second = line((400, 700), (600, 700), 1.0, 1.5)
    path = prepare_path([first, second], CONTEXT)
    lifted = (path.times > 0.502) & (path.times < 0.998)
    assert not path.pen_down[lifted].any()
    assert path.pen_down[~lifted].all()
    middle = np.argmin(np.abs(path.times - 0.75))
    assert path.points[middle, 0] == pytest.approx(350, abs=2)


def test_a_stroke_with_an_earlier_clock_is_moved_after_the_one_before() -> None:
    first = line((100, 700), (300, 700), 5.0, 5.5)
    second = line((300, 700), (500, 700), 0.0, 0.5)
    path = prepare_path([first, second], CONTEXT)
    assert np.all(np.diff(path.times) > 0)
    assert path.times[-1] == pytest.approx(1.0, abs=0.01)
    assert path.points[-1, 0] == pytest.approx(500, abs=3)


def test_unusable_doodles_say_what_is_wrong() -> None:
    with pytest.raises(UnusableInput, match="empty"):
        prepare_path([], CONTEXT)
    with pytest.raises(UnusableInput, match="stroke 2"):
        bad = line((0, 0), (10, 10), 1, 2)
        prepare_path(
            [line((0, 0), (100, 100), 0, 1), Stroke(bad.points, bad.times * np.nan, bad.pressure)],
            CONTEXT,
        )
    with pytest.raises(UnusableInput, match="single tap"):
        prepare_path([Stroke.from_points([[10, 10], [11, 10]])], CONTEXT)
    with pytest.raises(UnusableInput, match="no timing"):
        prepare_path([Stroke.from_points([[10, 10], [500, 10]], [3.0, 3.0])], CONTEXT)
    with pytest.raises(UnusableInput, match="off the drawing surface"):
        prepare_path([line((-500, 100), (-100, 100), 0, 1)], CONTEXT, surface=(1920, 1080))


def test_a_long_press_in_one_place_is_not_a_tap() -> None:
    press = Stroke.from_points(np.tile([[500.0, 790.0]], (200, 1)), np.linspace(0, 1, 200))
    assert len(prepare_path([press], CONTEXT)) == DoodleSettings().sample_rate + 1


@settings(max_examples=50, deadline=None)
@given(st.floats(0.2, 0.8), st.floats(0.5, 3.0), st.floats(0.0, 5.0))
def test_smoothing_removes_jitter_but_keeps_the_line(
    noise: float, duration: float, t0: float
) -> None:
    rng = np.random.default_rng(0)
    n = int(duration * 200)
    x = np.linspace(100, 900, n)
    y = 700 + rng.normal(0, noise * 4, n)
    path = prepare_path(
        [Stroke.from_points(np.c_[x, y], t0 + np.linspace(0, duration, n))], CONTEXT
    )
    assert np.std(path.points[:, 1] - 700) < noise * 4
    assert path.points[0, 0] == pytest.approx(100, abs=8)
    assert path.points[-1, 0] == pytest.approx(900, abs=8)


def test_no_smoothing_setting_keeps_the_samples() -> None:
    context = DoodleContext.from_character(make_cat(), DoodleSettings(smoothing=0.0))
    stroke = Stroke.from_points([[100, 700], [200, 600], [300, 700]], [0.0, 0.5, 1.0])
    path = prepare_path([stroke], context)
    assert path.points[len(path) // 2] == pytest.approx([200, 600])


def test_movements_are_runs_of_eight_directions() -> None:
    corners = [(100, 700), (300, 700), (400, 600), (400, 400), (200, 600)]
    strokes = [
        line(a, b, i * 1.0, i * 1.0 + 0.99) for i, (a, b) in enumerate(itertools.pairwise(corners))
    ]
    path = prepare_path(
        strokes, DoodleContext.from_character(make_cat(), DoodleSettings(smoothing=0.0))
    )
    runs = movements(path, spacing=10.0)
    assert [m.direction for m in runs] == ["right", "up_right", "up", "down_left"]
    assert all(a.end == b.start for a, b in itertools.pairwise(runs))
    assert runs[0].start == 0 and runs[-1].end == len(path) - 1
    assert runs[0].start_point == pytest.approx((100, 700))
    assert runs[2].end_point == pytest.approx((400, 400), abs=12)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.3, 2.5), st.floats(0.0, 100.0))
def test_drawing_more_does_not_move_the_samples_already_there(cut: float, t0: float) -> None:
    """The grid is fixed steps from the first sample: a doodle read again with more drawn
    has the same sample times, and the same points wherever the smoothing cannot reach the
    end; so what was read of the earlier part stays exactly as it was (live playback)."""
    rng = np.random.default_rng(1)
    times = t0 + np.cumsum(rng.uniform(0.003, 0.006, 700))
    x = 100 + 300 * (times - t0)
    y = 700 - 60 * np.abs(np.sin(4 * (times - t0))) + rng.normal(0, 1, len(times))
    whole = prepare_path([Stroke.from_points(np.c_[x, y], times)], CONTEXT)
    keep = times <= t0 + cut
    part = prepare_path([Stroke.from_points(np.c_[x, y][keep], times[keep])], CONTEXT)
    even = len(part) - 1  # the last sample is at the end itself, maybe off the grid
    assert np.array_equal(part.times[:even], whole.times[:even])
    sigma = DoodleSettings().smoothing * DoodleSettings().sample_rate
    reach = even - int(np.ceil(5 * sigma)) - 3
    assert np.array_equal(part.points[:reach], whole.points[:reach])
