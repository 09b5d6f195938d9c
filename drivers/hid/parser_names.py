"""The names a tablet profile may give as its report parser (``parser = "wacom-intuos"``).

What it is for: the one list both sides agree on. :mod:`drivers.hid.profiles`
checks a profile's ``parser`` against :data:`PARSER_NAMES` while loading it, and
:mod:`drivers.hid.parsers` maps each of these names to a parser (it refuses to
import when its registry and this list differ). Neither needs the other for that, so the
profiles never import the parsers. Pure data: no imports.
"""

from __future__ import annotations

__all__ = ["DESCRIPTOR_PARSER_NAMES", "GENERIC_DIGITIZER", "PARSER_NAMES", "VENDOR_PARSER_NAMES"]

#: The name of the descriptor-driven standard HID digitizer parser.
GENERIC_DIGITIZER = "generic-digitizer"

#: Parsers of a fixed vendor report layout, built from the profile's ranges.
VENDOR_PARSER_NAMES: tuple[str, ...] = (
    "wacom-bamboo",
    "wacom-intuos",
    "wacom-graphire",
    "wacom-graphire-bt",
    "wacom-dtu",
    "wacom-dtus",
    "wacom-pl",
    "wacom-ptu",
    "wacom-penpartner",
    "uclogic-v1",
    "uclogic-v2",
    "ugee-v2",
)

#: Parsers built from the device's report descriptor.
DESCRIPTOR_PARSER_NAMES: tuple[str, ...] = (GENERIC_DIGITIZER, "wacom-generic")

#: Every name a profile may give, in the registry's order.
PARSER_NAMES: tuple[str, ...] = VENDOR_PARSER_NAMES + DESCRIPTOR_PARSER_NAMES
