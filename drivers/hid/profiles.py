"""Tablet profiles: one TOML file per tablet model, in the manner of OpenTabletDriver.

What it is for: a HID tablet whose reports need a vendor parser (or an
initialisation to switch it into its full mode) is described by
``drivers/data/tablets/<vendor>/<model>.toml`` (package
data, found through :mod:`drivers.datafiles`); this module loads and validates
those files. It must not open devices or decode reports.

Keys of a profile (all required unless a default is given)::

    name               = "Wacom Intuos S (CTL-480)"   # shown by `devices`
    vendor_id          = 0x056a                        # USB ids
    product_id         = 0x030e
    interface          = 0          # USB interface number of the pen
    report_length      = 10         # bytes of one pen report, id included
    parser             = "wacom-bamboo"   # a name in drivers.hid.parsers.PARSERS
    report_ids         = [2]        # pen report ids the parser reads
    max_x              = 15200      # digitizer size in device units
    max_y              = 9500
    width_mm           = 152.0      # and in millimetres
    height_mm          = 95.0
    pressure_max       = 1023
    init_feature_reports = ["0202"] # hex, sent in order at start (default [])
    init_output_reports  = []       # hex, sent in order at start (default [])
    init_strings       = []         # string descriptor indices to read at start
    prefer_descriptor  = false      # true: when the live report descriptor
                                    # declares a standard pen (the kernel's
                                    # driver rewrote it), use the generic parser
    verified           = "recording"  # "recording": checked against a recorded
                                    # device; "layout": from the documented
                                    # layout only (default "layout")
    notes              = ""

A problem raises :class:`ProfileError` naming the file and the key.
"""

from __future__ import annotations

import functools
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drivers.datafiles import TABLET_DIRECTORY
from drivers.raw import AxisRanges

__all__ = [
    "PROFILE_DIRECTORY",
    "ProfileError",
    "TabletProfile",
    "default_profiles",
    "find_profile",
    "load_profile",
    "load_profiles",
]

#: ``drivers/data/tablets`` of the installed package (or this checkout).
PROFILE_DIRECTORY = TABLET_DIRECTORY


class ProfileError(ValueError):
    """A tablet profile is malformed; the message names the file and key."""


@dataclass(frozen=True)
class TabletProfile:
    """One validated tablet profile (see the module docstring for the keys)."""

    name: str
    vendor: str
    vendor_id: int
    product_id: int
    interface: int
    report_length: int
    parser: str
    report_ids: tuple[int, ...]
    max_x: int
    max_y: int
    width_mm: float
    height_mm: float
    pressure_max: int
    init_feature_reports: tuple[bytes, ...] = ()
    init_output_reports: tuple[bytes, ...] = ()
    init_strings: tuple[int, ...] = ()
    prefer_descriptor: bool = False
    verified: str = "layout"
    notes: str = ""
    path: str = ""

    @property
    def key(self) -> tuple[int, int, int]:
        return (self.vendor_id, self.product_id, self.interface)

    @property
    def ranges(self) -> AxisRanges:
        return AxisRanges(
            x_min=0,
            x_max=self.max_x,
            y_min=0,
            y_max=self.max_y,
            pressure_max=self.pressure_max,
            width_mm=self.width_mm,
            height_mm=self.height_mm,
        )


_INTEGER_RANGES = {
    "vendor_id": (0, 0xFFFF),
    "product_id": (0, 0xFFFF),
    "interface": (0, 255),
    "report_length": (1, 1024),
    "max_x": (1, 1 << 24),
    "max_y": (1, 1 << 24),
    "pressure_max": (1, 65535),
}
_FLOAT_RANGES = {"width_mm": (1.0, 2000.0), "height_mm": (1.0, 2000.0)}
_OPTIONAL = {
    "init_feature_reports",
    "init_output_reports",
    "init_strings",
    "prefer_descriptor",
    "verified",
    "notes",
}
_REQUIRED = {"name", "parser", "report_ids", *_INTEGER_RANGES, *_FLOAT_RANGES}


def _fail(path: Path, key: str, message: str) -> ProfileError:
    return ProfileError(f"{path}: {key}: {message}")


def _hex_reports(path: Path, key: str, value: Any) -> tuple[bytes, ...]:
    if not isinstance(value, list) or not all(isinstance(item, str) for item in value):
        raise _fail(path, key, "must be a list of hex strings")
    reports = []
    for item in value:
        try:
            data = bytes.fromhex(item)
        except ValueError as error:
            raise _fail(path, key, f"{item!r} is not hex") from error
        if not 1 <= len(data) <= 1024:
            raise _fail(path, key, f"{item!r} must be 1..1024 bytes")
        reports.append(data)
    return tuple(reports)


