"""Hostile input past the files: the sample boundary, replay pacing, bounded doodles and sketches.

Issue 14: coordinates of 1e300 reach no drawing code, a replay's clock that
runs backwards or jumps by hours still plays to its end, the doodle's arrays
are sized by sample count and not by time or distance, and recognition of
hundreds of strokes is refused in a sentence rather than read for minutes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.sample import PenSample, bounded_sample
from kiosk.app.replay import MAX_GAP, paced
from kiosk.doodle.geometry import resample_by_distance
from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.files.drawing import read_drawing
from kiosk.sketch import geometry
from kiosk.sketch.geometry import contact_table, link_geometries
from kiosk.sketch.progress import describe_progress
from kiosk.sketch.recognize import MAX_STROKES, recognize
from kiosk.strokes import Stroke
from tests.conftest import REPO

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=200, deadline=None)
@given(x=ANY_FLOAT, y=ANY_FLOAT, t=ANY_FLOAT, pressure=ANY_FLOAT, tilt=ANY_FLOAT)
def test_bounded_samples_stay_near_the_surface(x, y, t, pressure, tilt) -> None:
    sample = PenSample(t, x, y, pressure, True, True, tilt_x=tilt)
    bounded = bounded_sample(sample, (1920, 1080))
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(t)):
        assert bounded is None
        return
    assert bounded is not None
    assert -1920 <= bounded.x <= 3840 and -1080 <= bounded.y <= 2160
    assert 0.0 <= bounded.pressure <= 1.0
    assert bounded.tilt_x is None or math.isfinite(bounded.tilt_x)
    if 0 <= x <= 1920 and 0 <= y <= 1080 and 0 <= pressure <= 1 and math.isfinite(tilt):
        assert bounded is sample  # an ordinary sample is passed on as it is


@settings(max_examples=100, deadline=None)
@given(times=st.lists(ANY_FLOAT, min_size=1, max_size=40))
def test_paced_times_run_forward_with_bounded_pauses(times) -> None:
    samples = [PenSample(t, 1.0, 2.0, 0.5, True) for t in times]
    result = paced(samples)
    finite = [t for t in times if math.isfinite(t)]
    assert len(result) == len(finite)
    steps = np.diff([s.time for s in result])
    assert np.all(steps >= 0) and np.all(steps <= MAX_GAP * (1 + 1e-12))
    assert all(math.isfinite(s.time) for s in result)


def test_paced_keeps_an_ordinary_recording_as_it_is() -> None:
    samples = [PenSample(0.01 * k, 1.0, 2.0) for k in range(50)]
    assert paced(samples) == samples


def test_resample_by_distance_is_bounded_by_the_points() -> None:
    points = np.array([[0.0, 0.0], [1e20, 0.0], [1e20, 5.0], [1e300, 1e300]])
    chosen = resample_by_distance(points, 5.0)
    assert list(chosen) == [0, 1, 2, 3]
    rng = np.random.default_rng(3)
    for _ in range(50):  # the bounded form chooses what the marks would
        walk = np.cumsum(rng.normal(0, 30, (30, 2)), axis=0)
        assert len(resample_by_distance(walk, 0.5)) <= len(walk)


def _doodle(times_ms: list[float], xs: list[float] | None = None) -> list[Stroke]:
    xs = xs or [100.0 + 100 * k for k in range(len(times_ms))]
    ys = [800.0 - 100 * (k % 2) for k in range(len(times_ms))]
    return [Stroke.from_points(list(zip(xs, ys, strict=True)), np.array(times_ms) / 1000)]


@pytest.mark.parametrize(
    ("doodle", "reason"),
    [
        (_doodle([0, 10, 20, 2**32, 2**32 + 10, 2**32 + 20]), "pauses"),
        (_doodle([0, 10, 20, 30, 40, 50], [100, 200, 300, 1e20, 500, 600]), "pixels away"),
        (_doodle([0, 50_000, 100_000, 150_000, 200_000, 250_000, 300_000, 350_000]), "lasts"),
    ],
    ids=["gap-2^32-ms", "far-point", "too-long"],
)
def test_absurd_doodles_are_unusable_input(doodle: list[Stroke], reason: str) -> None:
    from kiosk.doodle.context import DoodleContext
    from kiosk.doodle.path import prepare_path

    character = recognize(read_drawing(REPO / "examples" / "cat.inkml"))
    context = DoodleContext.from_character(character)
    with pytest.raises(UnusableInput, match=reason):
        prepare_path(doodle, context)


def test_many_strokes_are_refused_in_a_sentence() -> None:
    cat = read_drawing(REPO / "examples" / "cat.inkml")
    dots = [Stroke.from_points([[5.0 * k, 5.0], [5.0 * k + 1, 6.0]]) for k in range(MAX_STROKES)]
    with pytest.raises(NotInterpretable) as raised:
        recognize(cat + dots)
    assert raised.value.code == "too_many_parts"
    progress = describe_progress(cat + dots)
    assert progress.hint_code == "too_many_parts"


def test_contact_table_in_blocks_is_the_same_table(monkeypatch: pytest.MonkeyPatch) -> None:
    strokes = read_drawing(REPO / "examples" / "cat_with_ears.inkml")
    links = link_geometries(strokes)
    whole = contact_table(links)
    geometry.forget_contacts()  # or the kept table would come back
    monkeypatch.setattr(geometry, "_BLOCK_BYTES", 1)  # one link per block
    blocked = contact_table(links)
    assert blocked is not whole
    for name in ("gap", "meeting", "position", "inside", "point_distance", "end_side"):
        np.testing.assert_array_equal(getattr(blocked, name), getattr(whole, name), name)


def test_a_drawing_of_lines_all_crossing_is_refused_as_too_busy() -> None:
    """Thirty long lines crossing one another: millions of leg chains, refused at once."""
    rng = np.random.default_rng(14)
    strokes = []
    for _ in range(30):
        start, end = rng.uniform(0, 1000, (2, 2))
        strokes.append(Stroke.from_points(np.linspace(start, end, 20)))
    with pytest.raises(NotInterpretable) as raised:
        recognize(strokes)
    assert raised.value.code == "too_busy"
    assert describe_progress(strokes).hint_code == "too_busy"
