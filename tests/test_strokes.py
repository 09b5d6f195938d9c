"""Stroke segmentation on generated sample streams whose strokes are known in advance."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.sample import PenSample
from kiosk.strokes import Stroke, StrokeSegmenter, strokes_from_samples

PERIOD = 0.005  # a 200 Hz tablet
MIN_UP = 0.03


def down(t: float, x: float, y: float, pressure: float = 0.5) -> PenSample:
    return PenSample(time=t, x=x, y=y, pressure=pressure, tip_down=True, in_range=True)


def hover(t: float, x: float, y: float) -> PenSample:
    return PenSample(time=t, x=x, y=y, pressure=0.0, tip_down=False, in_range=True)


@st.composite
def drawings(
    draw: st.DrawFn, chatter: bool = True, sag: bool = True
) -> tuple[list[PenSample], list[np.ndarray]]:
    """A stream of samples and, for each stroke, the points it must yield.

    Strokes are separated by pen-ups well over ``MIN_UP``; inside a stroke the
    tip may chatter (up for well under ``MIN_UP``), samples may be duplicated
    and pressure may sag between the two thresholds without ending it.
    """
    samples: list[PenSample] = []
    expected: list[np.ndarray] = []
    t = draw(st.floats(0, 1000))
    for _ in range(draw(st.integers(1, 5))):
        # Hover before the stroke (leaving range now and then).
        for _ in range(draw(st.integers(0, 8))):
            samples.append(replace(hover(t, 5.0, 5.0), in_range=draw(st.booleans())))
            t += PERIOD
        t += draw(st.floats(MIN_UP * 1.5, 0.5))
        count = draw(st.integers(1, 40))
        points: list[tuple[float, float]] = []
        pressed = False
        for index in range(count):
            x, y = float(draw(st.integers(0, 1920))), float(draw(st.integers(0, 1080)))
            # Pressing needs the press threshold; once down, pressure may sag to the release one.
            pressure = draw(st.floats(0.011, 1.0) if pressed and sag else st.floats(0.02, 1.0))
            pressed = True
            sample = down(t, x, y, pressure)
            samples.append(sample)
            points.append((x, y))
            if draw(st.integers(0, 9)) == 0:
                samples.append(sample)  # a duplicated report
            t += PERIOD
            if chatter and index < count - 1 and draw(st.integers(0, 9)) == 0:
                # Chatter: the tip lifts for less than the minimum pen-up time.
                for _ in range(draw(st.integers(1, 3))):
                    lifted = draw(st.sampled_from(["tip", "pressure"]))
                    samples.append(
                        hover(t, x, y)
                        if lifted == "tip"
                        else down(t, x, y, draw(st.floats(0.0, 0.0099)))
                    )
                    t += PERIOD
                pressed = False
        expected.append(np.array(points).reshape(-1, 2))
        samples.append(hover(t, 5.0, 5.0))
        t += PERIOD
    return samples, expected


@settings(max_examples=150, deadline=None)
@given(drawings())
def test_generated_streams_give_the_known_strokes(
    drawing: tuple[list[PenSample], list[np.ndarray]],
) -> None:
    samples, expected = drawing
    strokes = strokes_from_samples(samples)
    assert len(strokes) == len(expected)
    for stroke, points in zip(strokes, expected, strict=True):
        np.testing.assert_array_equal(stroke.points, points)
        assert np.all(np.diff(stroke.times) >= 0)
        assert np.all((stroke.pressure >= 0) & (stroke.pressure <= 1))


@settings(max_examples=100, deadline=None)
@given(drawings(), st.data())
def test_live_feed_returns_each_stroke_once_and_flush_the_last(
    drawing: tuple[list[PenSample], list[np.ndarray]], data: st.DataObject
) -> None:
    samples, expected = drawing
    segmenter = StrokeSegmenter()
    completed: list[Stroke] = []
    for sample in samples:
        stroke = segmenter.feed(sample)
        if stroke is not None:
            completed.append(stroke)
        # The live view always shows a prefix of a stroke still to be completed.
        live = segmenter.current_points()
        if len(live):
            target = expected[len(completed)]
            np.testing.assert_array_equal(live, target[: len(live)])
    last = segmenter.flush()
    if last is not None:
        completed.append(last)
    assert segmenter.flush() is None
    assert [len(s) for s in completed] == [len(p) for p in expected]


@settings(max_examples=100, deadline=None)
@given(drawings(chatter=False, sag=False), st.data())
def test_dropped_samples_lose_only_those_points(
    drawing: tuple[list[PenSample], list[np.ndarray]], data: st.DataObject
) -> None:
    # (Without chatter: a report lost right after a short lift can rightly make it a long
    # one; without sagging pressure: a lost press can rightly leave the next one too light.)
    samples, _ = drawing
    kept = [s for s in samples if not (s.tip_down and data.draw(st.integers(0, 4)) == 0)]
    # What must remain: each run of tip-down reports, less the lost ones and repeats.
    expected: list[list[tuple[float, float]]] = []
    previous: PenSample | None = None
    for sample in kept:
        if sample.tip_down:
            if previous is None or not previous.tip_down:
                expected.append([])
            if sample != previous:
                expected[-1].append((sample.x, sample.y))
        previous = sample
    strokes = strokes_from_samples(kept)
    assert [s.points.tolist() for s in strokes] == [
        [list(p) for p in run] for run in expected if run
    ]


@settings(max_examples=100, deadline=None)
@given(drawings(), st.data())
def test_clock_stepping_back_is_clamped(
    drawing: tuple[list[PenSample], list[np.ndarray]], data: st.DataObject
) -> None:
    samples, expected = drawing
    # One step per report time, so a duplicated report stays a duplicate.
    steps = {
        t: data.draw(st.sampled_from([0.0, 0.0, 0.0, PERIOD * 0.9]))
        for t in sorted({s.time for s in samples})
    }
    jittered = [replace(s, time=s.time - steps[s.time]) for s in samples]
    strokes = strokes_from_samples(jittered)
    assert len(strokes) == len(expected)
    for stroke, points in zip(strokes, expected, strict=True):
        assert np.all(np.diff(stroke.times) >= 0)
        # A stepped-back sample can coincide with its predecessor and be dropped as a duplicate.
        assert len(stroke) <= len(points)
        assert {tuple(p) for p in stroke.points} <= {tuple(p) for p in points}


def test_pressure_hysteresis() -> None:
    # Pressure between the thresholds neither starts a stroke nor ends one.
    samples = [
        down(0.00, 0, 0, 0.015),  # under the press threshold: still up
        down(0.01, 1, 0, 0.02),  # pressed
        down(0.02, 2, 0, 0.015),  # sagging but over release: still down
        down(0.03, 3, 0, 0.005),  # released
        down(0.10, 4, 0, 0.015),  # between thresholds after the lift: up
        hover(0.20, 5, 0),
    ]
    strokes = strokes_from_samples(samples)
    assert len(strokes) == 1
    np.testing.assert_array_equal(strokes[0].points, [[1, 0], [2, 0]])


def test_chatter_joins_but_a_real_lift_splits() -> None:
    samples = [down(0.000, 0, 0), down(0.005, 1, 0), hover(0.010, 1, 0)]
    samples += [down(0.030, 2, 0), hover(0.035, 2, 0), down(0.080, 3, 0), hover(0.2, 3, 0)]
    strokes = strokes_from_samples(samples)
    # 0.010 -> 0.030 is a 20 ms lift (joined); 0.035 -> 0.080 is 45 ms (split).
    assert [len(s) for s in strokes] == [3, 1]


def test_stroke_is_returned_only_after_the_lift_settles() -> None:
    segmenter = StrokeSegmenter(min_up_time=0.03)
    assert segmenter.feed(down(0.0, 0, 0)) is None
    assert segmenter.feed(hover(0.01, 0, 0)) is None
    assert segmenter.in_stroke and not segmenter.pen_down
    assert segmenter.feed(hover(0.02, 0, 0)) is None
    stroke = segmenter.feed(hover(0.04, 0, 0))
    assert stroke is not None and len(stroke) == 1
    assert not segmenter.in_stroke


def test_mouse_without_pressure_draws_at_full_pressure() -> None:
    samples = [down(0.0, 0, 0, 0.0), down(0.01, 5, 5, 0.0), hover(0.1, 5, 5)]
    (stroke,) = strokes_from_samples(samples)
    np.testing.assert_array_equal(stroke.pressure, [1.0, 1.0])


def test_non_finite_coordinates_are_ignored() -> None:
    samples = [down(0.0, 0, 0), down(0.005, float("nan"), 1), down(0.01, 2, 2), hover(0.1, 0, 0)]
    (stroke,) = strokes_from_samples(samples)
    np.testing.assert_array_equal(stroke.points, [[0, 0], [2, 2]])


def test_reset_discards_the_stroke_in_progress() -> None:
    segmenter = StrokeSegmenter()
    segmenter.feed(down(0.0, 0, 0))
    segmenter.reset()
    assert segmenter.flush() is None
    assert segmenter.current_points().shape == (0, 2)


def test_thresholds_are_checked() -> None:
    with pytest.raises(ValueError):
        StrokeSegmenter(press_threshold=0.01, release_threshold=0.02)
