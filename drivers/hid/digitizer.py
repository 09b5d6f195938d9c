"""Generic HID digitizer: find the pen in a report descriptor and decode its reports.

What it is for: any tablet or pen display whose report descriptor follows the
HID Usage Tables' Digitizers page (0x0D) needs no vendor code. This module
finds its pen collections (the Pen application 0x0D/0x02, and Stylus 0x0D/0x20
physical or logical collections inside a Digitizer or Pen application), works
out where X, Y (Generic Desktop 0x30/0x31), Tip Pressure 0x30, Tip Switch
0x42, In Range 0x32, Barrel Switch 0x44, Secondary Barrel Switch 0x5A,
Eraser 0x45, Invert 0x3C and X/Y Tilt 0x3D/0x3E sit in each report id, and
decodes input reports into :class:`~drivers.raw.RawPenFrame`. Optionally a
touch screen's or touch pad's first Finger collection (0x0D/0x22) is decoded
the same way, as pen-like input (tip = Tip Switch, no pressure).

It must not open devices or map coordinates to the screen.

Decoding follows what the Linux kernel's generic ``hid-input`` does, so the
result equals the evdev stream of a tablet the kernel drives: a variable value
outside its logical range is ignored (the previous value stays, HID 1.11
section 5.10); the tip is down while Tip Switch or Eraser is set; the eraser
end is reported while Invert or Eraser is set. Speed: per report id the bit
positions are precomputed; a report is read as one little-endian integer
(``int.from_bytes``) and each value is a shift and a mask.
"""

from __future__ import annotations

from dataclasses import dataclass

from drivers.hid.descriptor import ReportDescriptor, ReportField
from drivers.hid.usages import usage
from drivers.raw import AxisRanges, RawPenFrame

__all__ = ["DigitizerParser", "NoPenFound", "PenLayout"]

_PEN_APPLICATIONS = frozenset(
    {usage("Digitizers", "Pen"), usage("Digitizers", "Digitizer"), usage("Digitizers", "Light Pen")}
)
_TOUCH_APPLICATIONS = frozenset(
    {usage("Digitizers", "Touch Screen"), usage("Digitizers", "Touch Pad")}
)
_STYLUS = usage("Digitizers", "Stylus")
_FINGER = usage("Digitizers", "Finger")

#: Usage -> the role it plays in a pen frame.
_ROLES: dict[int, str] = {
    usage("Generic Desktop", "X"): "x",
    usage("Generic Desktop", "Y"): "y",
    usage("Digitizers", "Tip Pressure"): "pressure",
    usage("Digitizers", "Tip Switch"): "tip",
    usage("Digitizers", "In Range"): "in_range",
    usage("Digitizers", "Barrel Switch"): "barrel",
    usage("Digitizers", "Secondary Barrel Switch"): "barrel_2",
    usage("Digitizers", "Eraser"): "eraser",
    usage("Digitizers", "Invert"): "invert",
    usage("Digitizers", "X Tilt"): "tilt_x",
    usage("Digitizers", "Y Tilt"): "tilt_y",
}
_UNIT_DEGREES = 0x14  # English Rotation, degrees (HID 1.11, 6.2.2.7 Unit)
_UNIT_RADIANS = 0x12  # SI Rotation, radians
_UNIT_CENTIMETRES = 0x11  # SI Linear
_UNIT_INCHES = 0x13  # English Linear


class NoPenFound(ValueError):
    """The report descriptor declares no pen (or, if asked, touch) input."""


@dataclass(frozen=True, slots=True)
class _Value:
    """Where one value sits: shift and mask into the report read as an integer."""

    shift: int
    mask: int
    sign_bit: int
    minimum: int
    maximum: int

    @classmethod
    def of(cls, report_field: ReportField, element: int) -> _Value:
        size = report_field.bit_size
        return cls(
            shift=report_field.element_offset(element),
            mask=(1 << size) - 1,
            sign_bit=(1 << (size - 1)) if report_field.is_signed and size else 0,
            minimum=report_field.logical_minimum,
            maximum=report_field.logical_maximum,
        )


