"""Tablet profiles: one TOML file per tablet model, in the manner of OpenTabletDriver.

What it is for: a HID tablet whose reports need a vendor parser (or an
initialisation to switch it into its full mode) is described by
``drivers/data/tablets/<vendor>/<model>.toml`` (package data, the same folder
as the checkout's ``config/tablets``); this module loads and validates those
files, and answers "which tablets does the HID layer know" (:func:`known_tablets`,
for ``motion-doodles tablets`` and udev rules). It must not open devices or
decode reports.

The schema is declared once, as the msgspec Struct :class:`ProfileFile` (types,
ranges and a description of every key); every file is checked against it.
Most files are generated from fact tables (``tools/tablet_facts``) by
``tools/generate_tablet_profiles.py``: a new model is a line of data. Keys::

    name               = "Wacom Intuos S (CTL-480)"   # shown by `devices`
    vendor_id          = 0x056a                        # USB ids
    product_id         = 0x030e
    interface          = 0          # USB interface number of the pen
    report_length      = 10         # bytes of one pen report, id included
    parser             = "wacom-bamboo"   # one of drivers.hid.parser_names.PARSER_NAMES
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
                                    # declares a standard pen, use the generic parser
    verified           = "recording"  # "recording": checked against a recorded
                                    # device; "layout": from the documented layout
    source             = "..."      # where the facts came from (default "")
    kernel_type        = "BAMBOO_PT"  # the Linux wacom driver's type (default "")
    models             = []         # other models sold under the same ids
    notes              = ""

A problem raises :class:`ProfileError` naming the file and the key.
"""

from __future__ import annotations

import functools
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import msgspec

from drivers.datafiles import TABLET_DIRECTORY
from drivers.hid.parser_names import PARSER_NAMES
from drivers.raw import AxisRanges

__all__ = [
    "PROFILE_DIRECTORY",
    "KnownTablet",
    "ProfileError",
    "ProfileFile",
    "TabletProfile",
    "default_profiles",
    "find_profile",
    "known_tablets",
    "load_profile",
    "load_profiles",
    "not_a_pen_tablet",
]

#: ``drivers/data/tablets`` (the checkout's ``config/tablets``).
PROFILE_DIRECTORY = TABLET_DIRECTORY


class ProfileError(ValueError):
    """A tablet profile is malformed; the message names the file and key."""


_UsbId = Annotated[int, msgspec.Meta(ge=0, le=0xFFFF, description="a USB id (16 bits)")]
_Units = Annotated[int, msgspec.Meta(ge=1, le=1 << 24, description="device units")]
_Millimetres = Annotated[float, msgspec.Meta(ge=1.0, le=2000.0, description="millimetres")]
_ReportId = Annotated[int, msgspec.Meta(ge=1, le=255)]
_StringIndex = Annotated[int, msgspec.Meta(ge=1, le=255)]
_HexReport = Annotated[
    str,
    msgspec.Meta(
        pattern="^([0-9a-fA-F]{2}){1,1024}$",
        description="one report in hex, report id first (1..1024 bytes)",
    ),
]


class ProfileFile(msgspec.Struct, forbid_unknown_fields=True, frozen=True, kw_only=True):
    """The keys of one profile file, with their types and ranges (the schema)."""

    name: Annotated[str, msgspec.Meta(min_length=1, description="shown by `devices`")]
    vendor_id: _UsbId
    product_id: _UsbId
    interface: Annotated[int, msgspec.Meta(ge=0, le=255, description="USB interface of the pen")]
    report_length: Annotated[
        int, msgspec.Meta(ge=1, le=1024, description="bytes of one pen report, id included")
    ]
    parser: Annotated[str, msgspec.Meta(description="one of drivers.hid.parser_names.PARSER_NAMES")]
    report_ids: Annotated[
        list[_ReportId], msgspec.Meta(min_length=1, description="pen report ids it reads")
    ]
    max_x: _Units
    max_y: _Units
    width_mm: _Millimetres
    height_mm: _Millimetres
    pressure_max: Annotated[int, msgspec.Meta(ge=1, le=65535, description="pressure levels - 1")]
    init_feature_reports: list[_HexReport] = []
    init_output_reports: list[_HexReport] = []
    init_strings: list[_StringIndex] = []
    prefer_descriptor: bool = False
    verified: Literal["recording", "layout"] = "layout"
    source: Annotated[str, msgspec.Meta(description="where the facts came from")] = ""
    kernel_type: Annotated[str, msgspec.Meta(description="the Linux wacom driver's type")] = ""
    models: list[str] = []
    notes: str = ""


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
    source: str = ""
    kernel_type: str = ""
    models: tuple[str, ...] = ()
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


