"""Graphire / WACOM_MO, Bluetooth Graphire, DTU, DTUS, PL, PTU and PenPartner formats.

Reports are built from the wire formats in drivers/hid/wacom_early.py (the
kernel's wacom_wac.c layouts) with known values, then decoded; garbage is
fuzzed. The HID device database's recordings of these tablets (Graphire3,
Bamboo Fun, Bamboo MTE-450, Bluetooth Graphire, DTU-2231, DTU-1031) decode to
their strokes through the same parsers (see the issue's notes); they are not
kept in this repository.
"""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.hid.parsers import PARSERS, build_parser
from drivers.hid.wacom_early import (
    DTUParser,
    DTUSParser,
    GraphireBluetoothParser,
    GraphireParser,
    PenPartnerParser,
    PLParser,
    PTUParser,
)
from drivers.raw import AxisRanges

RANGES = AxisRanges(0, 16704, 0, 12064, 511)


def le16(value: int) -> list[int]:
    return [value & 0xFF, value >> 8 & 0xFF]


def graphire(status: int, x: int, y: int, pressure: int, report_id: int = 2) -> bytes:
    return bytes([report_id, status, *le16(x), *le16(y), pressure & 0xFF, pressure >> 8 & 3])


@settings(max_examples=100, deadline=None)
@given(
    st.integers(0, 0xFFFF),
    st.integers(0, 0xFFFF),
    st.integers(0, 1023),
    st.booleans(),
    st.integers(0, 3),
    st.booleans(),
)
def test_graphire_fields_round_trip(
    x: int, y: int, pressure: int, tip: bool, buttons: int, eraser: bool
) -> None:
    parser = GraphireParser(RANGES)
    status = 0x80 | (0x20 if eraser else 0) | (buttons << 1) | (1 if tip else 0)
    frame = parser.decode(graphire(status, x, y, pressure), 1.0)
    assert frame is not None and frame.in_range
    assert (frame.x, frame.y, frame.pressure) == (x, y, pressure)
    assert (frame.tip_down, frame.buttons, frame.eraser) == (tip, buttons, eraser)


def test_graphire_pen_leaves_once_and_a_puck_is_not_the_pen() -> None:
    parser = GraphireParser(RANGES)
    assert parser.decode(graphire(0x00, 0, 0, 0), 0.0) is None  # nothing was in range
    assert parser.decode(graphire(0x81, 100, 200, 300), 0.1) is not None
    left = parser.decode(graphire(0x00, 0, 0, 0), 0.2)
    assert left is not None and not left.in_range and (left.x, left.y) == (100, 200)
    assert parser.decode(graphire(0x00, 0, 0, 0), 0.3) is None
    assert parser.decode(graphire(0xC1, 100, 200, 0), 0.4) is None  # mouse with wheel
    assert parser.decode(graphire(0xE1, 100, 200, 0), 0.5) is None  # mouse
    # WACOM_MO reports are 9 bytes (the last is the pad's wheel): the same pen bytes.
    frame = parser.decode(graphire(0x81, 5, 6, 7) + b"\x40", 0.6)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (5, 6, 7)


def test_bluetooth_graphire_takes_pressure_bit_8_from_the_status() -> None:
    parser = GraphireBluetoothParser(RANGES)
    assert parser.decode(graphire(0x81, 1, 2, 3), 0.0) is None  # id 2 is not its pen report
    report = bytearray(graphire(0x81 | 0x08, 1000, 2000, 0x45, report_id=3)) + b"\x00"
    report[7] = 0x03  # the battery and pad bits, not pressure, on Bluetooth
    frame = parser.decode(bytes(report), 0.0)
    assert frame is not None and frame.pressure == 0x145 and frame.tip_down


def test_dtu_fields_and_eraser_chosen_on_entering() -> None:
    parser = DTUParser(RANGES)
    report = bytes([2, 0x20 | 0x01, *le16(47000), *le16(27000), 0x34, 0x01])
    frame = parser.decode(report, 0.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (47000, 27000, 0x134)
    assert frame.tip_down and not frame.eraser
    assert parser.decode(bytes([2, 0, 0, 0, 0, 0, 0, 0]), 0.1) is not None  # left
    rubber = parser.decode(bytes([2, 0x20 | 0x08, 1, 0, 1, 0, 0, 0]), 0.2)
    assert rubber is not None and rubber.eraser and not rubber.tip_down


def dtus(status: int, x: int, y: int, pressure: int) -> bytes:
    return bytes(
        [0x11, status | pressure >> 8 & 3, pressure & 0xFF, x >> 8, x & 0xFF, y >> 8, y & 0xFF]
        + [0] * 4
    )


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 0xFFFF), st.integers(0, 0xFFFF), st.integers(0, 1023), st.booleans())
def test_dtus_fields_round_trip(x: int, y: int, pressure: int, eraser: bool) -> None:
    parser = DTUSParser(RANGES)
    frame = parser.decode(dtus(0x80 | (0x08 if eraser else 0x10), x, y, pressure), 0.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (x, y, pressure)
    assert frame.tip_down == (pressure > 10) and frame.eraser == eraser
    assert parser.decode(bytes([0x15, 0x01] + [0] * 9), 0.1) is None  # the pad's buttons


def test_pl_pressure_is_centred_and_positions_are_seven_bit_groups() -> None:
    ranges = AxisRanges(0, 10240, 0, 7680, 511)
    parser = PLParser(ranges)
    x, y = 0x2ABC, 0x1234
    report = bytes(
        [2, 0x40 | x >> 14, x >> 7 & 0x7F, x & 0x7F, 0x08 | y >> 14, y >> 7 & 0x7F, y & 0x7F, 0]
    )
    frame = parser.decode(report, 0.0)
    assert frame is not None and (frame.x, frame.y) == (x, y) and frame.tip_down
    assert frame.pressure == 256  # signed 0 -> half of 512 levels


def test_ptu_and_penpartner() -> None:
    ptu = PTUParser(RANGES).decode(bytes([2, 0x21, *le16(10), *le16(20), *le16(300)]), 0.0)
    assert ptu is not None and (ptu.x, ptu.y, ptu.pressure, ptu.tip_down) == (10, 20, 300, True)
    partner = PenPartnerParser(AxisRanges(0, 5040, 0, 3780, 255))
    frame = partner.decode(bytes([1, *le16(5000), *le16(3000), 0x80, 0x10]), 0.0)
    assert frame is not None and frame.pressure == 0x10 + 127 and frame.tip_down
    lifted = partner.decode(bytes([1, *le16(5000), *le16(3000), 0x80, 0x81]), 0.1)
    assert lifted is not None and not lifted.tip_down  # -127: no pressure


def test_every_family_is_registered() -> None:
    for name in (
        "wacom-graphire",
        "wacom-graphire-bt",
        "wacom-dtu",
        "wacom-dtus",
        "wacom-pl",
        "wacom-ptu",
        "wacom-penpartner",
    ):
        assert PARSERS[name] is not None
        assert build_parser(name, ranges=RANGES).report_ids


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=14), max_size=12))
def test_garbage_never_raises_and_decoding_resumes(garbage: list[bytes]) -> None:
    parsers = [
        cls(RANGES)
        for cls in (
            GraphireParser,
            GraphireBluetoothParser,
            DTUParser,
            DTUSParser,
            PLParser,
            PTUParser,
            PenPartnerParser,
        )
    ]
    for parser in parsers:
        for report in garbage:
            parser.decode(report, 0.0)
    graphire_parser = parsers[0]
    frame = graphire_parser.decode(graphire(0x81, 7, 8, 9), 1.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (7, 8, 9)
