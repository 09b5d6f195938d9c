"""hid-recorder files: read them as fake devices, write them from live ones.

What it is for: a ``.hid`` recording (the format of freedesktop's hid-tools
``hid-recorder``) holds the raw reports of one or more HID interfaces. This
module reads one into a :class:`~drivers.raw.Recording` through the same
decoders that read live tablets (a vendor parser when a profile matches the
recorded vendor and product id, else the generic digitizer parser), and writes
the format from a live device for ``motion-doodles record``. It must not map
coordinates or open devices itself (the writer is handed a report source).

The format, line by line (hid-tools ``hid-recorder``, as in the recordings of
the HID device database):

- ``# text``: a comment (hid-recorder writes the device, the kernel's
  decoding of each report, and feature requests here).
- ``D: n``: the following lines are about interface ``n`` (``D:1`` also
  appears without the space). A file without ``D:`` lines has interface 0.
- ``R: length b0 b1 ...``: the interface's report descriptor, bytes in hex.
- ``N: name``; ``P: physical path``; ``I: bus vendor product`` (hex).
- ``E: seconds.microseconds length b0 b1 ...``: one input report as read
  from hidraw (report id first when the descriptor uses ids), time from the
  start of the recording.

Lines the reader does not know are skipped, and so is a cut-off last line, so
a recording interrupted by a crash still reads.
"""

from __future__ import annotations

import re
import time as clock
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from drivers.limits import check_ranges, check_timestamp, read_regular_bytes
from drivers.raw import RawPenFrame, Recording

if TYPE_CHECKING:
    from drivers.hid.device import HidDeviceInfo

__all__ = [
    "HidRecordedInterface",
    "HidRecordingError",
    "HidRecordingWriter",
    "decode_interface",
    "parse_hid_recording",
    "read_hid_recording",
    "record_hid",
    "record_reports",
]


class HidRecordingError(ValueError):
    """The file is not a usable hid-recorder recording (message says why)."""


@dataclass
class HidRecordedInterface:
    """One ``D:`` section: what it declared and the reports it sent."""

    index: int
    name: str = ""
    phys: str = ""
    bus: int = 0
    vendor_id: int = 0
    product_id: int = 0
    descriptor: bytes = b""
    reports: list[tuple[float, bytes]] = field(default_factory=list)

    @property
    def usb_interface(self) -> int:
        """The USB interface number from the phys path (``.../input1``), else the index."""
        match = re.search(r"input(\d+)$", self.phys)
        return int(match.group(1)) if match else self.index


def _hex_bytes(words: list[str], declared: str) -> bytes:
    data = bytes(int(word, 16) for word in words)
    if int(declared) != len(data):
        raise ValueError("length does not match")
    return data


def parse_hid_recording(lines: Iterable[str]) -> list[HidRecordedInterface]:
    """All interfaces of a recording, in index order. Malformed lines are skipped."""
    interfaces: dict[int, HidRecordedInterface] = {}
    current = interfaces.setdefault(0, HidRecordedInterface(0))
    for line in lines:
        tag, _, rest = line.partition(":")
        rest = rest.strip()
        try:
            if tag == "E":
                words = rest.split()
                stamp = check_timestamp(float(words[0]))
                current.reports.append((stamp, _hex_bytes(words[2:], words[1])))
            elif tag == "D":
                index = int(rest)
                current = interfaces.setdefault(index, HidRecordedInterface(index))
            elif tag == "R":
                words = rest.split()
                current.descriptor = _hex_bytes(words[1:], words[0])
            elif tag == "N":
                current.name = rest
            elif tag == "P":
                current.phys = rest
            elif tag == "I":
                bus, vendor, product = rest.split()[:3]
                current.bus, current.vendor_id, current.product_id = (
                    int(bus, 16),
                    int(vendor, 16),
                    int(product, 16),
                )
        except (ValueError, IndexError):
            continue  # a malformed or cut-off line: skip it, keep reading
    return [interfaces[index] for index in sorted(interfaces) if _declared(interfaces[index])]


def _declared(interface: HidRecordedInterface) -> bool:
    return bool(interface.descriptor or interface.reports or interface.name)


def decode_interface(interface: HidRecordedInterface) -> Recording | None:
    """Decode one interface's reports to pen frames; None if none are pen frames.

    The parser is the profile's when one matches the interface's vendor and
    product id (and its descriptor holds the profile's report ids), else the
    generic digitizer parser built from the recorded descriptor.
    """
    from drivers.hid.parsers import parser_for_descriptor

    parser = parser_for_descriptor(
        interface.vendor_id,
        interface.product_id,
        interface.descriptor,
        interface=interface.usb_interface,
    )
    if parser is None:
        return None
    frames: list[RawPenFrame] = []
    decode = parser.decode
    for timestamp, report in interface.reports:
        frame = decode(report, timestamp)
        if frame is not None:
            frames.append(frame)
    if not frames:
        return None
    return Recording(
        name=interface.name,
        vendor_id=interface.vendor_id,
        product_id=interface.product_id,
        ranges=parser.ranges,
        frames=tuple(frames),
    )


