"""Tests for the Protocol IV stream decoder and its ASCII reply parsers."""

from __future__ import annotations

import contextlib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.sample import BUTTON_BARREL
from drivers.serial.protocol4 import (
    Protocol4Decoder,
    encode_packet,
    parse_config_reply,
    parse_coordinates_reply,
    parse_model_reply,
)

states = st.fixed_dictionaries(
    {
        "x": st.integers(0, 0xFFFF),
        "y": st.integers(0, 0xFFFF),
        "pressure": st.integers(0, 255),
        "tip": st.booleans(),
        "side": st.booleans(),
        "tilt": st.one_of(st.none(), st.tuples(st.integers(-64, 63), st.integers(-64, 63))),
    }
)


def encode(state: dict[str, object]) -> bytes:
    return encode_packet(
        int(state["x"]),  # type: ignore[call-overload]
        int(state["y"]),  # type: ignore[call-overload]
        int(state["pressure"]),  # type: ignore[call-overload]
        tip=bool(state["tip"]),
        side=bool(state["side"]),
        tilt=state["tilt"],  # type: ignore[arg-type]
    )


def test_known_packet() -> None:
    # x = 0x4000 + 0x81 = 16513, y = 300, stylus in proximity, tip, pressure 200.
    packet = bytes((0x80 | 0x40 | 0x20 | 0x08 | 0x01, 0x01, 0x01, 0x08 | 0x00, 0x02, 0x2C, 0x24))
    (frame,) = Protocol4Decoder().feed(packet, 2.0)
    assert (frame.x, frame.y) == (16513, 300)
    # b6 = 0x24: sign clear -> +0x80, P7..P1 = 0x24 -> 0x48; P0 = 0 -> 200.
    assert frame.pressure == 200
    assert frame.tip_down and frame.in_range and frame.tilt_x is None


@settings(max_examples=200, deadline=None)
@given(states)
def test_encoded_packets_round_trip(state: dict[str, object]) -> None:
    packet = encode(state)
    tilt = state["tilt"]
    assert len(packet) == (9 if tilt else 7)
    assert packet[0] & 0x80 and not any(byte & 0x80 for byte in packet[1:])
    (frame,) = Protocol4Decoder(tilt=tilt is not None).feed(packet, 0.0)
    assert (frame.x, frame.y, frame.pressure) == (state["x"], state["y"], state["pressure"])
    assert frame.tip_down == state["tip"]
    assert frame.buttons == (BUTTON_BARREL if state["side"] else 0)
    if tilt is not None:
        assert (frame.tilt_x, frame.tilt_y) == tilt


def test_eraser_end_is_recognised_on_entering_range() -> None:
    decoder = Protocol4Decoder()
    frames = decoder.feed(encode_packet(5, 5, 10, tip=True, side_2=True), 0.0)
    assert frames[0].eraser and frames[0].buttons == 0
    decoder.feed(encode_packet(5, 5, 0, tip=False, in_range=False), 0.0)
    (pen,) = decoder.feed(encode_packet(5, 5, 10, tip=True), 0.0)
    assert not pen.eraser


def test_ascii_replies_between_packets_are_skipped() -> None:
    stream = (
        b"~#KT-0405-R00 V1.3-2\r"
        + encode_packet(10, 20, 30, tip=True)
        + b"~C20320,15240\r"
        + encode_packet(11, 21, 31, tip=True)
    )
    frames = Protocol4Decoder().feed(stream, 0.0)
    assert [(frame.x, frame.y, frame.pressure) for frame in frames] == [(10, 20, 30), (11, 21, 31)]


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=200), st.lists(states, min_size=1, max_size=5), st.integers(1, 16))
def test_fuzz_garbage_then_valid_packets_resynchronise(
    garbage: bytes, packets: list[dict[str, object]], chunk: int
) -> None:
    tilt = packets[0]["tilt"] is not None
    for state in packets:
        state["tilt"] = (1, -1) if tilt else None
    decoder = Protocol4Decoder(tilt=tilt)
    for start in range(0, len(garbage), chunk):
        decoder.feed(garbage[start : start + chunk], 0.0)
    stream = b"".join(encode(state) for state in packets)
    frames = []
    for start in range(0, len(stream), chunk):
        frames += decoder.feed(stream[start : start + chunk], 1.0)
    assert [(frame.x, frame.y, frame.pressure) for frame in frames] == [
        (state["x"], state["y"], state["pressure"]) for state in packets
    ]


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=400), st.booleans())
def test_fuzz_arbitrary_bytes_never_raise(data: bytes, tilt: bool) -> None:
    for frame in Protocol4Decoder(tilt=tilt).feed(data, 0.0):
        assert 0 <= frame.x <= 0xFFFF and 0 <= frame.pressure <= 255


def test_reply_parsers() -> None:
    assert parse_model_reply(b"~#KT-0405-R00 V1.3-2\r") == ("KT-0405-R00", 1.3)
    assert parse_model_reply("~#UD-1212-R00 V2.0") == ("UD-1212-R00", 2.0)
    assert parse_model_reply("~#SOMETHING") == ("SOMETHING", None)
    assert parse_coordinates_reply(b"~C20320,15240\r") == (20320, 15240)
    assert parse_config_reply(b"~RE202C900,002,02,1270,1270\r") == (1270, 1270)
    for parser, reply in (
        (parse_model_reply, b"~#\r"),
        (parse_coordinates_reply, b"~C12\r"),
        (parse_coordinates_reply, b"garbage"),
        (parse_config_reply, b"~R1,2,3"),
        (parse_config_reply, b"~RX,1,2,a,b"),
    ):
        with pytest.raises(ValueError):
            parser(reply)  # type: ignore[operator]


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=60))
def test_fuzz_reply_parsers_raise_only_value_error(reply: bytes) -> None:
    for parser in (parse_model_reply, parse_coordinates_reply, parse_config_reply):
        with contextlib.suppress(ValueError):
            parser(reply)  # type: ignore[operator]
