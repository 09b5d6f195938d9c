"""The one value every pen-input source produces: a timestamped :class:`PenSample`.

Every driver (HID tablets, serial digitizers, evdev, the mouse and touch
fallback, replayed recordings) turns what its device says into these and
nothing else, so everything downstream of ``drivers`` is device-agnostic.

This module must not import pygame or touch any device.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

__all__ = ["BUTTON_BARREL", "BUTTON_BARREL_2", "PenSample"]

#: Bit in :attr:`PenSample.buttons` for the first barrel (side) switch.
BUTTON_BARREL = 1
#: Bit in :attr:`PenSample.buttons` for the second barrel switch.
BUTTON_BARREL_2 = 2


@dataclass(frozen=True, slots=True)
class PenSample:
    """One reading of the pen, already mapped onto the drawing surface.

    ``time`` is ``time.monotonic()``-style seconds taken when the report was
    read (for replayed recordings: the recording's own clock). ``x`` and ``y``
    are drawing-surface pixels, x to the right, y down. ``pressure`` is 0..1
    after the pressure curve. ``tip_down`` is the driver's verdict (tip switch
    or pressure over the tip threshold); ``in_range`` is true while the pen
    hovers or touches. ``arrival`` is when the sample was put in the input
    queue (``time.perf_counter()`` seconds), used only for latency figures.
    """

    time: float
    x: float
    y: float
    pressure: float = 0.0
    tip_down: bool = False
    in_range: bool = True
    tilt_x: float | None = None
    tilt_y: float | None = None
    buttons: int = 0
    eraser: bool = False
    source: str = ""
    arrival: float = 0.0

    @property
    def is_hover(self) -> bool:
        """True for a sample with the tip up (hovering or leaving range)."""
        return not self.tip_down

    def with_arrival(self, arrival: float) -> PenSample:
        return replace(self, arrival=arrival)