@dataclass(frozen=True)
class PenLayout:
    """Where the pen's values sit in one input report id, and their declared fields."""

    report_id: int
    length: int
    is_touch: bool
    values: dict[str, _Value]
    fields: dict[str, ReportField]


def _in_pen_collection(descriptor: ReportDescriptor, report_field: ReportField) -> bool | None:
    """True for a pen field, False for a touch field, None for neither."""
    chain = descriptor.collection_chain(report_field.collection)
    if not chain:
        return None
    application = chain[-1].usage
    if application in _PEN_APPLICATIONS or any(c.usage == _STYLUS for c in chain):
        return True
    if application in _TOUCH_APPLICATIONS or any(c.usage == _FINGER for c in chain):
        return False
    return None


def _first_finger(descriptor: ReportDescriptor, report_field: ReportField) -> int | None:
    """Index of the Finger collection a touch field is in (None if outside one)."""
    for collection in descriptor.collection_chain(report_field.collection):
        if collection.usage == _FINGER:
            return collection.index
    return None


def _layouts(descriptor: ReportDescriptor, include_touch: bool) -> list[PenLayout]:
    found: dict[tuple[int, bool], tuple[dict[str, _Value], dict[str, ReportField]]] = {}
    first_finger: dict[int, int] = {}
    for report_field in descriptor.input_fields():
        if report_field.is_constant or report_field.is_array or not report_field.bit_size:
            continue
        kind = _in_pen_collection(descriptor, report_field)
        if kind is None or (kind is False and not include_touch):
            continue
        is_touch = not kind
        if is_touch:
            finger = _first_finger(descriptor, report_field)
            if finger is None:
                continue
            # Only the first contact of a multi-touch report: the first Finger
            # collection seen in that report id.
            if first_finger.setdefault(report_field.report_id, finger) != finger:
                continue
        values, fields = found.setdefault((report_field.report_id, is_touch), ({}, {}))
        for element in range(min(report_field.count, 64)):
            role = _ROLES.get(report_field.element_usage(element))
            if role is not None and role not in values:
                values[role] = _Value.of(report_field, element)
                fields[role] = report_field
    layouts = []
    for (report_id, is_touch), (values, fields) in found.items():
        if "x" in values and "y" in values:
            layouts.append(
                PenLayout(
                    report_id=report_id,
                    length=descriptor.report_length("input", report_id),
                    is_touch=is_touch,
                    values=values,
                    fields=fields,
                )
            )
    # Pens first: their ranges are the device's.
    layouts.sort(key=lambda layout: (layout.is_touch, layout.report_id))
    return layouts


def _millimetres(report_field: ReportField) -> float | None:
    span = report_field.physical_maximum - report_field.physical_minimum
    if span <= 0:
        return None
    system = report_field.unit & 0xFF
    scale = 10.0**report_field.unit_exponent
    if system == _UNIT_CENTIMETRES:
        return span * scale * 10.0
    if system == _UNIT_INCHES:
        return span * scale * 25.4
    return None


def _tilt_scale(report_field: ReportField) -> tuple[float, float]:
    """(offset, factor) with degrees = offset + logical value * factor."""
    logical_span = report_field.logical_maximum - report_field.logical_minimum
    physical_span = report_field.physical_maximum - report_field.physical_minimum
    unit = report_field.unit & 0xFF
    if logical_span <= 0 or physical_span <= 0 or unit not in (_UNIT_DEGREES, _UNIT_RADIANS):
        return 0.0, 1.0  # no physical range in degrees: the logical value is degrees
    scale = 10.0**report_field.unit_exponent * (57.29577951308232 if unit == _UNIT_RADIANS else 1.0)
    factor = physical_span / logical_span * scale
    return report_field.physical_minimum * scale - report_field.logical_minimum * factor, factor


