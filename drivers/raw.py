"""Decoded but unmapped pen state: :class:`RawPenFrame` in device units, and the device's :class:`AxisRanges`.

Every decoder (HID report formats, serial packets, evdev frames) produces
these; :mod:`drivers.mapping` turns them into :class:`~drivers.sample.PenSample`
on the drawing surface. ``convert`` of a device recording writes them
unmapped (device units), as the contract asks.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["AxisRanges", "RawPenFrame"]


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
