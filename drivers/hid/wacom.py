"""Wacom vendor report formats: the pen reports of Bamboo/Intuos S and Intuos 3/4/5/Pro.

What it is for: Wacom's USB tablets describe their pen interface as a vendor
page (0xFF0D / 0xFF00) block of opaque bytes, so the generic digitizer parser
cannot read them; these decoders know the byte layouts. They must not open
devices; the ranges come from the tablet's profile (``config/tablets/wacom``).

Layouts, as the Linux kernel's ``drivers/hid/wacom_wac.c`` reads them
(``wacom_bpt_pen`` and ``wacom_intuos_inout`` / ``wacom_intuos_general``),
checked against the recordings in ``tests/data/hid``:

**Bamboo pen format** (:class:`BambooPenParser`; Bamboo Pen/Fun/Pen & Touch
CTL/CTH-4xx/6xx, Bamboo One, Bamboo Connect, Intuos PT/Pen S and M
CTL/CTH-480/680 including the Intuos S 056a:030e; 9- or 10-byte reports)::

    byte 0   report id 0x02
    byte 1   status: 0x80 in range, 0x40 in proximity (X/Y valid),
             0x20 ready (pressure and switches valid), 0x08 eraser end,
             0x04 second barrel switch, 0x02 barrel switch, 0x01 tip
    byte 2-3 X, little-endian          byte 4-5 Y, little-endian
    byte 6-7 pressure, little-endian   byte 8   distance (hover height)

**Intuos format** (:class:`IntuosPenParser`; Intuos3, Intuos4, Intuos5,
Intuos Pro PTH-x51, and their Cintiq relatives; 10-byte reports, id 0x02)::

    byte 1 & 0xFC == 0xC0   enter proximity: tool id
                            (byte2 << 4 | byte3 >> 4 | (byte7 & 0x0F) << 20
                             | (byte8 & 0xF0) << 12); erasers have bit 3 set
    byte 1 & 0xFE == 0x20   in range but out of proximity (no position)
    byte 1 & 0xFE == 0x80   leave proximity
    otherwise               a tool packet: type = (byte1 >> 1) & 0x0F
        X = byte2 << 9 | byte3 << 1 | (byte9 >> 1) & 1   (big-endian + 1 bit)
        Y = byte4 << 9 | byte5 << 1 | byte9 & 1
        types 0-3 (pen): pressure = byte6 << 3 | (byte7 & 0xC0) >> 5 | byte1 & 1
            (11 bits; halved when the tablet's maximum is 1023),
            tilt X = ((byte7 << 1) & 0x7E | byte8 >> 7) - 64,
            tilt Y = (byte8 & 0x7F) - 64 (about one degree a unit),
            0x02 barrel switch, 0x04 second barrel switch,
            tip down while pressure > 10 (the kernel's threshold)
        type 5: Art Pen rotation packet (position only)
        a mouse or lens cursor (puck; enter tool ids 0x007, 0x017, 0x094,
        0x09c, 0x806 and 0x006, 0x096, 0x097, as ``wacom_intuos_get_tool_type``
        names them): not the pen, None from enter to leave

The same packets come with report id 0x10 (the kernel's
``WACOM_REPORT_INTUOS_PEN``) on the Cintiq 27QHD, Companion 2 and DTK
families. Reports of other ids (pad buttons, touch, status 0xC0) give None.

A frame is ``in_range`` (a hovering pen the kiosk may show) only once a
position has been reported since the pen came into range, as the kernel
reports the tool only once it has had a position (``reporting_data``):
a Bamboo's first "in range, not in proximity" reports and an Intuos enter
packet carry no position, and would otherwise show the pen at (0, 0) or
where the last tool left.
"""

from __future__ import annotations

from drivers.raw import AxisRanges, RawPenFrame

__all__ = ["BambooPenParser", "IntuosPenParser"]

_PEN_REPORT_ID = 0x02
#: Tool ids of mice and lens cursors (the kernel's ``wacom_intuos_get_tool_type``).
_PUCK_TOOL_IDS = frozenset({0x007, 0x017, 0x094, 0x09C, 0x806, 0x006, 0x096, 0x097})


