"""The parser registry: names a profile can give, and choosing a parser for a device.

What it is for: profiles name their report parser (``parser = "wacom-intuos"``,
one of :data:`drivers.hid.parser_names.PARSER_NAMES`); :data:`PARSERS` maps
those names to factories, and :func:`parser_for_device`
picks the parser for a device interface from its ids and report descriptor
(profile first, else the generic digitizer). It must not open devices.

Every parser has ``ranges`` (:class:`~drivers.raw.AxisRanges`), ``report_ids``
and ``decode(report, time) -> RawPenFrame | None``; ``decode`` never raises
on malformed reports (too short, unknown id, garbage): it returns None.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from types import MappingProxyType
from typing import Protocol

from drivers.hid.descriptor import DescriptorError, parse_report_descriptor
from drivers.hid.digitizer import DigitizerParser, NoPenFound
from drivers.hid.parser_names import GENERIC_DIGITIZER, PARSER_NAMES
from drivers.hid.profiles import TabletProfile, default_profiles, find_profile
from drivers.hid.uclogic import UCLogicV1Parser, UCLogicV2Parser, UGEEV2Parser
from drivers.hid.wacom import BambooPenParser, IntuosPenParser
from drivers.hid.wacom_early import (
    DTUParser,
    DTUSParser,
    GraphireBluetoothParser,
    GraphireParser,
    PenPartnerParser,
    PLParser,
    PTUParser,
)
from drivers.hid.wacom_generic import wacom_generic
from drivers.raw import AxisRanges, RawPenFrame

__all__ = [
    "DESCRIPTOR_PARSERS",
    "GENERIC_DIGITIZER",
    "PARSERS",
    "ReportParser",
    "build_parser",
    "parser_for_descriptor",
    "parser_for_device",
]


class ReportParser(Protocol):
    """What every report parser offers."""

    ranges: AxisRanges

    @property
    def report_ids(self) -> frozenset[int]: ...

    def decode(self, report: bytes, time: float) -> RawPenFrame | None: ...


#: A vendor parser factory: the profile's ranges in, a parser out.
ParserFactory = Callable[[AxisRanges], ReportParser]


def _generic_digitizer(descriptor: bytes) -> ReportParser:
    return DigitizerParser(parse_report_descriptor(descriptor))


#: Parsers built from the report descriptor: name -> factory (descriptor bytes in).
DESCRIPTOR_PARSERS: Mapping[str, Callable[[bytes], ReportParser]] = MappingProxyType(
    {GENERIC_DIGITIZER: _generic_digitizer, "wacom-generic": wacom_generic}
)

#: Parser name -> factory; None for the descriptor-driven ones (:data:`DESCRIPTOR_PARSERS`).
PARSERS: Mapping[str, ParserFactory | None] = MappingProxyType(
    {
        "wacom-bamboo": BambooPenParser,
        "wacom-intuos": IntuosPenParser,
        "wacom-graphire": GraphireParser,
        "wacom-graphire-bt": GraphireBluetoothParser,
        "wacom-dtu": DTUParser,
        "wacom-dtus": DTUSParser,
        "wacom-pl": PLParser,
        "wacom-ptu": PTUParser,
        "wacom-penpartner": PenPartnerParser,
        "uclogic-v1": UCLogicV1Parser,
        "uclogic-v2": UCLogicV2Parser,
        "ugee-v2": UGEEV2Parser,
        **dict.fromkeys(DESCRIPTOR_PARSERS),
    }
)

if tuple(PARSERS) != PARSER_NAMES:  # the profiles validate against PARSER_NAMES
    raise ImportError(
        "drivers.hid.parsers.PARSERS and drivers.hid.parser_names.PARSER_NAMES differ: "
        f"{sorted(set(PARSERS) ^ set(PARSER_NAMES))}"
    )


def build_parser(
    name: str, *, ranges: AxisRanges | None = None, descriptor: bytes | None = None
) -> ReportParser:
    """A parser by registry name. ValueError for an unknown name or missing input."""
    if name not in PARSERS:
        raise ValueError(f"unknown report parser {name!r}")
    factory = PARSERS[name]
    if factory is None:
        if descriptor is None:
            raise ValueError(f"parser {name!r} needs the report descriptor")
        return DESCRIPTOR_PARSERS[name](descriptor)
    if ranges is None:
        raise ValueError(f"parser {name!r} needs the tablet's ranges")
    return factory(ranges)


def _generic(descriptor: bytes, include_touch: bool) -> DigitizerParser | None:
    try:
        return DigitizerParser(parse_report_descriptor(descriptor), include_touch=include_touch)
    except (DescriptorError, NoPenFound):
        return None


def parser_for_device(
    profile: TabletProfile | None, descriptor: bytes, *, include_touch: bool = False
) -> ReportParser | None:
    """The parser for one interface: its profile's, else the generic digitizer.

    A profile with ``prefer_descriptor`` yields to a descriptor that declares
    a standard pen; a profile whose report ids the descriptor does not declare
    as input reports is not used (wrong interface or mode).
    """
    declared: set[int] | None = None
    if descriptor:
        try:
            parsed = parse_report_descriptor(descriptor)
            declared = {f.report_id for f in parsed.input_fields()}
        except DescriptorError:
            declared = None
    if profile is not None:
        generic = _generic(descriptor, include_touch) if profile.prefer_descriptor else None
        if generic is not None:
            return generic
        if declared is None or declared & set(profile.report_ids):
            if PARSERS.get(profile.parser) is not None:
                return build_parser(profile.parser, ranges=profile.ranges)
            try:
                return build_parser(profile.parser, descriptor=descriptor)
            except (ValueError, NoPenFound):
                return None
    return _generic(descriptor, include_touch) if descriptor else None


def parser_for_descriptor(
    vendor_id: int,
    product_id: int,
    descriptor: bytes,
    *,
    interface: int | None = None,
    profiles: Iterable[TabletProfile] | None = None,
    include_touch: bool = False,
) -> ReportParser | None:
    """Look up the profile by ids (and interface, when known) and pick the parser."""
    known = default_profiles() if profiles is None else profiles
    profile = find_profile(known, vendor_id, product_id, interface)
    return parser_for_device(profile, descriptor, include_touch=include_touch)
