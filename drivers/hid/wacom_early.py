"""Wacom's early and display report formats: Graphire/Bamboo Fun (WACOM_MO), the Bluetooth
Graphire, DTU/DTUS pen displays, PL, PTU and PenPartner.

What it is for: like :mod:`drivers.hid.wacom`, these tablets describe their pen
as opaque vendor bytes; these decoders know the byte layouts. They must not
open devices; the ranges come from the tablet's profile. Layouts as the Linux
kernel's ``drivers/hid/wacom_wac.c`` reads them (``wacom_graphire_irq``,
``wacom_dtu_irq``, ``wacom_dtus_irq``, ``wacom_pl_irq``, ``wacom_ptu_irq``,
``wacom_penpartner_irq``); little-endian unless said otherwise.

**Graphire format** (:class:`GraphireParser`; kernel types GRAPHIRE, WACOM_G4,
WACOM_MO: Graphire 1-4, Volito, PenStation, Bamboo Fun and Bamboo MTE-450;
report id 0x02, 8 bytes, 9 for WACOM_MO)::

    byte 1   0x80 in proximity; bits 5-6 tool: 0 pen, 1 eraser, 2 and 3 mouse;
             0x01 tip, 0x02 barrel switch, 0x04 second barrel switch
    byte 2-3 X          byte 4-5 Y
    byte 6   pressure bits 0-7    byte 7 bits 0-1: pressure bits 8-9
             (byte 7's upper bits and byte 8 are the pad's buttons and wheel)

**Bluetooth Graphire** (:class:`GraphireBluetoothParser`; GRAPHIRE_BT,
056a:0081; report id 0x03): as above, but pressure bit 8 is byte 1's 0x08.

**DTU format** (:class:`DTUParser`; DTU: DTU-710, DTF-720, DTU-2231,
DTU-1631...; report id 0x02, 8 bytes)::

    byte 1   0x20 in proximity; 0x0C eraser end (on entering); 0x01 or 0x04 tip,
             0x02 barrel switch, 0x10 second barrel switch
    byte 2-3 X   byte 4-5 Y   byte 6 pressure bits 0-7, byte 7 bit 0: bit 8

**DTUS format** (:class:`DTUSParser`; DTUS, DTUSX: DTU-1031, DTU-1141,
DTH-1152...; report id 0x11, 11 bytes; id 0x15 is the pad)::

    byte 1   0x80 in proximity; bits 3-4 tool (1 eraser, 2 pen);
             0x20 barrel switch, 0x40 second barrel switch;
             bits 0-1: pressure bits 8-9
    byte 2   pressure bits 0-7
    byte 3-4 X, big-endian    byte 5-6 Y, big-endian
    tip down while pressure > 10 (the kernel's threshold)

**PL format** (:class:`PLParser`; PL: Cintiq PL-400..PL-720 and DTF; report id
0x02)::

    byte 1   0x40 in proximity; bits 0-1: X bits 14-15
    byte 2   X bits 7-13     byte 3 X bits 0-6
    byte 4   0x08 tip, 0x10 barrel, 0x20 second barrel (or eraser),
             0x04 pressure bit 0, 0x40 pressure bit 0 for 512 levels,
             bits 0-1: Y bits 14-15
    byte 5   Y bits 7-13     byte 6 Y bits 0-6
    byte 7   pressure (signed, centred on half the maximum)

**PTU format** (:class:`PTUParser`; PTU-600; report id 0x02)::

    byte 1   0x20 in proximity, 0x04 eraser; tip 0x01 (pen) or 0x08 (eraser);
             0x02 barrel, 0x10 second barrel
    byte 2-3 X   byte 4-5 Y   byte 6-7 pressure

**PenPartner format** (:class:`PenPartnerParser`; report id 0x01 or 0x02)::

    byte 1-2 X   byte 3-4 Y
    byte 5   id 1: 0x80 in proximity, 0x20 eraser, 0x40 barrel;
             id 2: 0x20 tip lifted, 0x40 barrel
    byte 6   pressure, signed (-127 lifted); pressure = byte6 + 127

Mouse (puck) packets and pad reports give None: they are not the pen.
"""

from __future__ import annotations

from drivers.raw import AxisRanges, RawPenFrame

__all__ = [
    "DTUParser",
    "DTUSParser",
    "GraphireBluetoothParser",
    "GraphireParser",
    "PLParser",
    "PTUParser",
    "PenPartnerParser",
]

#: The kernel's tip threshold for formats whose tip is a pressure level.
TIP_THRESHOLD = 10


def _signed8(value: int) -> int:
    return value - 256 if value & 0x80 else value


class _PenState:
    """The last position and whether the pen has given one since it came in range."""

    ranges: AxisRanges

    def __init__(self, ranges: AxisRanges) -> None:
        self.ranges = ranges
        self._in = False
        self._x = 0
        self._y = 0

    def _out(self, time: float) -> RawPenFrame | None:
        """The frame for "the pen left" (once), else None."""
        if not self._in:
            return None
        self._in = False
        return RawPenFrame(
            time=time, x=self._x, y=self._y, pressure=0, tip_down=False, in_range=False
        )

    def _pen(
        self, time: float, x: int, y: int, pressure: int, tip: bool, buttons: int, eraser: bool
    ) -> RawPenFrame:
        self._in, self._x, self._y = True, x, y
        return RawPenFrame(
            time=time,
            x=x,
            y=y,
            pressure=pressure,
            tip_down=tip,
            in_range=True,
            buttons=buttons,
            eraser=eraser,
        )


