"""Live HID tablets through hidapi: discovery, initialisation and the reader thread.

What it is for: finding HID tablets (a profile in ``config/tablets`` or a
standard digitizer descriptor), opening one, sending its initialisation
reports, and reading it on a thread that timestamps every report at read
(``time.monotonic()``), decodes it and hands a :class:`~drivers.sample.PenSample`
to the sink. It must not choose between device kinds (that is selection's
job) nor draw anything; an unplugged tablet only marks its source dead.

Which hidapi backend, and why. The ``hidapi`` wheel (0.15 here) ships two
modules on Linux: ``hid`` (hidapi's libusb backend) and ``hidraw`` (hidapi's
hidraw backend). The default is **hidraw**: the kernel's driver stays bound,
so nothing is detached or fought over, a crash of the kiosk leaves the
tablet working, no udev rule for raw USB access is needed (only read access
to ``/dev/hidraw*``), and report descriptors can be read from sysfs without
opening anything. The cost, that a desktop session would see the pen as
well, does not matter on a kiosk with no desktop. Under hidraw the kernel
driver has also already switched tablets like UC-Logic into full mode and
rewritten their descriptors (profiles say ``prefer_descriptor``). **libusb**
(``InputSettings.hid_backend = "libusb"``) detaches the kernel driver while
the device is open and gets the raw wire reports: use it for tablets the
kernel does not drive, or off Linux (where ``hid`` is the only module and is
used whatever the setting).

UC-Logic tablets (Huion, Gaomon, XP-Pen, UGEE; vendor ids 256c, 28bd, 5543)
need no profile each: on the libusb backend one with no profile is opened as
the kernel's ``hid-uclogic`` would (:func:`drivers.hid.uclogic.probe_parameters`:
read the parameter string descriptor, switch to the full-resolution vendor
report, take maxima and pressure levels from the device), and a profiled one
that reads a parameter string has its ranges replaced by what the device
itself declares (XP-Pen profiles keep theirs: their switch report is theirs).
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import sys
import threading
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drivers.hid.descriptor import DescriptorError, parse_report_descriptor
from drivers.hid.parsers import ReportParser, build_parser, parser_for_device
from drivers.hid.profiles import TabletProfile, find_profile, not_a_pen_tablet
from drivers.hid.uclogic import UCLOGIC_VENDOR_IDS, UCLogicV2Parser, probe_parameters
from drivers.raw import AxisRanges, RawPenFrame
from drivers.sample import PenSample
from drivers.source import DeviceCandidate, SampleSink

__all__ = [
    "LAST_REASONS",
    "HidDeviceInfo",
    "HidPenSource",
    "HidUnavailable",
    "MappingFactory",
    "discover_hid",
    "enumerate_hid",
    "hid_module",
    "unit_mapping",
]

log = logging.getLogger(__name__)

#: Given a tablet's ranges, what maps its frames onto the surface: either a
#: function ``RawPenFrame -> PenSample`` or an object with
#: ``to_sample(frame, source)`` (``drivers.mapping.SurfaceMapping``, as
#: ``drivers.mapping.mapping_factory`` builds).
MappingFactory = Callable[[AxisRanges], Any]


def _as_function(built: Any, source: str) -> Callable[[RawPenFrame], PenSample]:
    """A mapping function from what a :data:`MappingFactory` returned."""
    to_sample = getattr(built, "to_sample", None)
    if to_sample is not None:
        return lambda frame: to_sample(frame, source)
    return built


_DIGITIZER_PAGE = 0x0D
_UCLOGIC_PARSERS = frozenset({"uclogic-v1", "uclogic-v2", "ugee-v2"})
_SYSFS_HIDRAW = Path("/sys/class/hidraw")


class HidUnavailable(RuntimeError):
    """hidapi (or the chosen backend) cannot be imported."""


def hid_module(backend: str) -> Any:
    """The hidapi module for ``backend`` ("hidraw" or "libusb"); see the module docstring."""
    name = "hidraw" if backend == "hidraw" and sys.platform.startswith("linux") else "hid"
    try:
        return importlib.import_module(name)
    except ImportError as error:
        raise HidUnavailable(f"hidapi's {name} module is not available: {error}") from error


def unit_mapping(ranges: AxisRanges, source: str = "hid") -> Callable[[RawPenFrame], PenSample]:
    """A plain mapping: device units as they are, pressure normalised to 0..1.

    Stands in when no surface mapping is given (``record``, tests); the
    kiosk passes the one from ``drivers.mapping``.
    """
    pressure_max = max(ranges.pressure_max, 1)

    def mapping(frame: RawPenFrame) -> PenSample:
        return PenSample(
            time=frame.time,
            x=float(frame.x),
            y=float(frame.y),
            pressure=min(1.0, max(0.0, frame.pressure / pressure_max)),
            tip_down=frame.tip_down,
            in_range=frame.in_range,
            tilt_x=frame.tilt_x,
            tilt_y=frame.tilt_y,
            buttons=frame.buttons,
            eraser=frame.eraser,
            source=source,
        )

    return mapping


@dataclass(frozen=True)
class HidDeviceInfo:
    """One interface as hidapi enumerates it."""

    path: bytes
    vendor_id: int
    product_id: int
    interface: int
    name: str
    usage_page: int = 0

    @property
    def path_text(self) -> str:
        return self.path.decode(errors="replace")

    @classmethod
    def from_hidapi(cls, entry: dict[str, Any]) -> HidDeviceInfo:
        path = entry.get("path") or b""
        manufacturer = entry.get("manufacturer_string") or ""
        product = entry.get("product_string") or ""
        return cls(
            path=path if isinstance(path, bytes) else str(path).encode(),
            vendor_id=int(entry.get("vendor_id") or 0),
            product_id=int(entry.get("product_id") or 0),
            interface=int(entry.get("interface_number", -1)),
            name=f"{manufacturer} {product}".strip() or "HID device",
            usage_page=int(entry.get("usage_page") or 0),
        )


def enumerate_hid(module: Any) -> list[HidDeviceInfo]:
    """Every HID interface hidapi sees (one entry per path)."""
    seen: dict[bytes, HidDeviceInfo] = {}
    for entry in module.enumerate():
        info = HidDeviceInfo.from_hidapi(entry)
        seen.setdefault(info.path, info)
    return list(seen.values())


def sysfs_report_descriptor(path: bytes, root: Path = _SYSFS_HIDRAW) -> bytes | None:
    """The report descriptor of ``/dev/hidrawN`` from sysfs, without opening it."""
    node = Path(path.decode(errors="replace")).name
    if not node.startswith("hidraw"):
        return None
    try:
        return (root / node / "device" / "report_descriptor").read_bytes()
    except OSError:
        return None


def _device_descriptor(module: Any, info: HidDeviceInfo) -> bytes | None:
    descriptor = sysfs_report_descriptor(info.path)
    if descriptor is not None:
        return descriptor
    device = module.device()
    try:
        device.open_path(info.path)
        return bytes(device.get_report_descriptor())
    except (OSError, ValueError, AttributeError):
        return None
    finally:
        device.close()


class HidPenSource:
    """A :class:`~drivers.source.PenSource` reading one HID interface on its own thread.

    ``opener`` returns an opened hidapi device (tests pass a fake); the
    parser and mapping turn each report into a sample. Give ``mapping`` (a
    function) or ``mapping_factory`` (built in :meth:`start` from the
    parser's ranges after initialisation, which for UC-Logic tablets reads the
    real ranges). The device is opened and initialised in :meth:`start`; an
    ``OSError`` from a read (the tablet was unplugged) ends the thread and
    makes :attr:`alive` false.
    """

    def __init__(
        self,
        *,
        name: str,
        opener: Callable[[], Any],
        parser: ReportParser,
        mapping: Callable[[RawPenFrame], PenSample] | None = None,
        mapping_factory: MappingFactory | None = None,
        profile: TabletProfile | None = None,
        probe_vendor: int | None = None,
        read_size: int = 64,
        timeout_ms: int = 100,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.name = name
        self._opener = opener
        self.parser = parser
        self._mapping = mapping
        self._mapping_factory = mapping_factory
        self._profile = profile
        self._probe_vendor = probe_vendor
        self._read_size = max(read_size, 64)
        self._timeout_ms = timeout_ms
        self._clock = clock
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._device: Any = None
        self._alive = False
        self.error: str | None = None
        self.reports_read = 0

    @property
    def alive(self) -> bool:
        return self._alive

    def start(self, put: SampleSink) -> None:
        if self._thread is not None:
            return
        try:
            self._device = self._opener()
            self._initialise(self._device)
            if self._mapping_factory is not None:
                self._mapping = _as_function(self._mapping_factory(self.parser.ranges), self.name)
            elif self._mapping is None:
                self._mapping = unit_mapping(self.parser.ranges, self.name)
        except (OSError, ValueError) as error:
            self.error = f"{self.name}: cannot open: {error}"
            self._close()
            raise OSError(self.error) from error
        self._alive = True
        self._thread = threading.Thread(
            target=self._run, args=(put,), name=f"hid-reader {self.name}", daemon=True
        )
        self._thread.start()

    def _initialise(self, device: Any) -> None:
        profile = self._profile
        if profile is None:
            if self._probe_vendor is not None:
                self._probe(device, self._probe_vendor, required=True)
            return
        for report in profile.init_feature_reports:
            device.send_feature_report(report)
        for report in profile.init_output_reports:
            device.write(report)
        if profile.parser in _UCLOGIC_PARSERS and profile.init_strings:
            self._probe(device, profile.vendor_id, required=False)

    def _probe(self, device: Any, vendor_id: int, *, required: bool) -> None:
        """Read the UC-Logic parameters; the parser (and its ranges) follow the answer."""
        found = probe_parameters(device, vendor_id)
        if found is None:
            if required:
                raise OSError(
                    "a UC-Logic tablet with no profile gave no parameter string "
                    "(the hidraw backend cannot read it: use the libusb backend)"
                )
            log.info("%s: no UC-Logic parameters read; the profile's ranges stay", self.name)
            return
        name, ranges = found
        if self._profile is not None and name != self._profile.parser:
            log.warning(
                "%s: the tablet answers as %s, not %s", self.name, name, self._profile.parser
            )
        self.parser = build_parser(name, ranges=ranges)
        log.info("%s: %s, %s", self.name, name, ranges)

    def _run(self, put: SampleSink) -> None:
        device, decode, clock = self._device, self.parser.decode, self._clock
        mapping = self._mapping or unit_mapping(self.parser.ranges, self.name)
        size, timeout = self._read_size, self._timeout_ms
        try:
            while not self._stop.is_set():
                data = device.read(size, timeout)
                if not data:
                    continue  # read timeout: look at the stop flag again
                read_at = clock()
                self.reports_read += 1
                frame = decode(bytes(data), read_at)
                if frame is not None:
                    put(mapping(frame))
        except (OSError, ValueError) as error:
            # hidapi raises OSError (IOError) once the device is gone.
            if not self._stop.is_set():
                self.error = f"{self.name}: device gone: {error}"
                log.info(self.error)
        finally:
            self._alive = False
            self._close()

    def stop(self) -> None:
        self._stop.set()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=2.0)
        self._alive = False
        self._close()

    def _close(self) -> None:
        device, self._device = self._device, None
        if device is not None:
            with contextlib.suppress(OSError, ValueError):
                device.close()


def _opener(module: Any, path: bytes) -> Callable[[], Any]:
    def open_device() -> Any:
        device = module.device()
        device.open_path(path)
        return device

    return open_device


def discover_hid(
    profiles: Iterable[TabletProfile],
    backend: str = "hidraw",
    *,
    mapping: MappingFactory | None = None,
    module: Any = None,
    include_touch: bool = False,
) -> list[DeviceCandidate]:
    """HID tablets present now, as candidates of kind ``profiled-hid`` or ``generic-hid``.

    A device matching a profile (vendor, product, interface) is profiled;
    one whose report descriptor declares a standard pen is generic. Others
    (keyboards, mice) are left alone: with the libusb backend only profiled
    devices and those hidapi reports on the Digitizer page are opened to read
    their descriptor. Returns [] when hidapi is unavailable.
    """
    try:
        hid = module if module is not None else hid_module(backend)
    except HidUnavailable as error:
        log.info("%s", error)
        return []
    make_mapping: MappingFactory = mapping or unit_mapping
    known = tuple(profiles)
    candidates: list[DeviceCandidate] = []
    try:
        devices = enumerate_hid(hid)
    except (OSError, ValueError) as error:
        log.info("HID enumeration failed: %s", error)
        return []
    tablets: dict[tuple[int, int], str] = {}
    for info in devices:
        if info.vendor_id in _TABLET_VENDOR_IDS:
            tablets.setdefault((info.vendor_id, info.product_id), info.name)
        profile = find_profile(known, info.vendor_id, info.product_id, info.interface)
        sysfs = sysfs_report_descriptor(info.path)
        uclogic = info.vendor_id in UCLOGIC_VENDOR_IDS and profile is None
        unknown = profile is None and sysfs is None and info.usage_page != _DIGITIZER_PAGE
        if unknown and not (uclogic and backend == "libusb"):
            continue
        descriptor = sysfs if sysfs is not None else _device_descriptor(hid, info)
        parser = parser_for_device(profile, descriptor or b"", include_touch=include_touch)
        probe_vendor: int | None = None
        if parser is None and uclogic and sysfs is None:
            # No profile, no standard pen: probe it at start as hid-uclogic does.
            parser = UCLogicV2Parser(_UNKNOWN_RANGES)
            probe_vendor = info.vendor_id
        if parser is None:
            continue
        kind = "profiled-hid" if profile is not None or probe_vendor else "generic-hid"
        name = profile.name if profile is not None else info.name
        read_size = profile.report_length if profile is not None else _largest_report(descriptor)
        tablets.pop((info.vendor_id, info.product_id), None)
        candidates.append(
            DeviceCandidate(
                kind=kind,
                name=name,
                path=info.path_text,
                open=_source_factory(
                    hid, info, name, parser, profile, make_mapping, read_size, probe_vendor
                ),
                detail=(
                    f"{info.vendor_id:04x}:{info.product_id:04x} interface {info.interface}, "
                    + (
                        "UC-Logic, parameters read at start"
                        if probe_vendor
                        else type(parser).__name__
                    )
                    + f", {backend}"
                ),
            )
        )
    LAST_REASONS[:] = [_why_not(known, ids, name, backend) for ids, name in tablets.items()]
    for reason in LAST_REASONS:
        log.warning("%s", reason)
    return candidates


#: Why the last :func:`discover_hid` took no tablet of a tablet vendor that is plugged in.
LAST_REASONS: list[str] = []
_TABLET_VENDOR_IDS = UCLOGIC_VENDOR_IDS | {0x056A, 0x2FEB}


def _why_not(known: Iterable[TabletProfile], ids: tuple[int, int], name: str, backend: str) -> str:
    """A reason a user can act on, for a tablet-vendor device the HID layer did not take."""
    ident = f"{ids[0]:04x}:{ids[1]:04x}"
    profile = find_profile(known, ids[0], ids[1], None)
    if profile is not None:
        wanted = ", ".join(f"0x{i:02x}" for i in profile.report_ids)
        return (
            f"{ident} ({profile.name}) is a known tablet, but none of its interfaces declares "
            f"the pen report ({wanted}) parser {profile.parser!r} decodes (another mode or "
            "interface?); on Linux the kernel's evdev device will be used"
        )
    other = not_a_pen_tablet(*ids)
    if other is not None:
        return f"{ident} ({other[0]}) is {other[1]}: not a pen tablet"
    if ids[0] in UCLOGIC_VENDOR_IDS and backend != "libusb":
        return (
            f"{ident} ({name}) is a UC-Logic tablet with no profile and no standard pen "
            'descriptor: with input.hid_backend = "libusb" its parameters are read from the '
            "tablet; on Linux the kernel's evdev device will be used meanwhile"
        )
    return (
        f"{ident} ({name}) is not a known tablet and declares no standard pen; on Linux the "
        "kernel's evdev device will be used (`motion-doodles tablets` lists the known ones)"
    )


#: Placeholder ranges of a UC-Logic tablet before its parameters are read.
_UNKNOWN_RANGES = AxisRanges(x_min=0, x_max=1, y_min=0, y_max=1, pressure_max=1)


def _largest_report(descriptor: bytes | None) -> int:
    if not descriptor:
        return 64
    try:
        parsed = parse_report_descriptor(descriptor)
    except DescriptorError:
        return 64
    lengths = [
        parsed.report_length(kind, rid) for kind, rid in parsed.report_bits if kind == "input"
    ]
    return max([64, *lengths])


def _source_factory(
    hid: Any,
    info: HidDeviceInfo,
    name: str,
    parser: ReportParser,
    profile: TabletProfile | None,
    make_mapping: MappingFactory,
    read_size: int,
    probe_vendor: int | None = None,
) -> Callable[[], HidPenSource]:
    def open_source() -> HidPenSource:
        # A fresh parser state per opening would need a new parser; decoders
        # keep only the last position, which is harmless across a replug.
        return HidPenSource(
            name=name,
            opener=_opener(hid, info.path),
            parser=parser,
            mapping_factory=make_mapping,
            profile=profile,
            probe_vendor=probe_vendor,
            read_size=read_size,
        )

    return open_source
