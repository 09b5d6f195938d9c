"""Linux evdev events to pen frames: the state machine the kernel's input protocol implies.

A tablet the kernel drives reports ``struct input_event`` values::

    struct input_event { struct timeval time; __u16 type; __u16 code; __s32 value; };

A *frame* is every event up to a ``SYN_REPORT``; an axis or key that did not
change is not repeated, so its last value carries over into the next frame,
as the kernel's own clients do. What this module reads (codes from
``linux/input-event-codes.h``):

* ``EV_ABS``: ``ABS_X`` (0x00), ``ABS_Y`` (0x01), ``ABS_PRESSURE`` (0x18),
  ``ABS_DISTANCE`` (0x19), ``ABS_TILT_X`` (0x1a), ``ABS_TILT_Y`` (0x1b);
* ``EV_KEY``: ``BTN_TOUCH`` (0x14a) tip, ``BTN_TOOL_PEN`` (0x140) and the
  other pen tools (0x142-0x144) in range, ``BTN_TOOL_RUBBER`` (0x141) the
  eraser, ``BTN_STYLUS`` (0x14b) and ``BTN_STYLUS2`` (0x14c) the barrel
  switches;
* ``EV_SYN``: ``SYN_REPORT`` (0) ends a frame; ``SYN_DROPPED`` (3) means the
  kernel's buffer overflowed: everything up to and including the next
  ``SYN_REPORT`` is discarded and the state must be re-read from the device
  (:meth:`EvdevFrameDecoder.resync`); until then no frame is emitted;
* ``EV_MSC`` (serial numbers, scan codes) and anything else is ignored.

Some tablets (UC-Logic) have no tool keys: until a tool key is seen, the pen
counts as in range. Some (hover-only recordings) never send ``BTN_TOUCH``:
until it is seen, the tip is down when the pressure is above its minimum.

Ranges come from the device's ``absinfo`` (``struct input_absinfo``: value,
minimum, maximum, fuzz, flat, resolution). Resolution is units per
millimetre for X and Y, and units per radian for tilt (the kernel's
convention); tilt is reported in degrees, and without a resolution one unit
is taken as one degree from the centre of the range (Wacom's old scale).

This module is pure: no device, no clock.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from typing import Any

from drivers.raw import AxisRanges, RawPenFrame
from drivers.sample import BUTTON_BARREL, BUTTON_BARREL_2

__all__ = [
    "ABS_DISTANCE",
    "ABS_PRESSURE",
    "ABS_TILT_X",
    "ABS_TILT_Y",
    "ABS_X",
    "ABS_Y",
    "BTN_STYLUS",
    "BTN_STYLUS2",
    "BTN_TOOL_PEN",
    "BTN_TOOL_RUBBER",
    "BTN_TOUCH",
    "EV_ABS",
    "EV_KEY",
    "EV_MSC",
    "EV_SYN",
    "SYN_DROPPED",
    "SYN_REPORT",
    "TOOL_KEYS",
    "AbsInfo",
    "EvdevFrameDecoder",
    "absinfo_of",
    "ranges_from_absinfo",
]

EV_SYN = 0x00
EV_KEY = 0x01
EV_ABS = 0x03
EV_MSC = 0x04
SYN_REPORT = 0
SYN_DROPPED = 3
ABS_X = 0x00
ABS_Y = 0x01
ABS_PRESSURE = 0x18
ABS_DISTANCE = 0x19
ABS_TILT_X = 0x1A
ABS_TILT_Y = 0x1B
BTN_TOOL_PEN = 0x140
BTN_TOOL_RUBBER = 0x141
BTN_TOOL_BRUSH = 0x142
BTN_TOOL_PENCIL = 0x143
BTN_TOOL_AIRBRUSH = 0x144
BTN_TOUCH = 0x14A
BTN_STYLUS = 0x14B
BTN_STYLUS2 = 0x14C

_PEN_TOOLS = frozenset((BTN_TOOL_PEN, BTN_TOOL_BRUSH, BTN_TOOL_PENCIL, BTN_TOOL_AIRBRUSH))
#: Keys that say a pen tool is in range (the pens and the eraser).
TOOL_KEYS = _PEN_TOOLS | {BTN_TOOL_RUBBER}
_AXES = frozenset((ABS_X, ABS_Y, ABS_PRESSURE, ABS_DISTANCE, ABS_TILT_X, ABS_TILT_Y))


@dataclass(frozen=True, slots=True)
class AbsInfo:
    """One absolute axis as the device declares it (``struct input_absinfo``)."""

    minimum: int
    maximum: int
    fuzz: int = 0
    flat: int = 0
    resolution: int = 0
    value: int = 0


def ranges_from_absinfo(absinfo: Mapping[int, AbsInfo]) -> AxisRanges:
    """AxisRanges for X, Y and pressure; millimetres when X and Y declare a resolution.

    Raises :class:`ValueError` without X and Y.
    """
    if ABS_X not in absinfo or ABS_Y not in absinfo:
        raise ValueError("the device has no ABS_X / ABS_Y axes")
    x, y = absinfo[ABS_X], absinfo[ABS_Y]
    pressure = absinfo.get(ABS_PRESSURE)
    return AxisRanges(
        x_min=x.minimum,
        x_max=x.maximum,
        y_min=y.minimum,
        y_max=y.maximum,
        pressure_max=0 if pressure is None else max(0, pressure.maximum - pressure.minimum),
        width_mm=(x.maximum - x.minimum) / x.resolution if x.resolution > 0 else None,
        height_mm=(y.maximum - y.minimum) / y.resolution if y.resolution > 0 else None,
    )


class EvdevFrameDecoder:
    """Feed ``(time, type, code, value)`` events; get a :class:`RawPenFrame` at each SYN_REPORT.

    ``absinfo`` gives the axes' ranges and starting values; ``pressure`` in
    frames is relative to the pressure minimum (so 0 .. ``pressure_max``).
    ``tool_keys`` / ``touch_key`` say whether the device has BTN_TOOL_* /
    BTN_TOUCH keys (from its capabilities); None learns it from the events.
    ``dropped`` counts SYN_DROPPED events seen.
    """

    __slots__ = (
        "_discarding",
        "_keys",
        "_pressure_min",
        "_seen_tool",
        "_seen_touch",
        "_tilt",
        "_values",
        "dropped",
    )

    def __init__(
        self,
        absinfo: Mapping[int, AbsInfo] | None = None,
        *,
        tool_keys: bool | None = None,
        touch_key: bool | None = None,
    ) -> None:
        absinfo = dict(absinfo or {})
        self._values: dict[int, int] = {code: info.value for code, info in absinfo.items()}
        for code in (ABS_X, ABS_Y, ABS_PRESSURE):
            self._values.setdefault(code, absinfo[code].minimum if code in absinfo else 0)
        pressure = absinfo.get(ABS_PRESSURE)
        self._pressure_min = pressure.minimum if pressure is not None else 0
        # Per tilt axis: (centre, degrees per unit).
        self._tilt: dict[int, tuple[float, float]] = {}
        for code in (ABS_TILT_X, ABS_TILT_Y):
            info = absinfo.get(code)
            if info is None:
                continue
            centre = (info.minimum + info.maximum) / 2.0 if info.minimum >= 0 else 0.0
            scale = math.degrees(1.0 / info.resolution) if info.resolution > 0 else 1.0
            self._tilt[code] = (centre, scale)
        self._keys: set[int] = set()
        # None means "not known": learnt from the first such key event.
        self._seen_tool = bool(tool_keys)
        self._seen_touch = bool(touch_key)
        self._discarding = False
        self.dropped = 0

    def resync(self, values: Mapping[int, int], keys_down: Collection[int]) -> None:
        """After SYN_DROPPED: take the device's current axis values and pressed keys."""
        self._values.update({code: value for code, value in values.items() if code in _AXES})
        self._keys = {code for code in keys_down}
        self._discarding = False

    def event(self, time: float, type_: int, code: int, value: int) -> RawPenFrame | None:
        """Take one event; return the finished frame at SYN_REPORT, else None."""
        if type_ == EV_SYN:
            if code == SYN_REPORT:
                if self._discarding:
                    self._discarding = False
                    return None
                return self._frame(time)
            if code == SYN_DROPPED:
                self.dropped += 1
                self._discarding = True
            return None
        if self._discarding:
            return None
        if type_ == EV_ABS:
            if code in _AXES:
                self._values[code] = value
        elif type_ == EV_KEY:
            if code == BTN_TOUCH:
                self._seen_touch = True
            elif code in TOOL_KEYS:
                self._seen_tool = True
            if value:
                self._keys.add(code)
            else:
                self._keys.discard(code)
        return None

    def _frame(self, time: float) -> RawPenFrame:
        keys = self._keys
        values = self._values
        eraser = BTN_TOOL_RUBBER in keys
        in_range = (not self._seen_tool) or eraser or not keys.isdisjoint(_PEN_TOOLS)
        pressure = max(0, values[ABS_PRESSURE] - self._pressure_min)
        tip_down = BTN_TOUCH in keys if self._seen_touch else pressure > 0
        buttons = (BUTTON_BARREL if BTN_STYLUS in keys else 0) | (
            BUTTON_BARREL_2 if BTN_STYLUS2 in keys else 0
        )
        tilt_x = tilt_y = None
        tilt = self._tilt
        if ABS_TILT_X in tilt and ABS_TILT_Y in tilt:
            centre_x, scale_x = tilt[ABS_TILT_X]
            centre_y, scale_y = tilt[ABS_TILT_Y]
            tilt_x = (values.get(ABS_TILT_X, 0) - centre_x) * scale_x
            tilt_y = (values.get(ABS_TILT_Y, 0) - centre_y) * scale_y
        return RawPenFrame(
            time=time,
            x=values[ABS_X],
            y=values[ABS_Y],
            pressure=pressure,
            tip_down=tip_down,
            in_range=in_range or tip_down,
            tilt_x=tilt_x,
            tilt_y=tilt_y,
            buttons=buttons if in_range else 0,
            eraser=eraser,
        )


def absinfo_of(capabilities: Mapping[int, Collection[Any]]) -> dict[int, AbsInfo]:
    """The EV_ABS axes of ``capabilities(absinfo=True)`` as :class:`AbsInfo` values."""
    axes: dict[int, AbsInfo] = {}
    for entry in capabilities.get(EV_ABS, ()):
        if isinstance(entry, tuple):
            code, info = entry
            axes[int(code)] = AbsInfo(
                minimum=info.min,
                maximum=info.max,
                fuzz=info.fuzz,
                flat=info.flat,
                resolution=info.resolution,
                value=info.value,
            )
    return axes