def load_profile(path: Path) -> TabletProfile:
    """Load and validate one profile file."""
    from drivers.hid.parsers import PARSERS

    try:
        with path.open("rb") as handle:
            table = tomllib.load(handle)
    except OSError as error:
        raise ProfileError(f"{path}: cannot read: {error.strerror or error}") from error
    except tomllib.TOMLDecodeError as error:
        raise ProfileError(f"{path}: not valid TOML: {error}") from error
    unknown = set(table) - _REQUIRED - _OPTIONAL
    if unknown:
        raise _fail(path, sorted(unknown)[0], "unknown key")
    missing = _REQUIRED - set(table)
    if missing:
        raise _fail(path, sorted(missing)[0], "missing")
    for key, (low, high) in _INTEGER_RANGES.items():
        value = table[key]
        if not isinstance(value, int) or isinstance(value, bool) or not low <= value <= high:
            raise _fail(path, key, f"must be an integer in {low}..{high}, got {value!r}")
    for key, (low_float, high_float) in _FLOAT_RANGES.items():
        value = table[key]
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise _fail(path, key, f"must be a number, got {value!r}")
        if not low_float <= value <= high_float:
            raise _fail(path, key, f"must be in {low_float}..{high_float}, got {value!r}")
    name = table["name"]
    if not isinstance(name, str) or not name.strip():
        raise _fail(path, "name", "must be a non-empty string")
    parser = table["parser"]
    if parser not in PARSERS:
        raise _fail(path, "parser", f"unknown parser {parser!r} (known: {', '.join(PARSERS)})")
    report_ids = table["report_ids"]
    if (
        not isinstance(report_ids, list)
        or not report_ids
        or not all(isinstance(i, int) and 1 <= i <= 255 for i in report_ids)
    ):
        raise _fail(path, "report_ids", "must be a non-empty list of integers 1..255")
    init_strings = table.get("init_strings", [])
    if not isinstance(init_strings, list) or not all(
        isinstance(i, int) and 1 <= i <= 255 for i in init_strings
    ):
        raise _fail(path, "init_strings", "must be a list of string indices 1..255")
    prefer_descriptor = table.get("prefer_descriptor", False)
    if not isinstance(prefer_descriptor, bool):
        raise _fail(path, "prefer_descriptor", "must be true or false")
    verified = table.get("verified", "layout")
    if verified not in ("recording", "layout"):
        raise _fail(path, "verified", 'must be "recording" or "layout"')
    notes = table.get("notes", "")
    if not isinstance(notes, str):
        raise _fail(path, "notes", "must be a string")
    return TabletProfile(
        name=name,
        vendor=path.parent.name,
        vendor_id=table["vendor_id"],
        product_id=table["product_id"],
        interface=table["interface"],
        report_length=table["report_length"],
        parser=parser,
        report_ids=tuple(report_ids),
        max_x=table["max_x"],
        max_y=table["max_y"],
        width_mm=float(table["width_mm"]),
        height_mm=float(table["height_mm"]),
        pressure_max=table["pressure_max"],
        init_feature_reports=_hex_reports(
            path, "init_feature_reports", table.get("init_feature_reports", [])
        ),
        init_output_reports=_hex_reports(
            path, "init_output_reports", table.get("init_output_reports", [])
        ),
        init_strings=tuple(init_strings),
        prefer_descriptor=prefer_descriptor,
        verified=verified,
        notes=notes,
        path=str(path),
    )


def load_profiles(directory: Path | None = None) -> tuple[TabletProfile, ...]:
    """Every ``<vendor>/<model>.toml`` under ``directory`` (default: the checkout's).

    Raises :class:`ProfileError` for a malformed file or when two profiles
    claim the same (vendor id, product id, interface).
    """
    directory = PROFILE_DIRECTORY if directory is None else directory
    profiles: list[TabletProfile] = []
    claimed: dict[tuple[int, int, int], str] = {}
    for path in sorted(directory.glob("*/*.toml")):
        profile = load_profile(path)
        other = claimed.setdefault(profile.key, str(path))
        if other != str(path):
            raise ProfileError(
                f"{path}: claims {profile.vendor_id:04x}:{profile.product_id:04x} "
                f"interface {profile.interface}, already claimed by {other}"
            )
        profiles.append(profile)
    return tuple(profiles)


def find_profile(
    profiles: Iterable[TabletProfile], vendor_id: int, product_id: int, interface: int | None
) -> TabletProfile | None:
    """The profile for this device interface (any interface when ``interface`` is None)."""
    for profile in profiles:
        same_device = profile.vendor_id == vendor_id and profile.product_id == product_id
        if same_device and (interface is None or interface < 0 or profile.interface == interface):
            return profile
    return None


@functools.cache
def default_profiles() -> tuple[TabletProfile, ...]:
    """The checkout's profiles, loaded once."""
    return load_profiles()
