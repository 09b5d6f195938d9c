"""Tests for the ISDV4 stream decoder: known packets, query replies, fuzzing and resync."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.sample import BUTTON_BARREL, BUTTON_BARREL_2
from drivers.serial.isdv4 import (
    Isdv4Decoder,
    Isdv4Query,
    encode_pen_packet,
    encode_query_reply,
)

QUERY = Isdv4Query(
    x_max=26202, y_max=16325, pressure_max=255, tilt_x_max=0, tilt_y_max=0, version=0x1234
)

pen_states = st.fixed_dictionaries(
    {
        "x": st.integers(0, 0xFFFF),
        "y": st.integers(0, 0xFFFF),
        "pressure": st.integers(0, 1023),
        "tip": st.booleans(),
        "side": st.booleans(),
    }
)


def test_known_pen_packet_decodes_bit_for_bit() -> None:
    # x = 0x1235 = 4661, y = 0x0ABC = 2748, pressure = 0x155 = 341.
    packet = bytes((0xA1, 0x09, 0x0D, 0x05, 0x2F, 0x55, 0x22))
    # d6: X1X0 = 01 -> 0x20, Y1Y0 = 00, P9..P7 = 010 -> 0x02.
    packet += b"\x00\x00"
    frames = Isdv4Decoder().feed(packet, 1.0)
    assert len(frames) == 1
    frame = frames[0]
    assert (frame.x, frame.y, frame.pressure) == (4661, 2748, 341)
    assert frame.tip_down and frame.in_range and not frame.eraser
    assert frame.time == 1.0 and frame.tilt_x is None


@settings(max_examples=200, deadline=None)
@given(pen_states)
def test_encoded_packets_round_trip(state: dict[str, int]) -> None:
    packet = encode_pen_packet(
        state["x"], state["y"], state["pressure"], tip=bool(state["tip"]), side=bool(state["side"])
    )
    assert len(packet) == 9
    assert packet[0] & 0x80 and not any(byte & 0x80 for byte in packet[1:])
    (frame,) = Isdv4Decoder().feed(packet, 0.0)
    assert (frame.x, frame.y, frame.pressure) == (state["x"], state["y"], state["pressure"])
    assert frame.tip_down == bool(state["tip"])
    assert frame.buttons == (BUTTON_BARREL if state["side"] else 0)


def test_query_reply_sets_ranges_and_tilt() -> None:
    tilted = Isdv4Query(
        x_max=27648, y_max=20736, pressure_max=1023, tilt_x_max=127, tilt_y_max=100, version=21
    )
    decoder = Isdv4Decoder()
    assert decoder.feed(encode_query_reply(tilted), 0.0) == []
    assert decoder.query == tilted
    ranges = tilted.ranges()
    assert (ranges.x_max, ranges.y_max, ranges.pressure_max) == (27648, 20736, 1023)
    assert ranges.width_mm == 276.48
    (frame,) = decoder.feed(encode_pen_packet(10, 20, 5, tip=True, tilt_x=127, tilt_y=0), 0.0)
    assert frame.tilt_x == 127 - 63.5 and frame.tilt_y == -50.0


def test_eraser_when_entering_range_with_f2_and_side_switch_otherwise() -> None:
    decoder = Isdv4Decoder(QUERY)
    eraser = decoder.feed(encode_pen_packet(1, 1, 0, tip=False, side_2=True), 0.0)[0]
    assert eraser.eraser and eraser.buttons == 0
    still = decoder.feed(encode_pen_packet(1, 1, 9, tip=True, side_2=True), 0.0)[0]
    assert still.eraser
    # f2 released: it was the pen all along with a second switch... the kernel switches to pen.
    pen = decoder.feed(encode_pen_packet(1, 1, 0, tip=False), 0.0)[0]
    assert not pen.eraser
    pressed = decoder.feed(encode_pen_packet(1, 1, 0, tip=False, side_2=True), 0.0)[0]
    assert not pressed.eraser and pressed.buttons == BUTTON_BARREL_2
    away = decoder.feed(encode_pen_packet(1, 1, 0, tip=False, in_range=False), 0.0)[0]
    assert not away.in_range and not away.tip_down and away.buttons == 0


def test_packets_split_across_reads_are_reassembled() -> None:
    stream = b"".join(encode_pen_packet(i * 10, i * 20, i, tip=True) for i in range(50))
    decoder = Isdv4Decoder()
    frames = []
    for start in range(0, len(stream), 4):
        frames += decoder.feed(stream[start : start + 4], float(start))
    assert [frame.x for frame in frames] == [i * 10 for i in range(50)]
    assert decoder.garbage == 0


def test_truncated_packet_is_dropped_and_the_next_one_decodes() -> None:
    good = encode_pen_packet(300, 400, 50, tip=True)
    stream = good[:5] + good + b"\x12\x7f" + good
    frames = Isdv4Decoder().feed(stream, 0.0)
    assert [(frame.x, frame.y) for frame in frames] == [(300, 400), (300, 400)]


def test_touch_packets_are_skipped() -> None:
    touch = bytes((0x91, 1, 2, 3, 4))
    frames = Isdv4Decoder().feed(touch + encode_pen_packet(7, 8, 9, tip=True) + touch, 0.0)
    assert [(frame.x, frame.y, frame.pressure) for frame in frames] == [(7, 8, 9)]


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=200), st.lists(pen_states, min_size=1, max_size=5), st.integers(1, 16))
def test_fuzz_garbage_then_valid_packets_resynchronise(
    garbage: bytes, states: list[dict[str, int]], chunk: int
) -> None:
    decoder = Isdv4Decoder()
    # Arbitrary bytes never raise.
    for start in range(0, len(garbage), chunk):
        decoder.feed(garbage[start : start + chunk], 0.0)
    # The first valid header cuts off whatever partial packet the garbage
    # left: that is how a real line recovers (the X driver does the same).
    valid = [
        encode_pen_packet(s["x"], s["y"], s["pressure"], tip=bool(s["tip"]), side=bool(s["side"]))
        for s in states
    ]
    frames = []
    stream = b"".join(valid)
    for start in range(0, len(stream), chunk):
        frames += decoder.feed(stream[start : start + chunk], 1.0)
    decoded = [(frame.x, frame.y, frame.pressure) for frame in frames]
    assert decoded == [(s["x"], s["y"], s["pressure"]) for s in states]


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=400))
def test_fuzz_arbitrary_bytes_give_frames_in_range(data: bytes) -> None:
    for frame in Isdv4Decoder().feed(data, 0.0):
        assert 0 <= frame.x <= 0xFFFF and 0 <= frame.y <= 0xFFFF
        assert 0 <= frame.pressure <= 1023
        assert not frame.tip_down or frame.in_range