class GraphireParser(_PenState):
    """Decodes the Graphire / WACOM_MO format (``wacom_graphire_irq``); see the module docstring."""

    report_ids = frozenset({0x02})
    _LENGTH = 8

    def _pressure(self, report: bytes) -> int:
        return report[6] | (report[7] & 0x03) << 8

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < self._LENGTH or report[0] not in self.report_ids:
            return None
        status = report[1]
        if not status & 0x80:
            return self._out(time)
        tool = (status >> 5) & 3
        if tool >= 2:  # a mouse (puck): not the pen
            return self._out(time)
        return self._pen(
            time,
            report[2] | report[3] << 8,
            report[4] | report[5] << 8,
            self._pressure(report),
            bool(status & 0x01),
            (status >> 1) & 0x3,
            tool == 1,
        )


class GraphireBluetoothParser(GraphireParser):
    """The Bluetooth Graphire (GRAPHIRE_BT): report id 0x03, pressure bit 8 in byte 1."""

    report_ids = frozenset({0x03})

    def _pressure(self, report: bytes) -> int:
        return report[6] | (report[1] & 0x08) << 5


class DTUParser(_PenState):
    """Decodes the DTU format (``wacom_dtu_irq``); see the module docstring."""

    report_ids = frozenset({0x02})

    def __init__(self, ranges: AxisRanges) -> None:
        super().__init__(ranges)
        self._eraser = False

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 8 or report[0] not in self.report_ids:
            return None
        status = report[1]
        if not status & 0x20:
            return self._out(time)
        if not self._in:
            self._eraser = bool(status & 0x0C)  # the tool is chosen on entering
        buttons = (1 if status & 0x02 else 0) | (2 if status & 0x10 else 0)
        return self._pen(
            time,
            report[2] | report[3] << 8,
            report[4] | report[5] << 8,
            (report[7] & 0x01) << 8 | report[6],
            bool(status & 0x05),
            buttons,
            self._eraser,
        )


class DTUSParser(_PenState):
    """Decodes the DTUS format (``wacom_dtus_irq``); see the module docstring."""

    report_ids = frozenset({0x11})

    def __init__(self, ranges: AxisRanges) -> None:
        super().__init__(ranges)
        self._eraser = False

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 7 or report[0] not in self.report_ids:
            return None
        status = report[1]
        if not status & 0x80:
            return self._out(time)
        tool = (status >> 3) & 3
        if tool in (1, 2):
            self._eraser = tool == 1
        pressure = (status & 0x03) << 8 | report[2]
        buttons = (1 if status & 0x20 else 0) | (2 if status & 0x40 else 0)
        return self._pen(
            time,
            report[3] << 8 | report[4],
            report[5] << 8 | report[6],
            pressure,
            pressure > TIP_THRESHOLD,
            buttons,
            self._eraser,
        )


class PLParser(_PenState):
    """Decodes the PL format (``wacom_pl_irq``); see the module docstring."""

    report_ids = frozenset({0x02})

    def __init__(self, ranges: AxisRanges) -> None:
        super().__init__(ranges)
        self._eraser: bool | None = None

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 8 or report[0] not in self.report_ids:
            return None
        status, switches = report[1], report[4]
        if not status & 0x40:
            self._eraser = None
            return self._out(time)
        if self._eraser is None:
            self._eraser = bool(report[0] & 0x10 or switches & 0x20)
        elif self._eraser and not switches & 0x20:
            self._eraser = False  # mis-detected: the kernel lets the pen in
        pressure = _signed8(((report[7] << 1) & 0xFF) | (switches >> 2) & 1)
        if self.ranges.pressure_max > 255:
            pressure = pressure << 1 | (switches >> 6) & 1
        pressure += (self.ranges.pressure_max + 1) // 2
        second = 2 if (not self._eraser and switches & 0x20) else 0
        return self._pen(
            time,
            report[3] | report[2] << 7 | (status & 0x03) << 14,
            report[6] | report[5] << 7 | (switches & 0x03) << 14,
            max(0, pressure),
            bool(switches & 0x08),
            (1 if switches & 0x10 else 0) | second,
            self._eraser,
        )


class PTUParser(_PenState):
    """Decodes the PTU format (``wacom_ptu_irq``); see the module docstring."""

    report_ids = frozenset({0x02})

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 8 or report[0] not in self.report_ids:
            return None
        status = report[1]
        if not status & 0x20:
            return self._out(time)
        eraser = bool(status & 0x04)
        tip = bool(status & 0x08) if eraser else bool(status & 0x01)
        return self._pen(
            time,
            report[2] | report[3] << 8,
            report[4] | report[5] << 8,
            report[6] | report[7] << 8,
            tip,
            (1 if status & 0x02 else 0) | (2 if status & 0x10 else 0),
            eraser,
        )


class PenPartnerParser(_PenState):
    """Decodes the PenPartner format (``wacom_penpartner_irq``); see the module docstring."""

    report_ids = frozenset({0x01, 0x02})

    def decode(self, report: bytes, time: float) -> RawPenFrame | None:
        if len(report) < 7 or report[0] not in self.report_ids:
            return None
        flags, level = report[5], _signed8(report[6])
        if report[0] == 1:
            if not flags & 0x80:
                return self._out(time)
            eraser, tip = bool(flags & 0x20), level > -127
        else:
            eraser, tip = False, level > -80 and not flags & 0x20
        return self._pen(
            time,
            report[1] | report[2] << 8,
            report[3] | report[4] << 8,
            level + 127,
            tip,
            1 if flags & 0x40 else 0,
            eraser,
        )
