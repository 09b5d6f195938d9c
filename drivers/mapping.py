"""From device units to the drawing surface: :class:`PressureCurve` and :class:`SurfaceMapping`.

Every tablet driver decodes its reports into :class:`~drivers.raw.RawPenFrame`
values in device units; this module turns them into
:class:`~drivers.sample.PenSample` values so that a stroke lands where the
visitor expects:

* the *active area* (fractions ``left, top, right, bottom`` of the tablet in
  its own, unrotated orientation) is mapped onto the drawing surface;
* *rotation* (0, 90, 180 or 270 degrees, the angle the tablet is turned
  clockwise on the desk; 180 for left-handed use) turns it first;
* with *keep_aspect* the area keeps its physical aspect ratio (millimetres
  when the device declares them, device units otherwise) and lands
  letterboxed and centred on the surface; without it the area is stretched
  over the whole surface;
* pressure is normalised (``raw / pressure_max``, clamped to 0..1) and bent by
  a gamma curve; the tip is down when the device says so *and* the
  normalised (linear) pressure is over the tip threshold, so a feather-light
  touch does not draw.

The numbers come from ``drivers.settings.InputSettings`` (``tip_threshold``,
``pressure_gamma``) and ``TabletSettings`` (``area``, ``rotation``,
``keep_aspect``); the caller passes them. It must not touch devices, clocks or pygame.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from drivers.raw import AxisRanges, RawPenFrame
from drivers.sample import PenSample

__all__ = ["ROTATIONS", "MappingFactory", "PressureCurve", "SurfaceMapping", "mapping_factory"]

#: The rotations a tablet can be placed in, degrees clockwise.
ROTATIONS: tuple[int, ...] = (0, 90, 180, 270)


@dataclass(frozen=True, slots=True)
class PressureCurve:
    """Raw pressure to 0..1: ``(raw / maximum) ** gamma``, and the tip threshold.

    ``gamma`` above 1 makes light strokes lighter, below 1 heavier.
    ``tip_threshold`` is compared with the linear normalised pressure (before
    the curve), so changing the curve never changes when a stroke starts.
    """

    gamma: float = 1.0
    tip_threshold: float = 0.02

    def __post_init__(self) -> None:
        if not self.gamma > 0.0:
            raise ValueError(f"pressure gamma must be positive, not {self.gamma}")
        if not 0.0 <= self.tip_threshold <= 1.0:
            raise ValueError(f"tip threshold must be within 0..1, not {self.tip_threshold}")

    def linear(self, raw: float, maximum: float) -> float:
        """``raw / maximum`` clamped to 0..1 (0 for a device without a pressure axis)."""
        if maximum <= 0:
            return 0.0
        return min(1.0, max(0.0, raw / maximum))

    def pressure(self, raw: float, maximum: float) -> float:
        """Normalised pressure after the curve, 0..1."""
        value = self.linear(raw, maximum)
        return value if self.gamma == 1.0 else value**self.gamma

    def tip_down(self, raw: float, maximum: float) -> bool:
        """True when the linear normalised pressure is over the threshold."""
        return self.linear(raw, maximum) > self.tip_threshold


class SurfaceMapping:
    """Maps tablet coordinates (device units) onto drawing-surface pixels, and back.

    ``ranges`` are what the device declares; ``surface`` is the drawing
    surface ``(width, height)`` in pixels; ``area`` the active part of the
    tablet as fractions ``(left, top, right, bottom)`` of its unrotated
    coordinate range; ``rotation`` one of :data:`ROTATIONS`; ``keep_aspect``
    letterboxes the area (centred) instead of stretching it; ``pressure`` the
    curve used by :meth:`to_sample`. Invalid numbers raise :class:`ValueError`.

    Points outside the active area are clamped onto the edge of the mapped
    rectangle (``clamp=False`` keeps them outside, as :meth:`unmap` expects).
    """

    __slots__ = (
        "_area_height",
        "_area_width",
        "_area_x0",
        "_area_y0",
        "area",
        "keep_aspect",
        "letterbox",
        "pressure",
        "ranges",
        "rotation",
        "surface",
    )

    def __init__(
        self,
        ranges: AxisRanges,
        surface: tuple[float, float],
        area: tuple[float, float, float, float] | tuple[float, ...] = (0.0, 0.0, 1.0, 1.0),
        rotation: int = 0,
        keep_aspect: bool = True,
        pressure: PressureCurve | None = None,
    ) -> None:
        if ranges.x_max <= ranges.x_min or ranges.y_max <= ranges.y_min:
            raise ValueError(
                f"device ranges are empty: x {ranges.x_min}..{ranges.x_max}, "
                f"y {ranges.y_min}..{ranges.y_max}"
            )
        width, height = float(surface[0]), float(surface[1])
        if not (width > 0 and height > 0):
            raise ValueError(f"drawing surface must have a positive size, not {surface}")
        if len(area) != 4:
            raise ValueError(f"tablet area needs four fractions (left, top, right, bottom): {area}")
        left, top, right, bottom = (float(value) for value in area)
        if not (0.0 <= left < right <= 1.0 and 0.0 <= top < bottom <= 1.0):
            raise ValueError(
                f"tablet area must satisfy 0 <= left < right <= 1 and 0 <= top < bottom <= 1: "
                f"{tuple(area)}"
            )
        if rotation not in ROTATIONS:
            raise ValueError(f"rotation must be one of {ROTATIONS}, not {rotation}")
        self.ranges = ranges
        self.surface = (width, height)
        self.area = (left, top, right, bottom)
        self.rotation = rotation
        self.keep_aspect = keep_aspect
        self.pressure = pressure if pressure is not None else PressureCurve()

        span_x = ranges.x_max - ranges.x_min
        span_y = ranges.y_max - ranges.y_min
        self._area_x0 = ranges.x_min + left * span_x
        self._area_y0 = ranges.y_min + top * span_y
        self._area_width = (right - left) * span_x
        self._area_height = (bottom - top) * span_y

        # Aspect ratio in physical units when the device declares its size:
        # many tablets have different resolutions along X and Y.
        if ranges.width_mm and ranges.height_mm and ranges.width_mm > 0 and ranges.height_mm > 0:
            physical_width = (right - left) * ranges.width_mm
            physical_height = (bottom - top) * ranges.height_mm
        else:
            physical_width, physical_height = self._area_width, self._area_height
        if rotation in (90, 270):
            physical_width, physical_height = physical_height, physical_width
        if keep_aspect:
            aspect = physical_width / physical_height
            if aspect > width / height:
                box_width, box_height = width, width / aspect
            else:
                box_width, box_height = height * aspect, height
        else:
            box_width, box_height = width, height
        #: The mapped rectangle on the surface: ``(left, top, width, height)`` pixels.
        self.letterbox: tuple[float, float, float, float] = (
            (width - box_width) / 2.0,
            (height - box_height) / 2.0,
            box_width,
            box_height,
        )

    def __repr__(self) -> str:
        return (
            f"SurfaceMapping(surface={self.surface}, area={self.area}, "
            f"rotation={self.rotation}, keep_aspect={self.keep_aspect}, "
            f"letterbox={self.letterbox})"
        )

    def map(self, x: float, y: float, clamp: bool = True) -> tuple[float, float]:
        """Device units to surface pixels ``(x, y)``, x right, y down."""
        u = (x - self._area_x0) / self._area_width
        v = (y - self._area_y0) / self._area_height
        if clamp:
            u = min(1.0, max(0.0, u))
            v = min(1.0, max(0.0, v))
        rotation = self.rotation
        if rotation == 90:
            u, v = 1.0 - v, u
        elif rotation == 180:
            u, v = 1.0 - u, 1.0 - v
        elif rotation == 270:
            u, v = v, 1.0 - u
        box_left, box_top, box_width, box_height = self.letterbox
        return box_left + u * box_width, box_top + v * box_height

    def unmap(self, px: float, py: float) -> tuple[float, float]:
        """Surface pixels back to device units (the inverse of ``map(..., clamp=False)``)."""
        box_left, box_top, box_width, box_height = self.letterbox
        u = (px - box_left) / box_width
        v = (py - box_top) / box_height
        rotation = self.rotation
        if rotation == 90:
            u, v = v, 1.0 - u
        elif rotation == 180:
            u, v = 1.0 - u, 1.0 - v
        elif rotation == 270:
            u, v = 1.0 - v, u
        return self._area_x0 + u * self._area_width, self._area_y0 + v * self._area_height

    def rotate_tilt(
        self, tilt_x: float | None, tilt_y: float | None
    ) -> tuple[float | None, float | None]:
        """Tilt in the device's axes to tilt in the surface's axes (degrees)."""
        if tilt_x is None or tilt_y is None:
            return tilt_x, tilt_y
        rotation = self.rotation
        if rotation == 90:
            return -tilt_y, tilt_x
        if rotation == 180:
            return -tilt_x, -tilt_y
        if rotation == 270:
            return tilt_y, -tilt_x
        return tilt_x, tilt_y

    def to_sample(self, frame: RawPenFrame, source: str) -> PenSample:
        """The frame on the drawing surface, with pressure after the curve.

        The tip is down when the frame says so and, for a device with a
        pressure axis, the linear pressure is over the tip threshold.
        """
        x, y = self.map(frame.x, frame.y)
        maximum = self.ranges.pressure_max
        curve = self.pressure
        pressure = curve.pressure(frame.pressure, maximum)
        if maximum <= 0:
            # No pressure axis: the tip switch alone decides, at full pressure.
            tip_down = frame.tip_down
            pressure = 1.0
        else:
            tip_down = frame.tip_down and curve.tip_down(frame.pressure, maximum)
        tilt_x, tilt_y = self.rotate_tilt(frame.tilt_x, frame.tilt_y)
        return PenSample(
            time=frame.time,
            x=x,
            y=y,
            pressure=pressure if tip_down else 0.0,
            tip_down=tip_down,
            in_range=frame.in_range or tip_down,
            tilt_x=tilt_x,
            tilt_y=tilt_y,
            buttons=frame.buttons,
            eraser=frame.eraser,
            source=source,
        )


#: Builds the mapping for a device once its ranges are known (discovery and
#: hot-plug open devices whose ranges they learn only when they open them).
MappingFactory = Callable[[AxisRanges], SurfaceMapping]


def mapping_factory(
    surface: tuple[float, float],
    area: Sequence[float] = (0.0, 0.0, 1.0, 1.0),
    rotation: int = 0,
    keep_aspect: bool = True,
    pressure_gamma: float = 1.0,
    tip_threshold: float = 0.02,
) -> MappingFactory:
    """A :data:`MappingFactory` from the configuration's numbers.

    The arguments are ``DisplaySettings`` (width, height), ``TabletSettings``
    (area, rotation, keep_aspect) and ``InputSettings`` (pressure_gamma,
    tip_threshold). They are checked now, so a bad configuration fails at
    start rather than when a tablet is plugged in.
    """
    curve = PressureCurve(gamma=pressure_gamma, tip_threshold=tip_threshold)
    fractions = tuple(float(value) for value in area)
    # Validate once against a unit device.
    SurfaceMapping(AxisRanges(0, 1, 0, 1, 1), surface, fractions, rotation, keep_aspect, curve)

    def build(ranges: AxisRanges) -> SurfaceMapping:
        return SurfaceMapping(ranges, surface, fractions, rotation, keep_aspect, curve)

    return build
