"""Wacom report formats: recorded tablets, hand-built packets, and garbage."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.hid.wacom import BambooPenParser, IntuosPenParser
from drivers.hidrecorder import read_hid_recording
from drivers.raw import AxisRanges

BAMBOO_RANGES = AxisRanges(0, 15200, 0, 9500, 1023)
INTUOS_RANGES = AxisRanges(0, 31496, 0, 19685, 2047)


def bamboo(status: int, x: int, y: int, pressure: int, distance: int = 0) -> bytes:
    return bytes(
        [2, status, x & 0xFF, x >> 8, y & 0xFF, y >> 8, pressure & 0xFF, pressure >> 8, distance, 0]
    )


def test_bamboo_packet_fields() -> None:
    parser = BambooPenParser(BAMBOO_RANGES)
    frame = parser.decode(bamboo(0xE1 | 0x02, 1234, 5678, 900), 2.0)
    assert frame is not None
    assert (frame.x, frame.y, frame.pressure, frame.buttons) == (1234, 5678, 900, 1)
    assert frame.tip_down and frame.in_range and not frame.eraser and frame.time == 2.0
    eraser = parser.decode(bamboo(0xE9, 10, 20, 30), 2.1)
    assert eraser is not None and eraser.eraser and eraser.tip_down
    # Out of proximity (0x40 clear): the position stays where it was.
    hover = parser.decode(bamboo(0x80, 9999, 9999, 0), 2.2)
    assert hover is not None and (hover.x, hover.y) == (10, 20) and not hover.tip_down
    gone = parser.decode(bamboo(0x00, 0, 0, 0), 2.3)
    assert gone is not None and not gone.in_range


def intuos(
    status: int, x: int, y: int, pressure: int = 0, tilt_x: int = 64, tilt_y: int = 64
) -> bytes:
    pressure_high, pressure_low = pressure >> 3, pressure & 0x7
    byte7 = (pressure_low >> 1) << 6 | (tilt_x >> 1) & 0x3F
    byte8 = (tilt_x & 1) << 7 | tilt_y & 0x7F
    return bytes(
        [
            2,
            status | pressure_low & 1,
            x >> 9 & 0xFF,
            x >> 1 & 0xFF,
            y >> 9 & 0xFF,
            y >> 1 & 0xFF,
            pressure_high,
            byte7,
            byte8,
            (x & 1) << 1 | y & 1,
        ]
    )


def test_intuos_needs_the_enter_packet_then_decodes_positions() -> None:
    parser = IntuosPenParser(INTUOS_RANGES)
    assert parser.decode(intuos(0xE0, 1001, 2001, 500), 0.0) is None  # tool unknown yet
    enter = bytes.fromhex("02c2802238 0a9a910000".replace(" ", ""))  # General Pen 0x100802
    assert parser.decode(enter, 0.1) is None  # the tool is known now, with no position yet
    frame = parser.decode(intuos(0xE0, 20001, 12345, 1501, tilt_x=100, tilt_y=10), 0.2)
    assert frame is not None
    assert (frame.x, frame.y, frame.pressure) == (20001, 12345, 1501)
    assert frame.tip_down and not frame.eraser
    assert (frame.tilt_x, frame.tilt_y) == (36.0, -54.0)
    light = parser.decode(intuos(0xE0, 20002, 12346, 8), 0.3)
    assert light is not None and not light.tip_down  # kernel threshold: pressure > 10
    leave = parser.decode(bytes([2, 0x80, 0, 0, 0, 0, 0, 0, 0, 0]), 0.4)
    assert leave is not None and not leave.in_range
    assert parser.decode(intuos(0xE0, 1, 1, 900), 0.5) is None  # the tool left


def test_intuos_puck_packets_are_not_the_pen() -> None:
    """A mouse or lens cursor (its enter packet's tool id says so) is not drawn with."""
    parser = IntuosPenParser(INTUOS_RANGES)
    assert parser.decode(bytes.fromhex("02c2017000000000 0000".replace(" ", "")), 0.0) is None
    assert parser.decode(intuos(0xF0, 1000, 1000, 0), 0.1) is None  # a 2D mouse packet
    assert parser.decode(intuos(0xE0, 1000, 1000, 900), 0.15) is None  # even if it looks so
    assert parser.decode(bytes([2, 0x20, 0, 0, 0, 0, 0, 0, 0, 0]), 0.2) is None
    assert parser.decode(bytes([2, 0x80, 0, 0, 0, 0, 0, 0, 0, 0]), 0.3) is None
    assert parser.decode(bytes([0x10, 0x80] + [0] * 8), 0.4) is None


def test_intuos_eraser_tool() -> None:
    parser = IntuosPenParser(INTUOS_RANGES)
    parser.decode(bytes.fromhex("02c280a2380a9a910000"), 0.0)  # General Pen eraser 0x10080a
    frame = parser.decode(intuos(0xE0, 500, 600, 300), 0.1)
    assert frame is not None and frame.eraser and frame.tip_down


@pytest.mark.parametrize(
    ("name", "x_max", "y_max", "pressure_max", "strokes"),
    [
        ("Wacom_Bamboo_Pen_056a_00D4.hid", 14720, 9200, 1023, 6),
        ("Wacom_Intuos_S_056a_030E.hid", 15200, 9500, 1023, 7),
        ("Wacom_Intuos_Pro_S_056a_0314.hid", 31496, 19685, 2047, 4),
    ],
)
def test_recorded_wacoms_decode_through_their_profiles(
    device_data: Path, name: str, x_max: int, y_max: int, pressure_max: int, strokes: int
) -> None:
    recording = read_hid_recording(device_data / "hid" / name)
    assert (recording.ranges.x_max, recording.ranges.y_max) == (x_max, y_max)
    assert recording.ranges.pressure_max == pressure_max
    down = [frame for frame in recording.frames if frame.tip_down]
    assert down and max(frame.pressure for frame in down) > pressure_max // 2
    starts = sum(
        1
        for before, after in zip((None, *recording.frames), recording.frames, strict=False)
        if after.tip_down and not (before and before.tip_down)
    )
    assert starts == strokes


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=12), max_size=10))
def test_garbage_never_raises_and_decoding_resumes(garbage: list[bytes]) -> None:
    bamboo_parser = BambooPenParser(BAMBOO_RANGES)
    intuos_parser = IntuosPenParser(INTUOS_RANGES)
    for report in garbage:
        bamboo_parser.decode(report, 0.0)
        intuos_parser.decode(report, 0.0)
    frame = bamboo_parser.decode(bamboo(0xE1, 77, 88, 99), 1.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (77, 88, 99)
    intuos_parser.decode(bytes.fromhex("02c2802238 0a9a910000".replace(" ", "")), 1.0)
    frame = intuos_parser.decode(intuos(0xE0, 4321, 1234, 700), 1.1)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (4321, 1234, 700)


def test_bamboo_is_in_range_only_once_a_position_was_reported() -> None:
    parser = BambooPenParser(BAMBOO_RANGES)
    # In range but not yet in proximity: no position, so no hovering pen (the
    # kernel reports nothing either); before, this was a pen at (0, 0).
    early = parser.decode(bamboo(0x80, 0, 0, 0), 0.0)
    assert early is not None and not early.in_range and not early.tip_down
    near = parser.decode(bamboo(0xC0, 500, 600, 0), 0.1)
    assert near is not None and near.in_range and (near.x, near.y) == (500, 600)
    high = parser.decode(bamboo(0x80, 0, 0, 0), 0.2)
    assert high is not None and high.in_range and (high.x, high.y) == (500, 600)
    parser.decode(bamboo(0x00, 0, 0, 0), 0.3)
    again = parser.decode(bamboo(0x80, 0, 0, 0), 0.4)
    assert again is not None and not again.in_range


def test_intuos_enter_packet_is_not_a_hovering_pen_at_a_stale_position() -> None:
    parser = IntuosPenParser(INTUOS_RANGES)
    enter = bytes.fromhex("02c2802238 0a9a910000".replace(" ", ""))
    assert parser.decode(enter, 0.0) is None  # no position yet: nothing to show
    high = parser.decode(bytes([2, 0x20, 0, 0, 0, 0, 0, 0, 0, 0]), 0.05)
    assert high is not None and not high.in_range
    moved = parser.decode(intuos(0xE0, 1001, 2001, 0), 0.1)
    assert moved is not None and moved.in_range and (moved.x, moved.y) == (1001, 2001)
    high = parser.decode(bytes([2, 0x20, 0, 0, 0, 0, 0, 0, 0, 0]), 0.15)
    assert high is not None and high.in_range and (high.x, high.y) == (1001, 2001)


@pytest.mark.parametrize(
    "name",
    [
        "Wacom_Bamboo_Pen_056a_00D4.hid",
        "Wacom_Intuos_S_056a_030E.hid",
        "Wacom_Intuos_Pro_S_056a_0314.hid",
    ],
)
def test_recorded_hover_never_starts_at_a_position_not_reported(
    device_data: Path, name: str
) -> None:
    """Each time the pen comes into range its first frames are where it is.

    Before, every recording began with a pen hovering at (0, 0), and the
    kiosk's cursor would have jumped to the corner.
    """
    recording = read_hid_recording(device_data / "hid" / name)
    ranges = recording.ranges
    diagonal = math.hypot(ranges.x_max, ranges.y_max)
    runs = [
        list(group)
        for in_range, group in itertools.groupby(recording.frames, key=lambda f: f.in_range)
        if in_range
    ]
    assert len(runs) >= 4
    for run in runs:
        assert (run[0].x, run[0].y) != (0, 0)
        moved = [f for f in run if (f.x, f.y) != (run[0].x, run[0].y)]
        if moved:
            first_move = moved[0]
            assert math.hypot(first_move.x - run[0].x, first_move.y - run[0].y) < 0.05 * diagonal
