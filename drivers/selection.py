"""Which pen device to use: discovery across every driver, ordered by the configured preference.

:func:`discover` runs the discoverers (HID tablets from :mod:`drivers.hid`
when it is installed, evdev nodes, serial probes on the configured ports)
and returns their candidates ordered by ``preference``, a sequence of kind
names (default :data:`DEFAULT_PREFERENCE`: ``profiled-hid``, ``evdev``,
``generic-hid``, ``serial``, ``mouse``). Kinds left out of the preference
are not offered, except the mouse, which is always offered (last unless the
preference puts it earlier) so the kiosk always has an input. Within a kind
the discoverer's order is kept. A discoverer that fails is logged and
skipped: discovery never stops the kiosk.

:func:`choose` names the best candidate; :func:`open_first` opens the first
that opens; :func:`open_named` opens an explicit ``evdev:PATH`` or
``serial:PORT``. The mouse candidate's
source is the loop's pointer input; here it is whatever the caller's
``mouse`` factory makes, :class:`PointerSource` by default.

Nothing here imports pygame or the application.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence

from drivers.mapping import MappingFactory
from drivers.sample import PenSample
from drivers.source import DeviceCandidate, PenSource, SampleSink

__all__ = [
    "DEFAULT_PREFERENCE",
    "KINDS",
    "Discoverer",
    "PointerSource",
    "choose",
    "default_discoverers",
    "discover",
    "discoverers_by_kind",
    "open_first",
    "open_named",
    "order_candidates",
]

log = logging.getLogger(__name__)

DEFAULT_PREFERENCE: tuple[str, ...] = ("profiled-hid", "evdev", "generic-hid", "serial", "mouse")
KINDS: frozenset[str] = frozenset(DEFAULT_PREFERENCE)

#: Returns the candidates one driver finds now.
Discoverer = Callable[[], list[DeviceCandidate]]


class PointerSource:
    """The mouse / touch fallback as a :class:`~drivers.source.PenSource`.

    It has no device and no thread: the application loop turns pointer
    events into samples (``drivers.mouse``) and hands them to :meth:`feed`,
    which forwards them to whoever started this source. Always alive.
    """

    name = "Mouse or touch screen"

    def __init__(self) -> None:
        self._put: SampleSink | None = None

    def start(self, put: SampleSink) -> None:
        self._put = put

    def stop(self) -> None:
        self._put = None

    @property
    def alive(self) -> bool:
        return True

    def feed(self, sample: PenSample) -> None:
        put = self._put
        if put is not None:
            put(sample)


def mouse_candidate(mouse: Callable[[], PenSource] | None = None) -> DeviceCandidate:
    return DeviceCandidate(
        kind="mouse",
        name=PointerSource.name,
        path="pointer",
        open=mouse or PointerSource,
        detail="always available",
    )


def _discover_hid(mapping: MappingFactory, backend: str) -> list[DeviceCandidate]:
    try:
        from drivers.hid.device import discover_hid
        from drivers.hid.profiles import default_profiles
    except ImportError as error:
        log.info("HID discovery is not available: %s", error)
        return []
    return discover_hid(default_profiles(), backend, mapping=mapping)


def discoverers_by_kind(
    mapping: MappingFactory,
    serial_ports: Sequence[str] = (),
    *,
    hid_backend: str = "hidraw",
    serial_silence_timeout: float = 0.5,
) -> dict[tuple[str, ...], Discoverer]:
    """The built-in discoverers, each under the device kinds it can find.

    Lets a caller look for some kinds only (the hot-plug watcher's rescan
    for a better device must not probe the serial port it is reading).
    """
    from drivers.evdev_source import discover_evdev
    from drivers.serial.device import discover_serial

    ports = tuple(serial_ports)
    discoverers: dict[tuple[str, ...], Discoverer] = {
        ("profiled-hid", "generic-hid"): lambda: _discover_hid(mapping, hid_backend),
        ("evdev",): lambda: discover_evdev(mapping),
    }
    if ports:
        discoverers[("serial",)] = lambda: discover_serial(
            ports, mapping, silence_timeout=serial_silence_timeout
        )
    return discoverers


def default_discoverers(
    mapping: MappingFactory,
    serial_ports: Sequence[str] = (),
    *,
    hid_backend: str = "hidraw",
    serial_silence_timeout: float = 0.5,
) -> list[Discoverer]:
    """HID, evdev and serial discoverers for the given mapping and ports."""
    return list(
        discoverers_by_kind(
            mapping,
            serial_ports,
            hid_backend=hid_backend,
            serial_silence_timeout=serial_silence_timeout,
        ).values()
    )


def order_candidates(
    candidates: Sequence[DeviceCandidate], preference: Sequence[str] = DEFAULT_PREFERENCE
) -> list[DeviceCandidate]:
    """Candidates of the preferred kinds, in preference order (stable within a kind)."""
    unknown = [kind for kind in preference if kind not in KINDS]
    if unknown:
        raise ValueError(f"unknown device kinds in the preference: {', '.join(unknown)}")
    rank = {kind: index for index, kind in enumerate(dict.fromkeys(preference))}
    if "mouse" not in rank:
        rank["mouse"] = len(rank)
    chosen = [candidate for candidate in candidates if candidate.kind in rank]
    return sorted(chosen, key=lambda candidate: rank[candidate.kind])


def discover(
    preference: Sequence[str] = DEFAULT_PREFERENCE,
    serial_ports: Sequence[str] = (),
    *,
    mapping: MappingFactory | None = None,
    discoverers: Sequence[Discoverer] | None = None,
    mouse: Callable[[], PenSource] | None = None,
    hid_backend: str = "hidraw",
) -> list[DeviceCandidate]:
    """Every pen input found now, best first, the mouse last (see the module docstring).

    ``mapping`` builds each device's surface mapping (default: a 1920 x 1080
    surface); ``discoverers`` replaces the built-in ones (tests, custom set-ups).
    """
    if mapping is None:
        from drivers.mapping import mapping_factory

        mapping = mapping_factory((1920, 1080))
    if discoverers is None:
        discoverers = default_discoverers(mapping, serial_ports, hid_backend=hid_backend)
    found: list[DeviceCandidate] = []
    for discoverer in discoverers:
        try:
            found.extend(discoverer())
        except Exception as error:  # one broken driver must not hide the others
            log.warning("device discovery failed in %r: %s", discoverer, error)
    found.append(mouse_candidate(mouse))
    return order_candidates(found, preference)


def choose(
    candidates: Sequence[DeviceCandidate], preference: Sequence[str] = DEFAULT_PREFERENCE
) -> DeviceCandidate | None:
    """The best candidate by ``preference`` (the mouse last), or None for none at all.

    Nothing is opened; :func:`open_first` opens, skipping those that fail.
    """
    ordered = order_candidates(candidates, preference)
    return ordered[0] if ordered else None


def open_first(
    candidates: Sequence[DeviceCandidate],
) -> tuple[DeviceCandidate, PenSource] | None:
    """Open the first candidate that opens; None when none does.

    Only constructing the source is tried here; :meth:`PenSource.start` may
    still fail, and the caller (normally :class:`drivers.hotplug.HotplugInput`)
    handles that.
    """
    for candidate in candidates:
        try:
            return candidate, candidate.open()
        except Exception as error:
            log.warning("cannot open %s (%s): %s", candidate.name, candidate.path, error)
    return None


def open_named(
    source: str,
    mapping: MappingFactory,
    *,
    serial_silence_timeout: float = 0.5,
) -> PenSource:
    """The source an explicit ``input.source`` names: ``evdev:PATH`` or ``serial:PORT``.

    A serial port is probed first (ISDV4, then Protocol IV). Raises
    :class:`ValueError` with a one-line message when the device is not
    there or does not answer; other kinds (``auto``, ``mouse``, ``hid``,
    ``replay:``) are the caller's.
    """
    kind, separator, target = source.partition(":")
    if not separator or not target:
        raise ValueError(f"{source!r} is not evdev:PATH or serial:PORT")
    if kind == "evdev":
        from drivers.evdev_source import EvdevPenSource

        return EvdevPenSource(target, mapping)
    if kind == "serial":
        from drivers.serial.device import SerialPenSource, probe_port

        tablet = probe_port(target)
        if tablet is None:
            raise ValueError(f"no ISDV4 or Protocol IV tablet answers on {target}")
        return SerialPenSource(
            tablet, mapping(tablet.ranges), silence_timeout=serial_silence_timeout
        )
    raise ValueError(f"{source!r} is not evdev:PATH or serial:PORT")
