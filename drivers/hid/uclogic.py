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
        a report whose byte 1 has 0x40 set is the frame (pad buttons, dial),
        not the pen: None

XP-Pen / UGEE "v2" tablets (the kernel's ``uclogic_params_ugee_v2_init``;
OpenTabletDriver's XP-Pen parsers read the same bytes) are switched by the
output report ``02 b0 04 00 00 00 00 00 00 00``; string descriptor 100 then
holds their parameters::

    string descriptor 100 (UGEE v2), bytes after the 2-byte header:
        [2-3] X maximum   [4-5] Y maximum   [6] frame buttons  [7] frame type
        [8-9] pressure maximum   [10-11] resolution (units per inch)

    XP-Pen pen report, id 0x02, 8, 10 or 12 bytes (:class:`UGEEV2Parser`; also
    the older XP-Pen tablets switched by ``02 b0 02``):
        byte 1: 0xC0 exactly: the pen left; 0x10 set: a frame report (None);
                0x01 tip, 0x02 barrel, 0x04 second barrel, 0x08 eraser
        [2-3] X   [4-5] Y   [6-7] pressure, little-endian
        [8] X tilt, [9] Y tilt: signed degrees (10 bytes and more)
        12-byte reports: [10] X bits 16-23, [11] Y bits 16-23

Tablets without a profile (:func:`probe_parameters`): as hid-uclogic does,
the probe reads string descriptor 200 (v2: Huion, Gaomon), then 100 (v1, or
UGEE v2 after its switch report), and takes the tablet's maxima and pressure
levels from the answer; the parser follows from which one answered.
"""

from __future__ import annotations

from collections.abc import Callable

from drivers.raw import AxisRanges, RawPenFrame

__all__ = [
    "UCLOGIC_VENDOR_IDS",
    "UGEE_V2_SWITCH_REPORT",
    "UCLogicV1Parser",
    "UCLogicV2Parser",
    "UGEEV2Parser",
    "probe_parameters",
    "ranges_from_ugee_v2_parameters",
    "ranges_from_v1_parameters",
    "ranges_from_v2_parameters",
]

V1_PEN_REPORT_ID = 0x07
V2_PEN_REPORT_ID = 0x08
UGEE_V2_PEN_REPORT_ID = 0x02
V1_PARAMETERS_STRING = 100
V2_PARAMETERS_STRING = 200
#: The output report that switches a UGEE v2 (XP-Pen) tablet to its full mode.
UGEE_V2_SWITCH_REPORT = bytes([0x02, 0xB0, 0x04, 0, 0, 0, 0, 0, 0, 0])
#: USB vendor ids of UC-Logic chipsets: UC-Logic/Turcom, Huion (and Gaomon), XP-Pen/UGEE.
UCLOGIC_VENDOR_IDS = frozenset({0x5543, 0x256C, 0x28BD})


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


def ranges_from_ugee_v2_parameters(parameters: bytes) -> AxisRanges:
    """Ranges from the raw UGEE v2 string descriptor 100 (12+ bytes); ValueError if unusable."""
    if len(parameters) < 12:
        raise ValueError(f"UGEE v2 parameters need 12 bytes, got {len(parameters)}")
    ranges = _ranges_from_parameters(parameters, 2, 2)
    if not int.from_bytes(parameters[10:12], "little"):
        raise ValueError("UGEE v2 parameters give resolution 0")
    return ranges


def string_bytes(text: object) -> bytes:
    """A string descriptor as hidapi returns it (text), back to the raw block with its header.

    USB string descriptors are UTF-16LE after a 2-byte header (length, type 3).
    """
    body = str(text).encode("utf-16-le", "surrogatepass")
    return bytes([min(len(body) + 2, 255), 0x03]) + body


def probe_parameters(device: object, vendor_id: int) -> tuple[str, AxisRanges] | None:
    """Do what hid-uclogic does for a tablet with no profile: read its parameters.

    ``device`` is an opened hidapi device (``get_indexed_string``, ``write``).
    An XP-Pen / UGEE tablet (vendor 0x28bd) gets the UGEE v2 switch report and
    string descriptor 100 read as UGEE v2 parameters; others string 200 (v2),
    then string 100 (v1). Returns the parser name and the ranges the tablet
    declared, or None when no block is usable (not a UC-Logic tablet, or a
    backend that cannot read strings, such as hidraw).
    """
    read = getattr(device, "get_indexed_string", None)
    if read is None:
        return None

    def block(index: int) -> bytes | None:
        try:
            text = read(index)
        except (OSError, ValueError):
            return None
        return string_bytes(text) if text else None

    attempts: list[tuple[str, int, Callable[[bytes], AxisRanges]]]
    if vendor_id == 0x28BD:
        write = getattr(device, "write", None)
        if write is None:
            return None
        try:
            write(UGEE_V2_SWITCH_REPORT)
        except (OSError, ValueError):
            return None
        attempts = [("ugee-v2", V1_PARAMETERS_STRING, ranges_from_ugee_v2_parameters)]
    else:
        attempts = [
            ("uclogic-v2", V2_PARAMETERS_STRING, ranges_from_v2_parameters),
            ("uclogic-v1", V1_PARAMETERS_STRING, ranges_from_v1_parameters),
        ]
    for name, index, reader in attempts:
        raw = block(index)
        if raw is None:
            continue
        try:
            ranges = reader(raw)
        except ValueError:
            continue
        if ranges.x_max and ranges.y_max and ranges.pressure_max:
            return name, ranges
    return None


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
        if status & 0x40:
            return None  # the frame (pad buttons, dial), not the pen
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


class UGEEV2Parser:
    """Decodes UGEE v2 (XP-Pen) pen reports (id 0x02); see the module docstring."""

    report_ids = frozenset({UGEE_V2_PEN_REPORT_ID})

    def __init__(self, ranges: AxisRanges) -> None:
        self.ranges = ranges
        self._x = 0
        self._y = 0

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 8 or report[0] != UGEE_V2_PEN_REPORT_ID:
            return None
        status = report[1]
        if status == 0xC0:  # the pen left
            return RawPenFrame(
                time=time, x=self._x, y=self._y, pressure=0, tip_down=False, in_range=False
            )
        if status & 0x10:
            return None  # a frame report (pad buttons, dial)
        x = report[2] | report[3] << 8
        y = report[4] | report[5] << 8
        if len(report) >= 12:
            x |= report[10] << 16
            y |= report[11] << 16
        self._x, self._y = x, y
        tilt_x = tilt_y = None
        if len(report) >= 10:
            tilt_x = float(report[8] - 256 if report[8] & 0x80 else report[8])
            tilt_y = float(report[9] - 256 if report[9] & 0x80 else report[9])
        return RawPenFrame(
            time=time,
            x=x,
            y=y,
            pressure=report[6] | report[7] << 8,
            tip_down=bool(status & 0x01),
            in_range=True,
            tilt_x=tilt_x,
            tilt_y=tilt_y,
            buttons=(status >> 1) & 0x3,
            eraser=bool(status & 0x08),
        )
