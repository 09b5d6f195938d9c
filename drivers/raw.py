"""Decoded but unmapped pen state: :class:`RawPenFrame` in device units, and :class:`AxisRanges`.

Every decoder (HID report formats, serial packets, evdev frames) produces
these; :mod:`drivers.mapping` turns them into :class:`~drivers.sample.PenSample`
on the drawing surface. ``convert`` of a device recording writes them
unmapped (device units), as the contract (``docs/contract.md``) asks.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["AxisRanges", "RawPenFrame", "Recording"]


@dataclass(frozen=True, slots=True)
class AxisRanges:
    """What the device declares: logical ranges of X, Y and pressure, and size in mm."""

    x_min: int
    x_max: int
    y_min: int
    y_max: int
    pressure_max: int
    width_mm: float | None = None
    height_mm: float | None = None


@dataclass(frozen=True, slots=True)
class RawPenFrame:
    """One complete report of the pen, in device units.

    ``time`` is seconds (when read, or the recording's timestamp); ``x``,
    ``y`` and ``pressure`` are the device's logical values; tilt in degrees
    when the device reports it.
    """

    time: float
    x: int
    y: int
    pressure: int
    tip_down: bool
    in_range: bool
    tilt_x: float | None = None
    tilt_y: float | None = None
    buttons: int = 0
    eraser: bool = False


@dataclass(frozen=True, slots=True)
class Recording:
    """A device recording decoded to frames: what ``.hid`` and evemu files hold.

    ``name`` is the device's name, ``vendor_id``/``product_id`` its USB ids
    (0 when unknown), ``ranges`` its declared axes, ``frames`` every pen
    frame in order (times in seconds from the recording's own clock).
    """

    name: str
    vendor_id: int
    product_id: int
    ranges: AxisRanges
    frames: tuple[RawPenFrame, ...]