class DigitizerParser:
    """Decodes a standard HID digitizer's input reports into pen frames.

    ``include_touch`` also decodes the first finger of touch collections as
    pen-like input. Raises :class:`NoPenFound` if the descriptor has no usable
    pen (or touch) collection. The parser keeps the last valid value of every
    axis (a report may omit or invalidate one), so use one parser per device.
    """

    def __init__(self, descriptor: ReportDescriptor, *, include_touch: bool = False) -> None:
        layouts = _layouts(descriptor, include_touch)
        if not layouts:
            raise NoPenFound("the report descriptor declares no pen collection with X and Y")
        self.layouts: dict[int, PenLayout] = {}
        for layout in layouts:
            self.layouts.setdefault(layout.report_id, layout)
        self.uses_report_ids = descriptor.uses_report_ids
        primary = layouts[0]
        x_field, y_field = primary.fields["x"], primary.fields["y"]
        pressure_field = primary.fields.get("pressure")
        self.ranges = AxisRanges(
            x_min=x_field.logical_minimum,
            x_max=x_field.logical_maximum,
            y_min=y_field.logical_minimum,
            y_max=y_field.logical_maximum,
            pressure_max=pressure_field.logical_maximum if pressure_field else 0,
            width_mm=_millimetres(x_field),
            height_mm=_millimetres(y_field),
        )
        self._tilt = {
            role: _tilt_scale(layout.fields[role])
            for layout in layouts
            for role in ("tilt_x", "tilt_y")
            if role in layout.fields
        }
        self._last: dict[tuple[int, str], int] = {}
        self._plans = {
            report_id: (
                layout.length,
                tuple(
                    (role, value.shift, value.mask, value.sign_bit, value.minimum, value.maximum)
                    for role, value in layout.values.items()
                ),
            )
            for report_id, layout in self.layouts.items()
        }

    @property
    def report_ids(self) -> frozenset[int]:
        return frozenset(self.layouts)

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        """The pen frame in one input report, or None if it holds no pen data.

        A report that is too short or of another report id gives None; so
        does anything else that cannot be decoded: garbage never raises.
        """
        if not report:
            return None
        report_id = report[0] if self.uses_report_ids else 0
        plan = self._plans.get(report_id)
        if plan is None:
            return None
        length, values = plan
        if len(report) < length:
            return None
        number = int.from_bytes(report, "little")
        last = self._last
        decoded: dict[str, int] = {}
        for role, shift, mask, sign_bit, minimum, maximum in values:
            value = (number >> shift) & mask
            if sign_bit and value & sign_bit:
                value -= mask + 1
            key = (report_id, role)
            if minimum <= value <= maximum or minimum > maximum:
                last[key] = value
            else:
                value = last.get(key, 0)  # out of range: ignored, as the kernel does
            decoded[role] = value
        get = decoded.get
        tip = bool(get("tip", 0)) or bool(get("eraser", 0))
        pressure = get("pressure", 0)
        tilt_x = tilt_y = None
        if "tilt_x" in decoded:
            offset, factor = self._tilt["tilt_x"]
            tilt_x = offset + decoded["tilt_x"] * factor
        if "tilt_y" in decoded:
            offset, factor = self._tilt["tilt_y"]
            tilt_y = offset + decoded["tilt_y"] * factor
        in_range = bool(get("in_range", 1)) or tip
        return RawPenFrame(
            time=time,
            x=decoded["x"],
            y=decoded["y"],
            pressure=pressure,
            tip_down=tip,
            in_range=in_range,
            tilt_x=tilt_x,
            tilt_y=tilt_y,
            buttons=(1 if get("barrel", 0) else 0) | (2 if get("barrel_2", 0) else 0),
            eraser=bool(get("invert", 0)) or bool(get("eraser", 0)),
        )