def read_hid_recording(path: str | Path) -> Recording:
    """The pen interface of a ``.hid`` recording, decoded to frames in device units.

    Of several interfaces the one whose reports decode to the most pen
    frames is chosen. Raises :class:`HidRecordingError` (a ``ValueError``)
    with a one-line reason when the file cannot be read or has no pen data.
    """
    path = Path(path)
    try:
        text = read_regular_bytes(path).decode("utf-8", errors="replace")
    except OSError as error:
        raise HidRecordingError(f"{path}: cannot read: {error.strerror or error}") from error
    interfaces = parse_hid_recording(text.splitlines())
    if not interfaces:
        raise HidRecordingError(f"{path}: not a hid-recorder file (no R:, N: or E: lines)")
    best: Recording | None = None
    for interface in interfaces:
        recording = decode_interface(interface)
        if recording is not None and (best is None or len(recording.frames) > len(best.frames)):
            best = recording
    if best is None:
        raise HidRecordingError(f"{path}: {why_no_pen(interfaces)}")
    try:
        check_ranges(best.ranges)
    except ValueError as error:
        raise HidRecordingError(f"{path}: {error}") from None
    return best


def _ids(interface: HidRecordedInterface) -> list[int]:
    return sorted({report[0] for _, report in interface.reports if report})


def why_no_pen(interfaces: list[HidRecordedInterface]) -> str:
    """One sentence a user can act on: why no interface of a recording gave pen frames.

    Tells apart a known tablet whose reports are not the pen reports its parser
    decodes (mouse mode, a puck, touch or pad only), an unknown id (with the
    evdev fallback), and a device that sends no pen reports at all.
    """
    from drivers.hid.parsers import PARSERS, parser_for_descriptor
    from drivers.hid.profiles import default_profiles, find_profile, not_a_pen_tablet

    with_reports = [i for i in interfaces if i.reports]
    if not with_reports:
        return "this recording has no input reports at all (nothing was touched while recording)"
    for interface in with_reports:
        profile = find_profile(default_profiles(), interface.vendor_id, interface.product_id, None)
        if profile is None:
            continue
        ids = {i for other in with_reports for i in _ids(other)}
        ident = f"{profile.vendor_id:04x}:{profile.product_id:04x} ({profile.name})"
        wanted = ", ".join(f"0x{i:02x}" for i in profile.report_ids)
        seen = ", ".join(f"0x{i:02x}" for i in sorted(ids))
        if ids & set(profile.report_ids):
            return (
                f"{ident} is a known tablet and sent its pen report ({wanted}), but no pen: "
                "only a mouse or lens cursor (puck), or pad buttons, were used"
            )
        if ids == {1} and PARSERS.get(profile.parser) is not None:
            return (
                f"{ident} is a known tablet recorded in its mouse mode (report 0x01 only): "
                "it was not switched to its tablet mode, so it has no pen reports"
            )
        return (
            f"{ident} is a known tablet, but its reports ({seen}) are not the pen "
            f"reports ({wanted}) that parser {profile.parser!r} decodes"
        )
    first = with_reports[0]
    ident = f"{first.vendor_id:04x}:{first.product_id:04x}"
    other = not_a_pen_tablet(first.vendor_id, first.product_id)
    if other is not None:
        return f"{ident} ({other[0]}) is {other[1]}: this recording has no pen reports"
    if all(
        parser_for_descriptor(i.vendor_id, i.product_id, i.descriptor, interface=None) is None
        for i in with_reports
    ):
        return (
            f"{ident} is not a known tablet and its report descriptor declares no pen "
            "(a touch screen, keyboard or mouse?); on Linux the kernel's evdev device "
            "will be used for such a tablet (see `motion-doodles tablets` and `devices`)"
        )
    return "this recording has no pen reports (only touch, pad buttons or a puck were used)"


class HidRecordingWriter:
    """Writes a live interface in hid-recorder format, one flushed line per report.

    ``header`` lines describe the device; :meth:`report` appends one ``E:``
    line with the time since the first report. Every line is flushed as it is
    written, so a crash loses at most the line being written.
    """

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream
        self._start: float | None = None

    def header(
        self,
        *,
        name: str,
        descriptor: bytes,
        vendor_id: int,
        product_id: int,
        bus: int = 3,
        phys: str = "",
        index: int = 0,
    ) -> None:
        lines = [
            f"# {name}",
            f"D: {index}",
            f"R: {len(descriptor)} {descriptor.hex(' ')}".rstrip(),
            f"N: {name}",
            f"P: {phys}",
            f"I: {bus:x} {vendor_id:04x} {product_id:04x}",
        ]
        self._write("\n".join(lines) + "\n")

    def comment(self, text: str) -> None:
        self._write(f"# {text}\n")

    def report(self, data: bytes, timestamp: float | None = None) -> None:
        now = clock.monotonic() if timestamp is None else timestamp
        if self._start is None:
            self._start = now
        elapsed = max(0.0, now - self._start)
        seconds = int(elapsed)
        microseconds = round((elapsed - seconds) * 1_000_000)
        if microseconds >= 1_000_000:
            seconds, microseconds = seconds + 1, microseconds - 1_000_000
        self._write(f"E: {seconds}.{microseconds:06d} {len(data)} {data.hex(' ')}\n")

    def _write(self, text: str) -> None:
        self._stream.write(text)
        self._stream.flush()


