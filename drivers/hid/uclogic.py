"""UC-Logic report formats (Huion, XP-Pen, Gaomon, Turcom, Ugee...) after initialisation.

What it is for: UC-Logic tablets start in a reduced "compatibility" mode
(a low-resolution mouse-like report). Reading a string descriptor switches
them into their full mode: index 100 (0x64) for the first protocol version
("v1", pen report id 0x07) and index 200 (0xC8) for the second ("v2", pen
report id 0x08, high resolution). The string returned holds the tablet's
ranges, which :func:`ranges_from_v1_parameters` and
:func:`ranges_from_v2_parameters` read. These decoders read the reports as the
tablet sends them on the wire (the libusb backend, other systems). It must
not open devices.

Under Linux with the hidraw backend, the kernel's ``hid-uclogic`` driver has
already switched the tablet, replaced the report descriptor by a standard
digitizer one and rearranges each report before hidraw sees it, so there the
generic digitizer parser reads them (profiles say ``prefer_descriptor``).

Layouts (Linux ``drivers/hid/hid-uclogic-params.c`` and
``hid-uclogic-rdesc.c``; OpenTabletDriver reads the same bytes). No UC-Logic
hid-recorder recording is available here, so the tests use reports
synthesised from this layout, not captured ones::

    string descriptor 100 (v1), bytes after the 2-byte header:
        [2-3] X maximum   [4-5] Y maximum   [8-9] pressure maximum
        [10-11] resolution (units per inch), all little-endian
    string descriptor 200 (v2):
        [2-4] X maximum (24-bit)   [5-7] Y maximum (24-bit)
        [8-9] pressure maximum     [10-11] resolution (units per inch)

    v1 pen report, id 0x07, 8 bytes:
        byte 1: 0x01 tip, 0x02 barrel, 0x04 second barrel,
                0x40 set while OUT of range (inverted), 0x80 always set
        [2-3] X   [4-5] Y   [6-7] pressure, little-endian
    v2 pen report, id 0x08, 12 bytes (wire order, "fragmented high-res"):
        byte 1: 0x01 tip, 0x02 barrel, 0x04 second barrel (no in-range bit:
                the tablet stops reporting when the pen leaves)
        [2-3] X bits 0-15   [4-5] Y bits 0-15   [6-7] pressure
        [8] X bits 16-23    [9] Y bits 16-23
        [10] X tilt, [11] Y tilt: signed degrees (-60..60), Y pointing up
"""

from __future__ import annotations

from drivers.raw import AxisRanges, RawPenFrame

__all__ = [
    "UCLogicV1Parser",
    "UCLogicV2Parser",
    "ranges_from_v1_parameters",
    "ranges_from_v2_parameters",
]

V1_PEN_REPORT_ID = 0x07
V2_PEN_REPORT_ID = 0x08
V1_PARAMETERS_STRING = 100
V2_PARAMETERS_STRING = 200


def _millimetres(maximum: int, resolution: int) -> float | None:
    return maximum / resolution * 25.4 if resolution else None


def _ranges_from_parameters(parameters: bytes, version: int, coordinate_bytes: int) -> AxisRanges:
    """The ranges of a v1 or v2 parameter block; both have pressure at 8 and resolution at 10."""
    if len(parameters) < 12:
        raise ValueError(f"UC-Logic v{version} parameters need 12 bytes, got {len(parameters)}")
    x_max = int.from_bytes(parameters[2 : 2 + coordinate_bytes], "little")
    y_max = int.from_bytes(parameters[2 + coordinate_bytes : 2 + 2 * coordinate_bytes], "little")
    resolution = int.from_bytes(parameters[10:12], "little")
    return AxisRanges(
        x_min=0,
        x_max=x_max,
        y_min=0,
        y_max=y_max,
        pressure_max=int.from_bytes(parameters[8:10], "little"),
        width_mm=_millimetres(x_max, resolution),
        height_mm=_millimetres(y_max, resolution),
    )


def ranges_from_v1_parameters(parameters: bytes) -> AxisRanges:
    """Ranges from the raw v1 string descriptor (12+ bytes, 16-bit maxima); ValueError if short."""
    return _ranges_from_parameters(parameters, 1, 2)


def ranges_from_v2_parameters(parameters: bytes) -> AxisRanges:
    """Ranges from the raw v2 string descriptor (12+ bytes, 24-bit maxima); ValueError if short."""
    return _ranges_from_parameters(parameters, 2, 3)


class UCLogicV1Parser:
    """Decodes v1 pen reports (id 0x07, in-range bit inverted)."""

    report_ids = frozenset({V1_PEN_REPORT_ID})

    def __init__(self, ranges: AxisRanges) -> None:
        self.ranges = ranges

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 8 or report[0] != V1_PEN_REPORT_ID:
            return None
        status = report[1]
        in_range = not status & 0x40
        return RawPenFrame(
            time=time,
            x=report[2] | report[3] << 8,
            y=report[4] | report[5] << 8,
            pressure=report[6] | report[7] << 8,
            tip_down=bool(in_range and status & 0x01),
            in_range=in_range,
            buttons=(status >> 1) & 0x3,
        )


class UCLogicV2Parser:
    """Decodes v2 high-resolution pen reports (id 0x08, wire byte order)."""

    report_ids = frozenset({V2_PEN_REPORT_ID})

    def __init__(self, ranges: AxisRanges) -> None:
        self.ranges = ranges

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 12 or report[0] != V2_PEN_REPORT_ID:
            return None
        status = report[1]
        tilt_x = report[10] - 256 if report[10] & 0x80 else report[10]
        tilt_y = report[11] - 256 if report[11] & 0x80 else report[11]
        return RawPenFrame(
            time=time,
            x=report[2] | report[3] << 8 | report[8] << 16,
            y=report[4] | report[5] << 8 | report[9] << 16,
            pressure=report[6] | report[7] << 8,
            tip_down=bool(status & 0x01),
            in_range=True,
            tilt_x=float(tilt_x),
            tilt_y=float(-tilt_y),  # the tablet's Y tilt points up; ours, like Y, down
            buttons=(status >> 1) & 0x3,
        )
