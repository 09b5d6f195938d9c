"""Tests for the evdev event-to-frame state machine."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.evdev_decode import (
    ABS_DISTANCE,
    ABS_PRESSURE,
    ABS_TILT_X,
    ABS_TILT_Y,
    ABS_X,
    ABS_Y,
    BTN_STYLUS,
    BTN_STYLUS2,
    BTN_TOOL_PEN,
    BTN_TOOL_RUBBER,
    BTN_TOUCH,
    EV_ABS,
    EV_KEY,
    EV_MSC,
    EV_SYN,
    SYN_DROPPED,
    SYN_REPORT,
    AbsInfo,
    EvdevFrameDecoder,
    ranges_from_absinfo,
)
from drivers.raw import RawPenFrame
from drivers.sample import BUTTON_BARREL, BUTTON_BARREL_2

ABSINFO = {
    ABS_X: AbsInfo(0, 44704, resolution=200),
    ABS_Y: AbsInfo(0, 27940, resolution=200),
    ABS_PRESSURE: AbsInfo(0, 2047),
    ABS_TILT_X: AbsInfo(-64, 63, resolution=57),
    ABS_TILT_Y: AbsInfo(-64, 63, resolution=57),
    ABS_DISTANCE: AbsInfo(0, 63),
}


def run(decoder: EvdevFrameDecoder, events: list[tuple[int, int, int]]) -> list[RawPenFrame]:
    frames = []
    for index, (type_, code, value) in enumerate(events):
        frame = decoder.event(index * 0.001, type_, code, value)
        if frame is not None:
            frames.append(frame)
    return frames


SYN = (EV_SYN, SYN_REPORT, 0)


def test_values_carry_over_between_frames() -> None:
    frames = run(
        EvdevFrameDecoder(ABSINFO),
        [
            (EV_KEY, BTN_TOOL_PEN, 1),
            (EV_ABS, ABS_X, 1000),
            (EV_ABS, ABS_Y, 2000),
            (EV_MSC, 0, 12345),
            SYN,
            (EV_KEY, BTN_TOUCH, 1),
            (EV_ABS, ABS_PRESSURE, 500),
            SYN,
            (EV_ABS, ABS_X, 1010),
            SYN,
            (EV_KEY, BTN_TOUCH, 0),
            (EV_ABS, ABS_PRESSURE, 0),
            SYN,
            (EV_KEY, BTN_TOOL_PEN, 0),
            SYN,
        ],
    )
    summary = [(f.x, f.y, f.pressure, f.tip_down, f.in_range) for f in frames]
    assert summary == [
        (1000, 2000, 0, False, True),
        (1000, 2000, 500, True, True),
        (1010, 2000, 500, True, True),
        (1010, 2000, 0, False, True),
        (1010, 2000, 0, False, False),
    ]
    assert frames[1].time == pytest.approx(0.007)


def test_eraser_buttons_and_tilt() -> None:
    frames = run(
        EvdevFrameDecoder(ABSINFO),
        [
            (EV_KEY, BTN_TOOL_RUBBER, 1),
            (EV_ABS, ABS_TILT_X, 57),
            (EV_ABS, ABS_TILT_Y, -57),
            SYN,
            (EV_KEY, BTN_TOOL_RUBBER, 0),
            (EV_KEY, BTN_TOOL_PEN, 1),
            (EV_KEY, BTN_STYLUS, 1),
            (EV_KEY, BTN_STYLUS2, 1),
            SYN,
        ],
    )
    assert frames[0].eraser and frames[0].in_range
    assert frames[0].tilt_x == pytest.approx(math.degrees(1.0))
    assert frames[0].tilt_y == pytest.approx(-math.degrees(1.0))
    assert not frames[1].eraser and frames[1].buttons == BUTTON_BARREL | BUTTON_BARREL_2


def test_syn_dropped_discards_until_the_next_report_and_resync_restores() -> None:
    decoder = EvdevFrameDecoder(ABSINFO)
    frames = run(
        decoder,
        [
            (EV_KEY, BTN_TOOL_PEN, 1),
            (EV_ABS, ABS_X, 100),
            SYN,
            (EV_SYN, SYN_DROPPED, 0),
            (EV_ABS, ABS_X, 99999),  # half a frame: must not be believed
            SYN,
            (EV_ABS, ABS_Y, 300),
            SYN,
        ],
    )
    assert [(f.x, f.y) for f in frames] == [(100, 0), (100, 300)]
    assert decoder.dropped == 1
    decoder.event(1.0, EV_SYN, SYN_DROPPED, 0)
    decoder.resync({ABS_X: 500, ABS_Y: 600, ABS_PRESSURE: 50}, {BTN_TOOL_PEN, BTN_TOUCH})
    frame = decoder.event(1.1, EV_SYN, SYN_REPORT, 0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (500, 600, 50)
    assert frame.tip_down


def test_device_without_tool_keys_is_in_range_and_without_touch_uses_pressure() -> None:
    decoder = EvdevFrameDecoder({ABS_X: AbsInfo(0, 100), ABS_Y: AbsInfo(0, 100)})
    frames = run(decoder, [(EV_ABS, ABS_X, 5), SYN, (EV_ABS, ABS_PRESSURE, 3), SYN])
    assert frames[0].in_range and not frames[0].tip_down
    assert frames[1].tip_down
    # Declared capabilities win over learning.
    strict = EvdevFrameDecoder(tool_keys=True, touch_key=True)
    (frame,) = run(strict, [(EV_ABS, ABS_PRESSURE, 3), SYN])
    assert not frame.in_range and not frame.tip_down


def test_pressure_is_relative_to_its_minimum() -> None:
    decoder = EvdevFrameDecoder({**ABSINFO, ABS_PRESSURE: AbsInfo(-100, 923)})
    (frame,) = run(decoder, [(EV_ABS, ABS_PRESSURE, -50), SYN])
    assert frame.pressure == 50


def test_ranges_from_absinfo() -> None:
    ranges = ranges_from_absinfo(ABSINFO)
    assert (ranges.x_max, ranges.y_max, ranges.pressure_max) == (44704, 27940, 2047)
    assert ranges.width_mm == pytest.approx(223.52) and ranges.height_mm == pytest.approx(139.7)
    plain = ranges_from_absinfo({ABS_X: AbsInfo(0, 10), ABS_Y: AbsInfo(0, 10)})
    assert plain.width_mm is None and plain.pressure_max == 0
    with pytest.raises(ValueError):
        ranges_from_absinfo({ABS_X: AbsInfo(0, 10)})


events = st.tuples(
    st.sampled_from([EV_SYN, EV_KEY, EV_ABS, EV_MSC, 2, 5, 0x15]),
    st.one_of(
        st.sampled_from(
            [
                SYN_REPORT,
                SYN_DROPPED,
                ABS_X,
                ABS_Y,
                ABS_PRESSURE,
                ABS_TILT_X,
                ABS_TILT_Y,
                BTN_TOUCH,
                BTN_TOOL_PEN,
                BTN_TOOL_RUBBER,
                BTN_STYLUS,
                BTN_STYLUS2,
            ]
        ),
        st.integers(0, 0x2FF),
    ),
    st.integers(-(2**31), 2**31 - 1),
)
pen_frames = st.lists(
    st.tuples(st.integers(0, 44704), st.integers(0, 27940), st.integers(0, 2047), st.booleans()),
    min_size=1,
    max_size=6,
)


@settings(max_examples=200, deadline=None)
@given(st.lists(events, max_size=80), pen_frames)
def test_fuzz_arbitrary_events_then_valid_frames_resynchronise(
    garbage: list[tuple[int, int, int]], valid: list[tuple[int, int, int, bool]]
) -> None:
    decoder = EvdevFrameDecoder(ABSINFO)
    run(decoder, garbage)  # never raises
    stream = [SYN]  # a report boundary, as the kernel always sends one
    for x, y, pressure, touch in valid:
        stream += [
            (EV_KEY, BTN_TOOL_RUBBER, 0),
            (EV_KEY, BTN_TOOL_PEN, 1),
            (EV_KEY, BTN_STYLUS, 0),
            (EV_KEY, BTN_STYLUS2, 0),
            (EV_KEY, BTN_TOUCH, int(touch)),
            (EV_ABS, ABS_X, x),
            (EV_ABS, ABS_Y, y),
            (EV_ABS, ABS_PRESSURE, pressure),
            SYN,
        ]
    frames = run(decoder, stream)
    # The boundary report gives one frame of leftover state, unless it ended
    # a SYN_DROPPED discard; then every valid frame decodes exactly.
    assert len(frames) in (len(valid), len(valid) + 1)
    decoded = [(f.x, f.y, f.pressure, f.tip_down) for f in frames]
    assert decoded[-len(valid) :] == valid
    assert all(f.in_range and not f.eraser and f.buttons == 0 for f in frames[-len(valid) :])
