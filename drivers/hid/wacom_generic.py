"""Wacom's current report format: pen report 0x10 described on Wacom's vendor usage page.

What it is for: Wacom tablets since about 2017 (Intuos CTL-4100/6100
056a:0374-0379, Intuos Pro 2 PTH-660/860 0357/0358, Cintiq 16/22/Pro, One by
Wacom 2) describe their pen in the report descriptor, but on the vendor page
0xFF0D rather than the Digitizers page. The Linux kernel's ``wacom`` driver
(HID_GENERIC type, ``wacom_equivalent_usage`` in ``drivers/hid/wacom_wac.c``)
reads them by mapping each vendor usage to its standard equivalent; over
Bluetooth the same tablets send the INTUOSP2_BT / INTUOSHT3_BT packets, whose
USB counterpart is this report. This module does that mapping and hands the
result to the generic digitizer parser. It must not open devices.

The mapping (a vendor usage ``0xFF0D_SSUU``: sub-page ``SS``, usage ``UU``)::

    SS = 0x00            -> Digitizers page 0x0D, usage UU
                            (0xFF0D0002 Pen, 0xFF0D0042 Tip Switch,
                             0xFF0D0030 Tip Pressure, 0xFF0D0032 In Range,
                             0xFF0D0044 Barrel Switch, 0xFF0D003C Invert ...)
    SS = 0x01            -> Generic Desktop 0x01, usage UU (0xFF0D0130 X, 0131 Y)
    SS = 0x04, 09, 0D, 10 and Wacom's own usages (serial, tool type, distance,
                            touch ring, sequence number) stay vendor usages

The pen report is report id 0x10 (the kernel's ``WACOM_REPORT_INTUOS_PEN``):
tip, barrel switches, invert/eraser and in range as bits, X and Y, pressure,
tilt, then Wacom's serial, tool type and distance; where each field sits and
how wide it is comes from the descriptor, so no layout is assumed here.
"""

from __future__ import annotations

import dataclasses

from drivers.hid.descriptor import ReportDescriptor, parse_report_descriptor
from drivers.hid.digitizer import DigitizerParser

__all__ = ["WACOM_VENDOR_PAGE", "equivalent_descriptor", "equivalent_usage", "wacom_generic"]

#: Wacom's vendor usage page for its digitizer.
WACOM_VENDOR_PAGE = 0xFF0D

_KEPT_SUBPAGES = frozenset({0x04, 0x09, 0x0D, 0x10})


def equivalent_usage(usage: int) -> int:
    """The standard usage a Wacom vendor usage stands for (others unchanged)."""
    if usage >> 16 != WACOM_VENDOR_PAGE:
        return usage
    subpage, subusage = (usage >> 8) & 0xFF, usage & 0xFF
    if subpage in _KEPT_SUBPAGES:
        return usage
    return ((subpage or 0x0D) << 16) | subusage


def equivalent_descriptor(descriptor: ReportDescriptor) -> ReportDescriptor:
    """``descriptor`` with each field's and collection's usage mapped (:func:`equivalent_usage`)."""
    fields = tuple(
        dataclasses.replace(f, usages=tuple(equivalent_usage(u) for u in f.usages))
        for f in descriptor.fields
    )
    collections = tuple(
        dataclasses.replace(c, usage=equivalent_usage(c.usage)) for c in descriptor.collections
    )
    return dataclasses.replace(descriptor, fields=fields, collections=collections)


def wacom_generic(descriptor: bytes) -> DigitizerParser:
    """The generic digitizer parser over the mapped descriptor.

    Raises :class:`~drivers.hid.descriptor.DescriptorError` or
    :class:`~drivers.hid.digitizer.NoPenFound` like the generic parser.
    """
    return DigitizerParser(equivalent_descriptor(parse_report_descriptor(descriptor)))
