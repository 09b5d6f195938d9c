"""Wacom Protocol IV serial stream decoder (UD, PenPartner, ArtPad, early Cintiq/PL tablets).

Wire format (from xf86-input-wacom's ``wcmSerial.c`` / ``wcmSerial.h``;
re-expressed, not copied). At 9600 baud the tablet sends 7-byte packets, 9
in tilt mode (``FM1``). The first byte has the sync bit ``0x80``; the others
have it clear, so a reader finds the next packet after garbage::

    b0  1 prox ptr 0 btn 0 X15 X14   prox = 0x40 tool in proximity,
                                     ptr = 0x20 stylus (clear for a puck)
    b1  0 X13..X7                    x = (b0 & 3) << 14 | b1 << 7 | b2
    b2  0 X6..X0
    b3  0 B3 B2 B1 B0 P0 Y15 Y14     buttons = (b3 & 0x78) >> 3: for a
    b4  0 Y13..Y7                    stylus bit 0 tip, bit 1 side switch,
    b5  0 Y6..Y0                     bit 2 second switch or eraser
    b6  0 S P7..P1                   y = (b3 & 3) << 14 | b4 << 7 | b5
    b7  0 S Xt5..Xt0   (tilt mode)   tilt = magnitude, minus 64 if S set
    b8  0 S Yt5..Yt0   (tilt mode)

Pressure (the 8-bit form the X driver uses for 256-level tablets):
``(b6 & 0x3f) << 1 | (b3 & 0x04) >> 2``, plus 0x80 when the sign bit S of
``b6`` is *clear*, giving 0..255. A stylus that enters proximity with
button bit 2 set is the eraser end.

Set-up is ASCII, each command ending in ``\\r``: reset ``\\r#``, model query
``~#`` (reply ``~#<model> V<rom>\\r``, e.g. ``~#KT-0405-R00 V1.3-2``), max
coordinates ``~C`` (reply ``~C<max x>,<max y>\\r``), configuration ``~R``
(reply ``~R<header>,<a>,<b>,<res x>,<res y>\\r`` in lines per inch), start
``ST``, stop ``\\nSP``, tilt mode ``FM1``. The reply parsers are here too.

This module is pure: no port, no clock (the caller passes the read time).
"""

from __future__ import annotations

import re

from drivers.raw import RawPenFrame
from drivers.sample import BUTTON_BARREL, BUTTON_BARREL_2

__all__ = [
    "BAUD_RATE",
    "COMMAND_CONFIG",
    "COMMAND_COORDINATES",
    "COMMAND_MODEL",
    "COMMAND_RESET",
    "COMMAND_START",
    "COMMAND_STOP",
    "COMMAND_TILT_MODE",
    "DEFAULT_LINES_PER_INCH",
    "PRESSURE_MAX",
    "Protocol4Decoder",
    "encode_packet",
    "parse_config_reply",
    "parse_coordinates_reply",
    "parse_model_reply",
]

BAUD_RATE = 9600
COMMAND_RESET = b"\r#"
COMMAND_MODEL = b"~#\r"
COMMAND_COORDINATES = b"~C\r"
COMMAND_CONFIG = b"~R\r"
COMMAND_START = b"ST\r"
COMMAND_STOP = b"\nSP\r"
COMMAND_TILT_MODE = b"FM1\r"
#: The X driver's default when a tablet does not say its resolution.
DEFAULT_LINES_PER_INCH = 1270
PRESSURE_MAX = 255

_PROXIMITY = 0x40
_STYLUS = 0x20
_PACKET_7 = re.compile(rb"[\x80-\xff][\x00-\x7f]{6}")
_PACKET_9 = re.compile(rb"[\x80-\xff][\x00-\x7f]{8}")
_HEADER = re.compile(rb"[\x80-\xff]")