def record_reports(
    read: Callable[[], bytes | None],
    writer: HidRecordingWriter,
    *,
    until: Callable[[], bool],
) -> Iterator[bytes]:
    """Pump ``read()`` into ``writer`` until ``until()``; yield each report written.

    ``read`` returns a report, or None on a read timeout; an ``OSError`` (the
    device went away) ends the recording by propagating to the caller.
    """
    while not until():
        data = read()
        if data:
            writer.report(data)
            yield data


def record_hid(
    device: str,
    output: TextIO,
    *,
    seconds: float | None = None,
    backend: str = "hidraw",
    module: Any = None,
    should_stop: Callable[[], bool] = lambda: False,
) -> int:
    """Capture a live HID interface into ``output`` in hid-recorder format.

    ``device`` is a hidraw path (``/dev/hidraw3``), a hidapi path, or
    ``vid:pid`` / ``vid:pid:interface`` in hex. The tablet's profile, if any,
    has its initialisation reports sent first, so the recording holds the
    full-mode reports the parsers read. Stops after ``seconds`` (None: until
    ``should_stop()`` or the device goes away). Returns the number of reports
    written. Raises ``ValueError`` with a one-line reason for an unknown or
    unopenable device.
    """
    from drivers.hid.device import (
        HidUnavailable,
        enumerate_hid,
        hid_module,
        sysfs_report_descriptor,
    )
    from drivers.hid.profiles import default_profiles, find_profile

    try:
        hid = module if module is not None else hid_module(backend)
    except HidUnavailable as error:
        raise ValueError(str(error)) from error
    devices = enumerate_hid(hid)
    wanted = _match_device_spec(device, devices)
    if wanted is None:
        found = ", ".join(f"{d.path_text} ({d.vendor_id:04x}:{d.product_id:04x})" for d in devices)
        raise ValueError(f"no HID device {device!r} (found: {found or 'none'})")
    handle = hid.device()
    try:
        handle.open_path(wanted.path)
    except (OSError, ValueError) as error:
        raise ValueError(f"cannot open {wanted.path_text}: {error}") from error
    count = 0
    try:
        descriptor = sysfs_report_descriptor(wanted.path)
        if descriptor is None:
            try:
                descriptor = bytes(handle.get_report_descriptor())
            except (OSError, ValueError, AttributeError):
                descriptor = b""
        writer = HidRecordingWriter(output)
        writer.header(
            name=wanted.name,
            descriptor=descriptor,
            vendor_id=wanted.vendor_id,
            product_id=wanted.product_id,
            phys=f"{wanted.path_text}/input{max(wanted.interface, 0)}",
        )
        profile = find_profile(
            default_profiles(), wanted.vendor_id, wanted.product_id, wanted.interface
        )
        if profile is not None:
            for report in profile.init_feature_reports:
                handle.send_feature_report(report)
                writer.comment(f"SET_REPORT (Feature) -> {report.hex(' ')}")
            for report in profile.init_output_reports:
                handle.write(report)
                writer.comment(f"Output report -> {report.hex(' ')}")
            for index in profile.init_strings:
                try:
                    handle.get_indexed_string(index)
                    writer.comment(f"read string descriptor {index}")
                except (OSError, ValueError, AttributeError):
                    writer.comment(f"string descriptor {index} not readable on this backend")
        deadline = None if seconds is None else clock.monotonic() + seconds

        def finished() -> bool:
            return should_stop() or (deadline is not None and clock.monotonic() >= deadline)

        def read() -> bytes | None:
            data = handle.read(1024, 100)
            return bytes(data) if data else None

        try:
            for _ in record_reports(read, writer, until=finished):
                count += 1
        except OSError as error:
            writer.comment(f"device gone: {error}")
    finally:
        handle.close()
    return count


def _match_device_spec(spec: str, devices: list[HidDeviceInfo]) -> HidDeviceInfo | None:
    """The enumerated device a ``--device`` value names (path, or hex vid:pid[:interface])."""
    for info in devices:
        if spec in (info.path_text, info.path_text.rsplit("/", 1)[-1]):
            return info
    parts = spec.split(":")
    if len(parts) in (2, 3):
        try:
            numbers = [int(part, 16) for part in parts]
        except ValueError:
            return None
        for info in devices:
            if (info.vendor_id, info.product_id) == tuple(numbers[:2]) and (
                len(numbers) == 2 or info.interface == numbers[2]
            ):
                return info
    return None
