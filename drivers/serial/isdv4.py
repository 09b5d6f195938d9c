"""Wacom ISDV4 / W8001 (TabletPC) serial stream decoder: bytes in, :class:`RawPenFrame` out.

Wire format (from the Linux kernel's ``drivers/input/touchscreen/wacom_w8001.c``
and xf86-input-wacom's ``wcmISDV4.c`` / ``isdv4.h``; re-expressed, not copied).
Every packet starts with a byte that has the sync bit ``0x80`` set; every
other byte of the packet has it clear, which is what lets a reader find the
next packet after garbage. The first byte says what follows:

* ``0x40`` set (control bit): an 11-byte *query reply*;
* else ``0x10`` set: a touch (finger) packet of 5, 7 or 13 bytes, skipped here;
* else: a 9-byte *pen packet*.

Pen packet (bytes ``d0`` .. ``d8``)::

    d0  1 0 prox 0 . f2 f1 tip     prox = 0x20 in proximity, tip = 0x01,
                                    f1 = 0x02 side switch, f2 = 0x04 second
                                    side switch or eraser
    d1  0 X15..X9                   x = (d1 & 0x7f) << 9 | (d2 & 0x7f) << 2
    d2  0 X8..X2                        | (d6 & 0x60) >> 5
    d3  0 Y15..Y9                   y = (d3 & 0x7f) << 9 | (d4 & 0x7f) << 2
    d4  0 Y8..Y2                        | (d6 & 0x18) >> 3
    d5  0 P6..P0                    pressure = (d5 & 0x7f) | (d6 & 0x07) << 7
    d6  0 X1 X0 Y1 Y0 P9 P8 P7
    d7  0 tilt X (0..127)           tilt, centred on half its maximum
    d8  0 tilt Y (0..127)

Query reply: the same bit layout carries the *maxima* (x, y, pressure),
``d7``/``d8`` the tilt maxima (Y then X: the X driver reads them that way
round, the kernel the other way; both are 0 on tablets without tilt) and
``version = d9 << 7 | d10``; ``d0 & 0x3f`` is the data id.

Commands (one ASCII byte each): ``'0'`` stop sampling, ``'*'`` query,
``'1'`` start sampling (``'%'`` touch query, unused). The pen resolution is
100 points per millimetre (kernel ``W8001_PEN_RESOLUTION``). The line runs at
38400 baud, or 19200 on older (id 0x90) panels.

The f2 bit means "eraser" when the pen *enters* proximity with it set and
"second side switch" when it is pressed while the pen is already in range,
as the kernel decides.

This module is pure: no port, no clock (the caller passes the read time).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from drivers.raw import AxisRanges, RawPenFrame
from drivers.sample import BUTTON_BARREL, BUTTON_BARREL_2

__all__ = [
    "BAUD_RATES",
    "COMMAND_QUERY",
    "COMMAND_START",
    "COMMAND_STOP",
    "CONTROL_LENGTH",
    "PEN_LENGTH",
    "PEN_RESOLUTION_PER_MM",
    "Isdv4Decoder",
    "Isdv4Query",
    "encode_pen_packet",
    "encode_query_reply",
]

COMMAND_STOP = b"0"
COMMAND_START = b"1"
COMMAND_QUERY = b"*"
#: Baud rates to try, most common first.
BAUD_RATES: tuple[int, ...] = (38400, 19200)
PEN_LENGTH = 9
CONTROL_LENGTH = 11
PEN_RESOLUTION_PER_MM = 100.0

_SYNC = 0x80
_CONTROL = 0x40
_TOUCH = 0x10
_PROXIMITY = 0x20
_TIP = 0x01
_SIDE = 0x02
_SIDE_2 = 0x04

# A pen packet: a header with sync set, control and touch clear, then 8 bytes
# without sync; a control packet: a header with sync and control set, then 10.
# Matching them with one compiled pattern keeps the byte scanning in C.
_PACKET = re.compile(rb"[\x80-\x8f\xa0-\xaf][\x00-\x7f]{8}|[\xc0-\xff][\x00-\x7f]{10}")
_HEADER = re.compile(rb"[\x80-\xff]")


@dataclass(frozen=True, slots=True)
class Isdv4Query:
    """The tablet's answer to the query command: its maxima and firmware version."""

    x_max: int
    y_max: int
    pressure_max: int
    tilt_x_max: int
    tilt_y_max: int
    version: int
    data_id: int = 0

    @property
    def has_tilt(self) -> bool:
        return self.tilt_x_max > 0 and self.tilt_y_max > 0

    def ranges(self) -> AxisRanges:
        """Axis ranges with the size in millimetres (100 points per mm)."""
        return AxisRanges(
            x_min=0,
            x_max=self.x_max,
            y_min=0,
            y_max=self.y_max,
            pressure_max=self.pressure_max,
            width_mm=self.x_max / PEN_RESOLUTION_PER_MM,
            height_mm=self.y_max / PEN_RESOLUTION_PER_MM,
        )


def _coordinates(packet: bytes) -> tuple[int, int, int]:
    d6 = packet[6]
    x = (packet[1] & 0x7F) << 9 | (packet[2] & 0x7F) << 2 | (d6 & 0x60) >> 5
    y = (packet[3] & 0x7F) << 9 | (packet[4] & 0x7F) << 2 | (d6 & 0x18) >> 3
    pressure = (packet[5] & 0x7F) | (d6 & 0x07) << 7
    return x, y, pressure


