"""Wacom's current pen report (0x10) on its vendor page 0xFF0D, read by mapping the usages.

The descriptor here is written for the test in the shape the kernel's
``wacom_equivalent_usage`` expects (vendor usages whose low 16 bits are the
standard sub-page and usage); no recording of such a tablet is public.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.hid.descriptor import parse_report_descriptor
from drivers.hid.digitizer import DigitizerParser, NoPenFound
from drivers.hid.parsers import build_parser, parser_for_descriptor
from drivers.hid.wacom_generic import equivalent_usage, wacom_generic

DESCRIPTOR = bytes.fromhex(
    "06 0d ff 09 02 a1 01 85 10 09 20 a1 00"  # vendor page: Pen, report 0x10, Stylus
    " 09 42 09 44 09 5a 09 3c 09 45 09 32"  # tip, barrel, 2nd barrel, invert, eraser, in range
    " 15 00 25 01 75 01 95 06 81 02 95 02 81 03"
    " 0a 30 01 27 00 af 00 00 75 18 95 01 81 02"  # 0xFF0D0130: X, 0..44800, 24 bits
    " 0a 31 01 27 a0 73 00 00 75 18 95 01 81 02"  # 0xFF0D0131: Y, 0..29600
    " 09 30 26 ff 1f 75 10 95 01 81 02"  # tip pressure 0..8191
    " c0 c0"
)


def report(bits: int, x: int, y: int, pressure: int) -> bytes:
    return (
        bytes([0x10, bits])
        + x.to_bytes(3, "little")
        + y.to_bytes(3, "little")
        + (pressure.to_bytes(2, "little"))
    )


def test_vendor_usages_map_to_their_standard_equivalents() -> None:
    assert equivalent_usage(0xFF0D0042) == 0x000D0042  # tip switch
    assert equivalent_usage(0xFF0D0130) == 0x00010030  # X
    assert equivalent_usage(0xFF0D0002) == 0x000D0002  # the Pen application
    assert equivalent_usage(0xFF0D0D5B) == 0xFF0D0D5B  # a kept Wacom usage (serial)
    assert equivalent_usage(0x00010030) == 0x00010030


def test_the_generic_parser_alone_finds_no_pen_the_mapped_one_does() -> None:
    with pytest.raises(NoPenFound):
        DigitizerParser(parse_report_descriptor(DESCRIPTOR))
    parser = wacom_generic(DESCRIPTOR)
    assert parser.report_ids == frozenset({0x10})
    assert (parser.ranges.x_max, parser.ranges.y_max, parser.ranges.pressure_max) == (
        44800,
        29600,
        8191,
    )


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 44800), st.integers(0, 29600), st.integers(0, 8191), st.booleans())
def test_report_0x10_fields_round_trip(x: int, y: int, pressure: int, tip: bool) -> None:
    parser = build_parser("wacom-generic", descriptor=DESCRIPTOR)
    frame = parser.decode(report(0x20 | (0x01 if tip else 0), x, y, pressure), 0.0)
    assert frame is not None and frame.in_range
    assert (frame.x, frame.y, frame.pressure, frame.tip_down) == (x, y, pressure, tip)


def test_a_current_intuos_is_read_through_its_profile() -> None:
    parser = parser_for_descriptor(0x056A, 0x0374, DESCRIPTOR)  # Intuos CTL-4100
    assert parser is not None
    frame = parser.decode(report(0x21, 100, 200, 300), 0.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (100, 200, 300)
    eraser = parser.decode(report(0x20 | 0x10 | 0x08 | 0x01, 5, 6, 7), 0.1)
    assert eraser is not None and eraser.eraser


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=16), max_size=12))
def test_garbage_never_raises(garbage: list[bytes]) -> None:
    parser = wacom_generic(DESCRIPTOR)
    for data in garbage:
        parser.decode(data, 0.0)
    frame = parser.decode(report(0x21, 1, 2, 3), 1.0)
    assert frame is not None and (frame.x, frame.y) == (1, 2)
