"""The generic digitizer parser against the kernel's own output, synthetic pens, and garbage."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.hid.descriptor import parse_report_descriptor
from drivers.hid.digitizer import DigitizerParser, NoPenFound
from drivers.hidrecorder import parse_hid_recording
from tests.drivers.hid.test_descriptor import PEN

# evdev codes used by the expected-output file.
EV_SYN, EV_KEY, EV_ABS = 0, 1, 3
ABS_X, ABS_Y, ABS_PRESSURE = 0x00, 0x01, 0x18
BTN_0, BTN_TOUCH = 0x100, 0x14A


def kernel_states(path: Path) -> list[tuple[int, int, int, bool]]:
    """(x, y, pressure, touching) after every SYN_REPORT of an evemu file.

    This recording's kernel (3.x) mapped the Eraser usage to BTN_0 and only
    Tip Switch to BTN_TOUCH; kernels since 4.x map both to BTN_TOUCH, as our
    parser does, so the eraser end touching counts as touching here too.
    """
    state = {ABS_X: 0, ABS_Y: 0, ABS_PRESSURE: 0, BTN_TOUCH: 0, BTN_0: 0}
    states = []
    for line in path.read_text().splitlines():
        if not line.startswith("E:"):
            continue
        _, _, kind, code, value, *_ = line.split()
        kind_number, code_number = int(kind, 16), int(code, 16)
        if kind_number in (EV_KEY, EV_ABS) and code_number in state:
            state[code_number] = int(value)
        elif kind_number == EV_SYN and code_number == 0:
            states.append(
                (
                    state[ABS_X],
                    state[ABS_Y],
                    state[ABS_PRESSURE],
                    bool(state[BTN_TOUCH] or state[BTN_0]),
                )
            )
    return states


def deduplicated(states: list[tuple[int, int, int, bool]]) -> list[tuple[int, int, int, bool]]:
    """Consecutive equal states merged: evdev sends nothing for an unchanged report."""
    result: list[tuple[int, int, int, bool]] = []
    for state in states:
        if not result or result[-1] != state:
            result.append(state)
    return result


def strokes(states: list[tuple[int, int, int, bool]]) -> list[list[tuple[int, int, int]]]:
    result: list[list[tuple[int, int, int]]] = []
    down = False
    for x, y, pressure, touching in states:
        if touching:
            if not down:
                result.append([])
            result[-1].append((x, y, pressure))
        down = touching
    return result


def test_n_trig_pen_equals_the_kernel(device_data: Path) -> None:
    with (device_data / "hid" / "n-trig_1b96_1000.hid").open() as handle:
        (interface,) = parse_hid_recording(handle)
    parser = DigitizerParser(parse_report_descriptor(interface.descriptor))
    ours = []
    for timestamp, report in interface.reports:
        frame = parser.decode(report, timestamp)
        if frame is not None:
            ours.append((frame.x, frame.y, frame.pressure, frame.tip_down))
    expected = kernel_states(device_data / "hid" / "n-trig_1b96_1000.expected-pen.ev")
    assert len(ours) > 1000
    assert deduplicated(ours) == deduplicated(expected)
    assert strokes(deduplicated(ours)) == strokes(deduplicated(expected))
    assert len(strokes(deduplicated(ours))) == 8
    assert (parser.ranges.x_max, parser.ranges.y_max, parser.ranges.pressure_max) == (
        9600,
        7200,
        256,
    )
    assert parser.ranges.width_mm == pytest.approx(256.3)


def test_n_trig_touch_first_contact(device_data: Path) -> None:
    with (device_data / "hid" / "n-trig_1b96_1000.hid").open() as handle:
        (interface,) = parse_hid_recording(handle)
    parser = DigitizerParser(parse_report_descriptor(interface.descriptor), include_touch=True)
    touch = [
        frame
        for timestamp, report in interface.reports
        if report[0] == 3 and (frame := parser.decode(report, timestamp)) is not None
    ]
    assert touch and any(frame.tip_down for frame in touch)
    assert all(0 <= f.x <= 9600 and 0 <= f.y <= 7200 and f.pressure == 0 for f in touch)


def pen_report(
    tip: int, barrel: int, in_range: int, x: int, y: int, pressure: int, tilt_x: int, tilt_y: int
) -> bytes:
    bits = tip | barrel << 1 | in_range << 2
    packed = pressure & 0xFFF
    return (
        bytes([7, bits])
        + x.to_bytes(2, "little")
        + y.to_bytes(2, "little")
        + packed.to_bytes(2, "little")
        + tilt_x.to_bytes(1, "little", signed=True)
        + tilt_y.to_bytes(1, "little", signed=True)
    )


def test_synthetic_pen_decodes_every_field() -> None:
    parser = DigitizerParser(parse_report_descriptor(PEN))
    frame = parser.decode(pen_report(1, 1, 1, 12345, 23456, 4000, -45, 30), 1.5)
    assert frame is not None
    assert (frame.x, frame.y, frame.pressure) == (12345, 23456, 4000)
    assert frame.tip_down and frame.in_range and frame.buttons == 1 and not frame.eraser
    assert (frame.tilt_x, frame.tilt_y) == (pytest.approx(-45.0), pytest.approx(30.0))
    assert parser.ranges.width_mm == pytest.approx(1000.0)  # 10000 x 10^-2 cm


def test_out_of_range_values_keep_the_last_valid_one() -> None:
    parser = DigitizerParser(parse_report_descriptor(PEN))
    parser.decode(pen_report(1, 0, 1, 100, 200, 50, 0, 0), 0.0)
    frame = parser.decode(pen_report(1, 0, 1, 0xFFFF, 300, 60, 0, 0), 0.01)  # X beyond 32767
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (100, 300, 60)


def test_a_descriptor_without_a_pen_is_refused() -> None:
    mouse = bytes.fromhex("05 01 09 02 a1 01 09 30 09 31 15 81 25 7f 75 08 95 02 81 06 c0")
    with pytest.raises(NoPenFound):
        DigitizerParser(parse_report_descriptor(mouse))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=16), max_size=8))
def test_garbage_reports_never_raise_and_decoding_resumes(garbage: list[bytes]) -> None:
    parser = DigitizerParser(parse_report_descriptor(PEN))
    for report in garbage:
        frame = parser.decode(report, 0.0)
        assert frame is None or isinstance(frame.x, int)
    frame = parser.decode(pen_report(1, 0, 1, 321, 654, 99, 5, -5), 1.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (321, 654, 99)


# A descriptor's prefix that opens a Pen application with a Stylus collection:
# random items after it often declare X/Y fields in odd places and sizes.
PEN_PREFIX = bytes.fromhex("05 0d 09 02 a1 01 09 20 a1 00")


@settings(max_examples=200, deadline=None)
@given(
    items=st.binary(max_size=80),
    reports=st.lists(st.binary(max_size=40), max_size=6),
    include_touch=st.booleans(),
)
def test_random_descriptors_with_random_reports_never_raise(
    items: bytes, reports: list[bytes], include_touch: bool
) -> None:
    xy = bytes.fromhex("05 01 09 30 09 31 75 10 95 02 81 02")
    try:
        descriptor = parse_report_descriptor(PEN_PREFIX + items + xy)
        parser = DigitizerParser(descriptor, include_touch=include_touch)
    except (ValueError, NoPenFound):
        return
    for report in reports:
        frame = parser.decode(report, 0.0)
        if frame is None:
            continue
        layout = parser.layouts[report[0] if parser.uses_report_ids else 0]
        x_field = layout.fields["x"]
        # A decoded X is inside its declared range, or the last valid one (0 at first).
        if x_field.logical_minimum <= x_field.logical_maximum:
            assert x_field.logical_minimum <= frame.x <= x_field.logical_maximum or frame.x == 0
        assert isinstance(frame.tip_down, bool) and isinstance(frame.in_range, bool)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.binary(min_size=1, max_size=12), max_size=8))
def test_n_trig_parser_survives_garbage_with_its_report_id(
    ntrig_pen_reports: tuple[bytes, list[bytes]], tails: list[bytes]
) -> None:
    descriptor, good = ntrig_pen_reports
    parser = DigitizerParser(parse_report_descriptor(descriptor))
    for tail in tails:
        parser.decode(b"\x01" + tail, 0.0)
    frame = parser.decode(good[5], 1.0)
    assert frame is not None and 0 <= frame.x <= 9600 and 0 <= frame.y <= 7200