class BambooPenParser:
    """Decodes the Bamboo pen format (``wacom_bpt_pen``); see the module docstring."""

    report_ids = frozenset({_PEN_REPORT_ID})

    def __init__(self, ranges: AxisRanges) -> None:
        self.ranges = ranges
        self._x = 0
        self._y = 0
        self._position_known = False

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 9 or report[0] != _PEN_REPORT_ID:
            return None
        status = report[1]
        if status & 0x40:  # in proximity: the position is valid
            self._x = report[2] | report[3] << 8
            self._y = report[4] | report[5] << 8
            self._position_known = True
        in_range = bool(status & 0x80) and self._position_known
        if not status & 0x80:
            self._position_known = False  # out of range: the next entry starts afresh
        ready = status & 0x20
        pressure = (report[6] | report[7] << 8) if ready else 0
        return RawPenFrame(
            time=time,
            x=self._x,
            y=self._y,
            pressure=pressure,
            tip_down=bool(in_range and ready and status & 0x01),
            in_range=in_range,
            buttons=(status >> 1) & 0x3 if ready else 0,
            eraser=bool(status & 0x08),
        )


class IntuosPenParser:
    """Decodes the Intuos 3/4/5/Pro format (``wacom_intuos_*``); see the module docstring.

    Like the kernel it ignores tool packets until a tool has entered
    proximity (the enter packet names the tool, pen or eraser).
    """

    report_ids = frozenset({_PEN_REPORT_ID, 0x10})
    #: Pressure over which the tip counts as down (the kernel's ``t > 10``).
    TIP_THRESHOLD = 10

    def __init__(self, ranges: AxisRanges) -> None:
        self.ranges = ranges
        self._halve_pressure = ranges.pressure_max < 2047
        self._tool = 0
        self._x = 0
        self._y = 0
        self._pressure = 0
        self._tilt_x = 0.0
        self._tilt_y = 0.0
        self._buttons = 0
        self._position_known = False
        self._puck = False

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 10 or report[0] not in self.report_ids:
            return None
        status = report[1]
        if status & 0xFC == 0xC0:  # a tool enters proximity
            self._tool = (
                report[2] << 4
                | report[3] >> 4
                | (report[7] & 0x0F) << 20
                | (report[8] & 0xF0) << 12
            )
            self._position_known = False  # the enter packet carries no position
            # The kernel's tool id (wacom_intuos_inout) names mice and lens cursors.
            kernel_id = (
                report[2] << 4 | report[3] >> 4 | (report[7] & 0x0F) << 16 | (report[8] & 0xF0) << 8
            )
            self._puck = kernel_id in _PUCK_TOOL_IDS
            return None
        if status & 0xFE == 0x20:  # in range, out of proximity: hovering high
            self._pressure = 0
            if self._puck:
                return None
            return self._frame(time, in_range=self._position_known, tip_down=False)
        if status & 0xFE == 0x80:  # the tool leaves
            had_pen = self._tool and not self._puck
            self._tool = 0
            self._pressure = 0
            self._buttons = 0
            return self._frame(time, in_range=False, tip_down=False) if had_pen else None
        if not self._tool:
            return None  # no enter packet yet: the tool is unknown
        if self._puck:
            return None  # a mouse or lens cursor (puck), not the pen
        packet_type = (status >> 1) & 0x0F
        self._x = report[2] << 9 | report[3] << 1 | (report[9] >> 1) & 1
        self._y = report[4] << 9 | report[5] << 1 | report[9] & 1
        self._position_known = True
        if packet_type <= 3:  # the general pen packet
            pressure = report[6] << 3 | (report[7] & 0xC0) >> 5 | status & 1
            self._pressure = pressure >> 1 if self._halve_pressure else pressure
            self._tilt_x = float((((report[7] << 1) & 0x7E) | report[8] >> 7) - 64)
            self._tilt_y = float((report[8] & 0x7F) - 64)
            self._buttons = (status >> 1) & 0x3
        return self._frame(time, in_range=True, tip_down=self._pressure > self.TIP_THRESHOLD)

    def _frame(self, time: float, *, in_range: bool, tip_down: bool) -> RawPenFrame:
        return RawPenFrame(
            time=time,
            x=self._x,
            y=self._y,
            pressure=self._pressure,
            tip_down=tip_down,
            in_range=in_range,
            tilt_x=self._tilt_x,
            tilt_y=self._tilt_y,
            buttons=self._buttons,
            eraser=bool(self._tool & 0x8),
        )
