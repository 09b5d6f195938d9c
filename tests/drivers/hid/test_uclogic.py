"""UC-Logic v1/v2 formats. No UC-Logic hid-recorder file exists here: these
reports are synthesised from the documented layout (see drivers/hid/uclogic.py)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.hid.uclogic import (
    UCLogicV1Parser,
    UCLogicV2Parser,
    ranges_from_v1_parameters,
    ranges_from_v2_parameters,
)
from drivers.raw import AxisRanges

RANGES = AxisRanges(0, 50800, 0, 31750, 8191)


def v2_report(status: int, x: int, y: int, pressure: int, tilt_x: int, tilt_y: int) -> bytes:
    return bytes(
        [
            0x08,
            status,
            x & 0xFF,
            x >> 8 & 0xFF,
            y & 0xFF,
            y >> 8 & 0xFF,
            pressure & 0xFF,
            pressure >> 8,
            x >> 16,
            y >> 16,
            tilt_x & 0xFF,
            tilt_y & 0xFF,
        ]
    )


@settings(max_examples=100, deadline=None)
@given(
    x=st.integers(0, (1 << 24) - 1),
    y=st.integers(0, (1 << 24) - 1),
    pressure=st.integers(0, 65535),
    tilt=st.tuples(st.integers(-60, 60), st.integers(-60, 60)),
    status=st.integers(0, 7),
)
def test_v2_fields_round_trip(
    x: int, y: int, pressure: int, tilt: tuple[int, int], status: int
) -> None:
    frame = UCLogicV2Parser(RANGES).decode(v2_report(0x80 | status, x, y, pressure, *tilt), 3.0)
    assert frame is not None
    assert (frame.x, frame.y, frame.pressure) == (x, y, pressure)
    assert frame.tip_down == bool(status & 1) and frame.buttons == status >> 1
    assert (frame.tilt_x, frame.tilt_y) == (float(tilt[0]), float(-tilt[1]))


def test_v1_in_range_bit_is_inverted() -> None:
    parser = UCLogicV1Parser(RANGES)
    touching = parser.decode(bytes([0x07, 0x81, 0x10, 0x27, 0x20, 0x4E, 0x00, 0x02]), 0.0)
    assert touching is not None and touching.in_range and touching.tip_down
    assert (touching.x, touching.y, touching.pressure) == (10000, 20000, 512)
    away = parser.decode(bytes([0x07, 0xC1, 0, 0, 0, 0, 0, 0]), 0.1)
    assert away is not None and not away.in_range and not away.tip_down


def test_parameters_give_ranges() -> None:
    v2 = bytes([0x14, 0x03]) + (50800).to_bytes(3, "little") + (31750).to_bytes(3, "little")
    v2 += (8191).to_bytes(2, "little") + (5080).to_bytes(2, "little")
    ranges = ranges_from_v2_parameters(v2)
    assert (ranges.x_max, ranges.y_max, ranges.pressure_max) == (50800, 31750, 8191)
    assert ranges.width_mm == pytest.approx(254.0)
    v1 = bytes([0x12, 0x03]) + (40000).to_bytes(2, "little") + (25000).to_bytes(2, "little")
    v1 += b"\x00\x00" + (2047).to_bytes(2, "little") + (4000).to_bytes(2, "little")
    ranges = ranges_from_v1_parameters(v1)
    assert (ranges.x_max, ranges.y_max, ranges.pressure_max) == (40000, 25000, 2047)
    assert ranges.height_mm == pytest.approx(158.75)
    with pytest.raises(ValueError, match="12 bytes"):
        ranges_from_v2_parameters(b"\x01\x02")


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=14), max_size=10))
def test_garbage_never_raises_and_decoding_resumes(garbage: list[bytes]) -> None:
    v1, v2 = UCLogicV1Parser(RANGES), UCLogicV2Parser(RANGES)
    for report in garbage:
        v1.decode(report, 0.0)
        v2.decode(report, 0.0)
    frame = v2.decode(v2_report(0x81, 70000, 1234, 4000, 5, -5), 1.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (70000, 1234, 4000)
    frame = v1.decode(bytes([0x07, 0x81, 0x10, 0x27, 0x20, 0x4E, 0x00, 0x02]), 1.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (10000, 20000, 512)
    assert frame.tip_down and frame.in_range


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=40))
def test_fuzz_parameter_blocks_give_ranges_or_value_error(block: bytes) -> None:
    for parse in (ranges_from_v1_parameters, ranges_from_v2_parameters):
        try:
            ranges = parse(block)
        except ValueError:
            continue
        assert ranges.x_max > ranges.x_min and ranges.y_max > ranges.y_min
        assert ranges.pressure_max >= 1