def _key_of(error: msgspec.ValidationError) -> str:
    """The key a msgspec error is about (``... - at `$.max_x[0]``` -> ``max_x``)."""
    text = str(error)
    if "at `$." in text:
        return text.rsplit("at `$.", 1)[1].split("`")[0].split("[")[0]
    for marker in ("unknown field `", "required field `"):
        if marker in text:
            return text.split(marker, 1)[1].split("`")[0]
    return "?"


def load_profile(path: Path) -> TabletProfile:
    """Load and validate one profile file."""
    try:
        with path.open("rb") as handle:
            table = tomllib.load(handle)
    except OSError as error:
        raise ProfileError(f"{path}: cannot read: {error.strerror or error}") from error
    except tomllib.TOMLDecodeError as error:
        raise ProfileError(f"{path}: not valid TOML: {error}") from error
    try:
        data = msgspec.convert(table, ProfileFile, strict=False)
    except msgspec.ValidationError as error:
        key = _key_of(error)
        if "unknown field" in str(error):
            raise ProfileError(f"{path}: {key}: unknown key") from error
        if "required field" in str(error):
            raise ProfileError(f"{path}: {key}: missing") from error
        raise ProfileError(f"{path}: {key}: {error}") from error
    if not data.name.strip():
        raise ProfileError(f"{path}: name: must be a non-empty string")
    if data.parser not in PARSER_NAMES:
        known = ", ".join(PARSER_NAMES)
        raise ProfileError(f"{path}: parser: unknown parser {data.parser!r} (known: {known})")
    return TabletProfile(
        name=data.name,
        vendor=path.parent.name,
        vendor_id=data.vendor_id,
        product_id=data.product_id,
        interface=data.interface,
        report_length=data.report_length,
        parser=data.parser,
        report_ids=tuple(data.report_ids),
        max_x=data.max_x,
        max_y=data.max_y,
        width_mm=float(data.width_mm),
        height_mm=float(data.height_mm),
        pressure_max=data.pressure_max,
        init_feature_reports=tuple(bytes.fromhex(r) for r in data.init_feature_reports),
        init_output_reports=tuple(bytes.fromhex(r) for r in data.init_output_reports),
        init_strings=tuple(data.init_strings),
        prefer_descriptor=data.prefer_descriptor,
        verified=data.verified,
        source=data.source,
        kernel_type=data.kernel_type,
        models=tuple(data.models),
        notes=data.notes,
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


@dataclass(frozen=True)
class KnownTablet:
    """One tablet the HID layer knows: what ``tablets`` lists and udev rules need."""

    vendor: str
    vendor_id: int
    product_id: int
    name: str
    parser: str
    source: str
    verified: str
    models: tuple[str, ...] = ()


def known_tablets(profiles: Iterable[TabletProfile] | None = None) -> list[KnownTablet]:
    """Every known tablet, one per (vendor id, product id), sorted by vendor then id."""
    seen: dict[tuple[int, int], KnownTablet] = {}
    for profile in default_profiles() if profiles is None else profiles:
        seen.setdefault(
            (profile.vendor_id, profile.product_id),
            KnownTablet(
                vendor=profile.vendor,
                vendor_id=profile.vendor_id,
                product_id=profile.product_id,
                name=profile.name,
                parser=profile.parser,
                source=profile.source,
                verified=profile.verified,
                models=profile.models,
            ),
        )
    return sorted(seen.values(), key=lambda t: (t.vendor, t.vendor_id, t.product_id))


@functools.cache
def _not_pens() -> dict[tuple[int, int], tuple[str, str]]:
    path = PROFILE_DIRECTORY / "not-pen-tablets.toml"
    try:
        with path.open("rb") as handle:
            table = tomllib.load(handle)
    except (OSError, tomllib.TOMLDecodeError):
        return {}
    known = {}
    for key, entry in table.items():
        vendor, _, product = key.partition(":")
        try:
            known[(int(vendor, 16), int(product, 16))] = (str(entry["name"]), str(entry["kind"]))
        except (ValueError, KeyError, TypeError):
            continue
    return known


def not_a_pen_tablet(vendor_id: int, product_id: int) -> tuple[str, str] | None:
    """(name, what it is) for a device of the kernel's Wacom table that is no pen tablet.

    From ``not-pen-tablets.toml`` (generated with the profiles): touch pads, the
    touch screens of pen displays, remotes, receivers, tablet-PC digitizers.
    """
    return _not_pens().get((vendor_id, product_id))
