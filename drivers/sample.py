"""The one value every pen-input source produces: a timestamped :class:`PenSample`.

Every driver (HID tablets, serial digitizers, evdev, the mouse and touch
fallback, replayed recordings) turns what its device says into these and
nothing else, so everything downstream of ``drivers`` is device-agnostic.

This module must not import pygame or touch any device.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

__all__ = ["BUTTON_BARREL", "BUTTON_BARREL_2", "PenSample", "bounded_sample"]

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


def bounded_sample(sample: PenSample, surface: tuple[int, int]) -> PenSample | None:
    """``sample`` with x and y clamped to one surface's size beyond each edge; None if unusable.

    Where samples enter the application: whatever a driver or a replayed file
    says, nothing downstream sees a coordinate farther than one surface width
    or height off the surface (drawing code converts pixels to C integers, and
    1e300 there is a crash, not an exception). A sample with a non-finite
    time or position is None: it cannot be placed (the segmenter would skip it
    too). Pressure is clamped to 0..1 and a non-finite tilt dropped.
    """
    width, height = surface
    if not (math.isfinite(sample.time) and math.isfinite(sample.x) and math.isfinite(sample.y)):
        return None
    x = min(max(sample.x, -float(width)), 2.0 * width)
    y = min(max(sample.y, -float(height)), 2.0 * height)
    pressure = sample.pressure if math.isfinite(sample.pressure) else 0.0
    pressure = min(max(pressure, 0.0), 1.0)
    tilt_x = sample.tilt_x if sample.tilt_x is None or math.isfinite(sample.tilt_x) else None
    tilt_y = sample.tilt_y if sample.tilt_y is None or math.isfinite(sample.tilt_y) else None
    if (x, y, pressure, tilt_x, tilt_y) == (
        sample.x,
        sample.y,
        sample.pressure,
        sample.tilt_x,
        sample.tilt_y,
    ):
        return sample
    return replace(sample, x=x, y=y, pressure=pressure, tilt_x=tilt_x, tilt_y=tilt_y)