def parse_query_reply(packet: bytes) -> Isdv4Query:
    """Decode an 11-byte query reply (the caller has checked its header)."""
    x, y, pressure = _coordinates(packet)
    return Isdv4Query(
        x_max=x,
        y_max=y,
        pressure_max=pressure,
        tilt_x_max=packet[8] & 0x7F,
        tilt_y_max=packet[7] & 0x7F,
        version=(packet[9] & 0x7F) << 7 | (packet[10] & 0x7F),
        data_id=packet[0] & 0x3F,
    )


class Isdv4Decoder:
    """Incremental ISDV4 decoder: :meth:`feed` bytes as they arrive, get frames back.

    Bytes before a sync byte, packets cut short by a new sync byte and touch
    packets are dropped; a partial packet at the end of a chunk is kept for
    the next call. Query replies are not frames: the latest is
    :attr:`query` (and sets the tilt centre). ``garbage`` counts dropped bytes.
    """

    __slots__ = ("_buffer", "_eraser", "_in_range", "_tilt_centre", "garbage", "query")

    def __init__(self, query: Isdv4Query | None = None) -> None:
        self._buffer = b""
        self._in_range = False
        self._eraser = False
        self._tilt_centre: tuple[float, float] | None = None
        self.query: Isdv4Query | None = None
        self.garbage = 0
        if query is not None:
            self._set_query(query)

    def _set_query(self, query: Isdv4Query) -> None:
        self.query = query
        self._tilt_centre = (
            (query.tilt_x_max / 2.0, query.tilt_y_max / 2.0) if query.has_tilt else None
        )

    def reset(self) -> None:
        """Forget any partial packet and the pen's proximity state."""
        self._buffer = b""
        self._in_range = False
        self._eraser = False

    def feed(self, data: bytes, time: float) -> list[RawPenFrame]:
        """Decode every complete pen packet in what has arrived; all get ``time``."""
        buffer = self._buffer + data if self._buffer else bytes(data)
        frames: list[RawPenFrame] = []
        position = 0
        for match in _PACKET.finditer(buffer):
            start = match.start()
            if start != position:
                self.garbage += start - position
            position = match.end()
            packet = match.group()
            if packet[0] & _CONTROL:
                self._set_query(parse_query_reply(packet))
            else:
                frames.append(self._pen_frame(packet, time))
        tail = buffer[position:]
        # Keep only a packet that may still be completed: from the last
        # header byte, shorter than the longest packet.
        header = None
        for found in _HEADER.finditer(tail):
            header = found.start()
        if header is not None and len(tail) - header < CONTROL_LENGTH:
            self.garbage += header
            self._buffer = tail[header:]
        else:
            self.garbage += len(tail)
            self._buffer = b""
        return frames

    def _pen_frame(self, packet: bytes, time: float) -> RawPenFrame:
        status = packet[0]
        x, y, pressure = _coordinates(packet)
        in_range = bool(status & _PROXIMITY)
        side_2 = bool(status & _SIDE_2)
        if in_range and not self._in_range:
            self._eraser = side_2
        elif self._eraser and not side_2:
            self._eraser = False
        self._in_range = in_range
        buttons = BUTTON_BARREL if status & _SIDE else 0
        if side_2 and not self._eraser:
            buttons |= BUTTON_BARREL_2
        tilt_x = tilt_y = None
        if self._tilt_centre is not None:
            tilt_x = (packet[7] & 0x7F) - self._tilt_centre[0]
            tilt_y = (packet[8] & 0x7F) - self._tilt_centre[1]
        eraser = self._eraser and in_range
        if not in_range:
            self._eraser = False
        return RawPenFrame(
            time=time,
            x=x,
            y=y,
            pressure=pressure if in_range else 0,
            tip_down=bool(status & _TIP) and in_range,
            in_range=in_range,
            tilt_x=tilt_x,
            tilt_y=tilt_y,
            buttons=buttons if in_range else 0,
            eraser=eraser,
        )


def _pack(first: int, x: int, y: int, pressure: int) -> bytearray:
    x &= 0xFFFF
    y &= 0xFFFF
    pressure &= 0x3FF
    return bytearray(
        (
            first,
            (x >> 9) & 0x7F,
            (x >> 2) & 0x7F,
            (y >> 9) & 0x7F,
            (y >> 2) & 0x7F,
            pressure & 0x7F,
            (x & 0x03) << 5 | (y & 0x03) << 3 | (pressure >> 7) & 0x07,
        )
    )


def encode_pen_packet(
    x: int,
    y: int,
    pressure: int,
    *,
    tip: bool,
    in_range: bool = True,
    side: bool = False,
    side_2: bool = False,
    tilt_x: int = 0,
    tilt_y: int = 0,
) -> bytes:
    """The 9 bytes a tablet sends for this pen state (for fake devices and tests)."""
    first = _SYNC
    if in_range:
        first |= _PROXIMITY
    if tip:
        first |= _TIP
    if side:
        first |= _SIDE
    if side_2:
        first |= _SIDE_2
    packet = _pack(first, x, y, pressure)
    packet += bytes((tilt_x & 0x7F, tilt_y & 0x7F))
    return bytes(packet)


def encode_query_reply(query: Isdv4Query) -> bytes:
    """The 11-byte reply a tablet sends to ``'*'``."""
    packet = _pack(
        _SYNC | _CONTROL | (query.data_id & 0x3F), query.x_max, query.y_max, query.pressure_max
    )
    packet += bytes(
        (
            query.tilt_y_max & 0x7F,
            query.tilt_x_max & 0x7F,
            (query.version >> 7) & 0x7F,
            query.version & 0x7F,
        )
    )
    return bytes(packet)
