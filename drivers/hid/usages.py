"""HID usage tables as data: the pages and usages the pen decoders look for.

Source: *HID Usage Tables for USB*, version 1.12 and later (usb.org): page 0x01
Generic Desktop (section 4), page 0x09 Button, page 0x0D Digitizers (section
16). Only the usages this project reads, prints or tests are listed; unknown
ones are shown as hexadecimal by :func:`usage_name`.

A usage is handled everywhere as an *extended usage*: a 32-bit number with the
usage page in the high 16 bits and the usage id in the low 16 bits (HID 1.11,
section 6.2.2.8, "Usage"). :func:`usage` builds one from names, so code reads
``usage("Digitizers", "Tip Switch")`` instead of a magic ``0x000D0042``.

This module is data only: no parsing, no devices.
"""

from __future__ import annotations

from types import MappingProxyType

__all__ = ["PAGES", "USAGES", "page_name", "usage", "usage_name"]

#: Usage page id -> page name.
PAGES: MappingProxyType[int, str] = MappingProxyType(
    {
        0x01: "Generic Desktop",
        0x09: "Button",
        0x0D: "Digitizers",
        0xFF00: "Vendor Defined 0xFF00",
    }
)

#: Page name -> {usage name -> usage id}.
USAGES: MappingProxyType[str, MappingProxyType[str, int]] = MappingProxyType(
    {
        "Generic Desktop": MappingProxyType(
            {
                "Pointer": 0x01,
                "Mouse": 0x02,
                "X": 0x30,
                "Y": 0x31,
                "Z": 0x32,
                "Wheel": 0x38,
            }
        ),
        "Digitizers": MappingProxyType(
            {
                "Digitizer": 0x01,
                "Pen": 0x02,
                "Light Pen": 0x03,
                "Touch Screen": 0x04,
                "Touch Pad": 0x05,
                "Stylus": 0x20,
                "Puck": 0x21,
                "Finger": 0x22,
                "Device Settings": 0x23,
                "Tip Pressure": 0x30,
                "Barrel Pressure": 0x31,
                "In Range": 0x32,
                "Touch": 0x33,
                "Untouch": 0x34,
                "Tap": 0x35,
                "Quality": 0x36,
                "Data Valid": 0x37,
                "Transducer Index": 0x38,
                "Tablet Function Keys": 0x39,
                "Program Change Keys": 0x3A,
                "Battery Strength": 0x3B,
                "Invert": 0x3C,
                "X Tilt": 0x3D,
                "Y Tilt": 0x3E,
                "Azimuth": 0x3F,
                "Altitude": 0x40,
                "Twist": 0x41,
                "Tip Switch": 0x42,
                "Secondary Tip Switch": 0x43,
                "Barrel Switch": 0x44,
                "Eraser": 0x45,
                "Tablet Pick": 0x46,
                "Confidence": 0x47,
                "Width": 0x48,
                "Height": 0x49,
                "Contact Identifier": 0x51,
                "Device Mode": 0x52,
                "Device Identifier": 0x53,
                "Contact Count": 0x54,
                "Contact Count Maximum": 0x55,
                "Scan Time": 0x56,
                "Secondary Barrel Switch": 0x5A,
                "Transducer Serial Number": 0x5B,
            }
        ),
    }
)

_PAGE_IDS = {name: page for page, name in PAGES.items()}
_NAMES = {
    (_PAGE_IDS[page_label] << 16) | usage_id: name
    for page_label, table in USAGES.items()
    for name, usage_id in table.items()
}


def usage(page: str, name: str) -> int:
    """The extended usage (page << 16 | id) of a named usage; KeyError if unknown."""
    return (_PAGE_IDS[page] << 16) | USAGES[page][name]


def page_name(page: int) -> str:
    if page in PAGES:
        return PAGES[page]
    if page >= 0xFF00:
        return f"Vendor Defined 0x{page:04X}"
    return f"0x{page:04X}"


def usage_name(extended_usage: int) -> str:
    """``Page / Name`` for a known usage, else hexadecimal (``Page / 0x0042``)."""
    page = extended_usage >> 16
    if page == 0x09:
        return f"Button / {extended_usage & 0xFFFF}"
    name = _NAMES.get(extended_usage)
    return f"{page_name(page)} / {name if name else hex(extended_usage & 0xFFFF)}"