class Protocol4Decoder:
    """Incremental Protocol IV decoder: :meth:`feed` bytes as they arrive, get frames back.

    ``tilt`` selects 9-byte packets. Bytes before a sync byte and packets cut
    short by a new sync byte are dropped (``garbage`` counts them); ASCII
    replies to set-up commands never have the sync bit, so they are dropped
    too. A puck (cursor) is reported like a stylus whose first button is the
    tip.
    """

    __slots__ = ("_buffer", "_eraser", "_in_range", "_pattern", "garbage", "length", "tilt")

    def __init__(self, tilt: bool = False) -> None:
        self.tilt = tilt
        self.length = 9 if tilt else 7
        self._pattern = _PACKET_9 if tilt else _PACKET_7
        self._buffer = b""
        self._in_range = False
        self._eraser = False
        self.garbage = 0

    def reset(self) -> None:
        self._buffer = b""
        self._in_range = False
        self._eraser = False

    def feed(self, data: bytes, time: float) -> list[RawPenFrame]:
        """Decode every complete packet in what has arrived; all get ``time``."""
        buffer = self._buffer + data if self._buffer else bytes(data)
        frames: list[RawPenFrame] = []
        position = 0
        for match in self._pattern.finditer(buffer):
            self.garbage += match.start() - position
            position = match.end()
            frames.append(self._frame(match.group(), time))
        tail = buffer[position:]
        header = None
        for found in _HEADER.finditer(tail):
            header = found.start()
        if header is not None and len(tail) - header < self.length:
            self.garbage += header
            self._buffer = tail[header:]
        else:
            self.garbage += len(tail)
            self._buffer = b""
        return frames

    def _frame(self, packet: bytes, time: float) -> RawPenFrame:
        b0, b3, b6 = packet[0], packet[3], packet[6]
        in_range = bool(b0 & _PROXIMITY)
        x = (b0 & 0x03) << 14 | packet[1] << 7 | packet[2]
        y = (b3 & 0x03) << 14 | packet[4] << 7 | packet[5]
        switches = (b3 & 0x78) >> 3
        pressure = (b6 & 0x3F) << 1 | (b3 & 0x04) >> 2 | (0 if b6 & 0x40 else 0x80)
        stylus = bool(b0 & _STYLUS)
        if in_range and not self._in_range:
            self._eraser = stylus and bool(switches & 0x04)
        self._in_range = in_range
        eraser = self._eraser and in_range
        if not in_range:
            self._eraser = False
        buttons = 0
        if switches & 0x02:
            buttons |= BUTTON_BARREL
        if switches & 0x04 and not eraser:
            buttons |= BUTTON_BARREL_2
        tilt_x = tilt_y = None
        if self.tilt and stylus:
            tilt_x = float((packet[7] & 0x3F) - (64 if packet[7] & 0x40 else 0))
            tilt_y = float((packet[8] & 0x3F) - (64 if packet[8] & 0x40 else 0))
        return RawPenFrame(
            time=time,
            x=x,
            y=y,
            pressure=pressure if in_range else 0,
            tip_down=in_range and bool(switches & 0x01),
            in_range=in_range,
            tilt_x=tilt_x,
            tilt_y=tilt_y,
            buttons=buttons if in_range else 0,
            eraser=eraser,
        )


def encode_packet(
    x: int,
    y: int,
    pressure: int,
    *,
    tip: bool,
    in_range: bool = True,
    side: bool = False,
    side_2: bool = False,
    stylus: bool = True,
    tilt: tuple[int, int] | None = None,
) -> bytes:
    """The bytes a Protocol IV tablet sends for this pen state (for fake devices and tests).

    ``pressure`` is 0..255; ``tilt`` (-64..63 each) makes a 9-byte packet.
    """
    x &= 0xFFFF
    y &= 0xFFFF
    pressure = min(255, max(0, pressure))
    switches = (1 if tip else 0) | (2 if side else 0) | (4 if side_2 else 0)
    b0 = 0x80 | (_PROXIMITY if in_range else 0) | (_STYLUS if stylus else 0) | (x >> 14)
    b0 |= 0x08 if switches else 0
    b3 = switches << 3 | (pressure & 0x01) << 2 | (y >> 14)
    b6 = (pressure >> 1) & 0x3F | (0 if pressure & 0x80 else 0x40)
    packet = bytearray((b0, (x >> 7) & 0x7F, x & 0x7F, b3, (y >> 7) & 0x7F, y & 0x7F, b6))
    if tilt is not None:
        for value in tilt:
            value = min(63, max(-64, value))
            packet.append((value + 64) & 0x3F | 0x40 if value < 0 else value & 0x3F)
    return bytes(packet)


def _reply_body(reply: bytes | str, command: str) -> str:
    text = reply.decode("ascii", "replace") if isinstance(reply, bytes) else reply
    start = text.find(command)
    if start < 0:
        raise ValueError(f"not a {command} reply: {text!r}")
    return text[start + len(command) :].strip("\r\n\x00 ")


def parse_model_reply(reply: bytes | str) -> tuple[str, float | None]:
    """``~#KT-0405-R00 V1.3-2`` → ``("KT-0405-R00", 1.3)``; the ROM version may be missing."""
    body = _reply_body(reply, "~#")
    if not body:
        raise ValueError("empty model reply")
    version = None
    match = re.search(r"\s*V(\d+(?:\.\d+)?)[^V]*$", body)
    if match is not None:
        version = float(match.group(1))
        body = body[: match.start()]
    return body.strip(), version


def parse_coordinates_reply(reply: bytes | str) -> tuple[int, int]:
    """``~C20320,15240`` → ``(20320, 15240)``."""
    body = _reply_body(reply, "~C")
    match = re.fullmatch(r"\s*(\d+)\s*,\s*(\d+).*", body)
    if match is None:
        raise ValueError(f"cannot read max coordinates from {body!r}")
    return int(match.group(1)), int(match.group(2))


def parse_config_reply(reply: bytes | str) -> tuple[int, int]:
    """``~R<header>,a,b,res x,res y`` → resolution ``(x, y)`` in lines per inch."""
    body = _reply_body(reply, "~R")
    fields = body.split(",")
    if len(fields) < 5:
        raise ValueError(f"cannot read the resolution from {body!r}")
    try:
        resolution = int(fields[3]), int(fields[4])
    except ValueError as error:
        raise ValueError(f"cannot read the resolution from {body!r}") from error
    if resolution[0] <= 0 or resolution[1] <= 0:
        raise ValueError(f"resolution must be positive: {body!r}")
    return resolution
