"""evemu device recordings (``.events``, ``.ev``, ``.evemu``): reading them, and recording one.

The format (evemu-record, freedesktop.org), one item per line::

    # EVEMU 1.3                             comments; evemu also writes the
    # Input device name: "Some Tablet"      description here in words
    N: Some Tablet                          name
    I: 0003 056a 00b9 0100                  bus, vendor, product, version (hex)
    P: 00 00 00 00 00 00 00 00              input properties (bit mask)
    B: 03 03 00 00 01 00 00 00 00           event type, then its code bit mask
    A: 18 0 2047 0 0 0                      axis code (hex) min max fuzz flat resolution
    E: 1364787581.497486 0003 0000 4488     seconds.microseconds type code (hex) value

The value of an ``E:`` line is decimal (evemu pads it, ``0080`` is 80) and
may be followed by a ``# ...`` comment. Files in the wild differ: some keep
the description in a sibling ``.desc`` file beside a ``.events`` file with
only ``E:`` lines; some carry the axes only in the comment block
(``#     Event code 0 (ABS_X)`` followed by ``Value``/``Min``/``Max``/
``Fuzz``/``Flat``/``Resolution`` lines); some have no description at all,
and then the ranges are the smallest span that holds every value seen
(logged, since such ranges are a guess).

Events become frames through :class:`~drivers.evdev_decode.EvdevFrameDecoder`.
A malformed line raises :class:`EvemuError` naming the file and line.
:func:`record_evemu` writes the format from a live device through
python-evdev (imported only then), flushing every line so a crash loses at
most one.
"""

from __future__ import annotations

import logging
import re
import select
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from drivers.evdev_decode import (
    ABS_PRESSURE,
    ABS_X,
    ABS_Y,
    BTN_TOUCH,
    EV_ABS,
    EV_KEY,
    TOOL_KEYS,
    AbsInfo,
    EvdevFrameDecoder,
    absinfo_of,
    ranges_from_absinfo,
)
from drivers.limits import check_device_value, check_ranges, check_timestamp, read_regular_bytes
from drivers.raw import AxisRanges, Recording

__all__ = [
    "EVEMU_SUFFIXES",
    "EvemuError",
    "EvemuFile",
    "parse_evemu",
    "read_evemu",
    "read_evemu_recording",
    "record_evemu",
    "recording_from_evemu",
    "write_evemu_event",
    "write_evemu_header",
]

log = logging.getLogger(__name__)

EVEMU_SUFFIXES: tuple[str, ...] = (".events", ".ev", ".evemu")

#: One event: (seconds, type, code, value).
Event = tuple[float, int, int, int]


class EvemuError(ValueError):
    """A file that is not a readable evemu recording (the message names file and line)."""


@dataclass
class EvemuFile:
    """What an evemu file says: the device's description and its events in order."""

    name: str = ""
    bus: int = 0
    vendor_id: int = 0
    product_id: int = 0
    version: int = 0
    absinfo: dict[int, AbsInfo] = field(default_factory=dict)
    #: Axes described only in ``#`` comments (used when there are no ``A:`` lines).
    comment_absinfo: dict[int, AbsInfo] = field(default_factory=dict)
    comment_name: str = ""
    comment_ids: tuple[int, int, int, int] | None = None
    events: list[Event] = field(default_factory=list)

    @property
    def described(self) -> bool:
        return bool(self.absinfo or self.comment_absinfo)

    def axes(self) -> dict[int, AbsInfo]:
        return self.absinfo or self.comment_absinfo

    def device_name(self) -> str:
        return self.name or self.comment_name


_COMMENT_NAME = re.compile(r'#\s*Input device name:\s*"(.*)"')
_COMMENT_IDS = re.compile(
    r"#\s*Input device ID:\s*bus\s+(0x[0-9a-fA-F]+|\d+)\s+vendor\s+(0x[0-9a-fA-F]+|\d+)"
    r"\s+product\s+(0x[0-9a-fA-F]+|\d+)\s+version\s+(0x[0-9a-fA-F]+|\d+)"
)
_COMMENT_TYPE = re.compile(r"#\s*Event type\s+(\d+)\s")
_COMMENT_CODE = re.compile(r"#\s*Event code\s+(\d+)\s")
_COMMENT_FIELD = re.compile(r"#\s*(Value|Min|Max|Fuzz|Flat|Resolution)\s+(-?\d+)\s*$")


def _number(text: str) -> int:
    return int(text, 0) if text.lower().startswith("0x") else int(text, 16)


def _decimal_or_hex(text: str) -> int:
    return int(text, 16) if text.lower().startswith("0x") else int(text, 10)


def parse_evemu(text: str, source: str = "<evemu>") -> EvemuFile:
    """Parse the text of an evemu file (description, events, or both)."""
    result = EvemuFile()
    comment_type: int | None = None
    comment_code: int | None = None
    comment_fields: dict[str, int] = {}

    def finish_comment_axis() -> None:
        if comment_code is not None and {"Min", "Max"} <= comment_fields.keys():
            result.comment_absinfo[comment_code] = AbsInfo(
                minimum=comment_fields["Min"],
                maximum=comment_fields["Max"],
                fuzz=comment_fields.get("Fuzz", 0),
                flat=comment_fields.get("Flat", 0),
                resolution=comment_fields.get("Resolution", 0),
                value=comment_fields.get("Value", 0),
            )

    for number, raw_line in enumerate(text.splitlines(), start=1):
        line = raw_line.strip()
        if not line:
            continue
        try:
            if line.startswith("#"):
                if match := _COMMENT_NAME.match(line):
                    result.comment_name = match.group(1)
                elif match := _COMMENT_IDS.match(line):
                    ids = tuple(_decimal_or_hex(value) for value in match.groups())
                    result.comment_ids = (ids[0], ids[1], ids[2], ids[3])
                elif match := _COMMENT_TYPE.match(line):
                    finish_comment_axis()
                    comment_type, comment_code, comment_fields = int(match.group(1)), None, {}
                elif match := _COMMENT_CODE.match(line):
                    finish_comment_axis()
                    comment_code = int(match.group(1)) if comment_type == EV_ABS else None
                    comment_fields = {}
                elif (match := _COMMENT_FIELD.match(line)) and comment_code is not None:
                    comment_fields[match.group(1)] = check_device_value(int(match.group(2)))
                continue
            finish_comment_axis()
            comment_code = None
            kind, separator, rest = line.partition(":")
            if not separator:
                raise ValueError("no ':' after the line kind")
            name = rest.strip()
            rest = rest.split("#", 1)[0].strip()
            if kind == "E":
                stamp, type_, code, value = rest.split()
                seconds = check_timestamp(float(stamp))
                result.events.append(
                    (seconds, _number(type_), _number(code), check_device_value(int(value)))
                )
            elif kind == "A":
                fields = rest.split()
                if len(fields) < 5:
                    raise ValueError("an A: line needs code min max fuzz flat [resolution]")
                values = [check_device_value(int(value)) for value in fields[1:6]]
                if values[0] > values[1]:
                    raise ValueError(f"the axis minimum {values[0]} is above its maximum")
                result.absinfo[_number(fields[0])] = AbsInfo(
                    minimum=values[0],
                    maximum=values[1],
                    fuzz=values[2],
                    flat=values[3],
                    resolution=values[4] if len(values) > 4 else 0,
                )
            elif kind == "N":
                result.name = name
            elif kind == "I":
                bus, vendor, product, version = (_number(value) for value in rest.split()[:4])
                result.bus, result.vendor_id, result.product_id, result.version = (
                    bus,
                    vendor,
                    product,
                    version,
                )
            elif kind in ("P", "B", "S", "L"):
                continue  # bit masks and extras: the axes and events say what we need
            else:
                raise ValueError(f"unknown line kind {kind!r}")
        except ValueError as error:
            raise EvemuError(
                f"{source}:{number}: not an evemu line ({error}): {line[:60]}"
            ) from None
    finish_comment_axis()
    return result


def read_evemu(path: str | Path) -> EvemuFile:
    """Read an evemu file, taking a missing description from a sibling ``.desc`` file."""
    path = Path(path)
    try:
        text = read_regular_bytes(path).decode("utf-8", errors="replace")
    except OSError as error:
        raise EvemuError(f"{path}: cannot read: {error.strerror or error}") from None
    parsed = parse_evemu(text, str(path))
    if not parsed.described or not parsed.device_name():
        sibling = _sibling_description(path)
        if sibling is not None:
            try:
                described = read_regular_bytes(sibling).decode("utf-8", errors="replace")
            except OSError as error:
                raise EvemuError(f"{sibling}: cannot read: {error.strerror or error}") from None
            description = parse_evemu(described, str(sibling))
            parsed.name = parsed.name or description.name
            parsed.comment_name = parsed.comment_name or description.comment_name
            if not parsed.described:
                parsed.absinfo = description.absinfo
                parsed.comment_absinfo = description.comment_absinfo
            if not (parsed.vendor_id or parsed.product_id):
                parsed.bus, parsed.vendor_id = description.bus, description.vendor_id
                parsed.product_id, parsed.version = description.product_id, description.version
            parsed.comment_ids = parsed.comment_ids or description.comment_ids
    if not parsed.events:
        raise EvemuError(f"{path}: no events (E: lines)")
    return parsed


def _sibling_description(path: Path) -> Path | None:
    """The ``.desc`` beside a recording: ``Name.desc`` for ``Name.events`` and also for
    ``Name.scenario.events`` (the evemu database names its recordings so)."""
    name = path.name
    while "." in name:
        name = name.rsplit(".", 1)[0]
        candidate = path.with_name(f"{name}.desc")
        if candidate != path and candidate.is_file():
            return candidate
    return None


#: Axes that can carry a position when a device's X and Y never move: some
#: eGalax touch screens report it on ABS_Z and ABS_RX (duplicated HID usages).
_POSITION_CANDIDATES = (0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08)


def _moving_axes(events: Iterable[Event]) -> dict[int, set[int]]:
    values: dict[int, set[int]] = {}
    for _, type_, code, value in events:
        if type_ == EV_ABS:
            seen = values.setdefault(code, set())
            if len(seen) < 3:
                seen.add(value)
    return values


def _position_axes(parsed: EvemuFile, absinfo: dict[int, AbsInfo]) -> tuple[int, int] | None:
    """The declared axes that carry the position when ABS_X / ABS_Y stay still, else None."""
    moving = {code for code, seen in _moving_axes(parsed.events).items() if len(seen) > 1}
    if ABS_X in moving or ABS_Y in moving:
        return None
    declared = [c for c in _POSITION_CANDIDATES if c in absinfo and c in moving]
    return (declared[0], declared[1]) if len(declared) >= 2 else None


def _observed_ranges(events: Iterable[Event]) -> dict[int, AbsInfo]:
    low: dict[int, int] = {}
    high: dict[int, int] = {}
    for _, type_, code, value in events:
        # Tilt and the rest need a declared scale; a guessed one would mislead.
        if type_ == EV_ABS and code in (ABS_X, ABS_Y, ABS_PRESSURE):
            low[code] = min(low.get(code, value), value)
            high[code] = max(high.get(code, value), value)
    return {
        code: AbsInfo(minimum=min(0, low[code]), maximum=max(high[code], low[code] + 1))
        for code in low
    }


def recording_from_evemu(parsed: EvemuFile, source: str = "<evemu>") -> Recording:
    """Decode the events to frames with the declared (or, failing that, observed) axes."""
    absinfo = parsed.axes()
    if ABS_X not in absinfo or ABS_Y not in absinfo:
        observed = _observed_ranges(parsed.events)
        if ABS_X not in observed or ABS_Y not in observed:
            raise EvemuError(f"{source}: no ABS_X / ABS_Y events: not a pen recording")
        log.warning("%s declares no axes; using the observed ranges", source)
        absinfo = {**observed, **absinfo}
    events = parsed.events
    moved = _position_axes(parsed, absinfo)
    if moved is not None:
        # X and Y never move but two other declared axes do: they are the position.
        x_code, y_code = moved
        log.info("%s: the position comes on axes %#x and %#x", source, x_code, y_code)
        absinfo = {**absinfo, ABS_X: absinfo[x_code], ABS_Y: absinfo[y_code]}
        rename = {x_code: ABS_X, y_code: ABS_Y}
        events = [
            (stamp, type_, rename.get(code, code) if type_ == EV_ABS else code, value)
            for stamp, type_, code, value in events
            if not (type_ == EV_ABS and code in (ABS_X, ABS_Y))  # the still ones
        ]
    # A recording holds the whole session, so which keys the device has can
    # be read off its events rather than learnt on the way.
    keys = {code for _, type_, code, _ in events if type_ == EV_KEY}
    decoder = EvdevFrameDecoder(
        absinfo,
        tool_keys=not keys.isdisjoint(TOOL_KEYS),
        touch_key=BTN_TOUCH in keys,
    )
    frames = []
    for stamp, type_, code, value in events:
        frame = decoder.event(stamp, type_, code, value)
        if frame is not None:
            frames.append(frame)
    vendor, product = parsed.vendor_id, parsed.product_id
    if not (vendor or product) and parsed.comment_ids is not None:
        vendor, product = parsed.comment_ids[1], parsed.comment_ids[2]
    try:
        ranges: AxisRanges = check_ranges(ranges_from_absinfo(absinfo))
    except ValueError as error:
        raise EvemuError(f"{source}: {error}") from None
    return Recording(
        name=parsed.device_name() or Path(source).stem,
        vendor_id=vendor,
        product_id=product,
        ranges=ranges,
        frames=tuple(frames),
    )


def read_evemu_recording(path: str | Path) -> Recording:
    """An evemu file decoded to pen frames (device units, the recording's own clock)."""
    return recording_from_evemu(read_evemu(path), str(path))


# --- writing -----------------------------------------------------------------


def write_evemu_header(
    stream: IO[str],
    name: str,
    ids: tuple[int, int, int, int],
    absinfo: dict[int, AbsInfo],
    capabilities: Mapping[int, Iterable[int]] | None = None,
) -> None:
    """Write the description lines (``N:``, ``I:``, ``P:``, ``B:``, ``A:``) and flush."""
    bus, vendor, product, version = ids
    lines = [
        "# EVEMU 1.3",
        f'# Input device name: "{name}"',
        f"# Input device ID: bus {bus:#x} vendor {vendor:#x} product {product:#x} "
        f"version {version:#x}",
        f"N: {name}",
        f"I: {bus:04x} {vendor:04x} {product:04x} {version:04x}",
        "P: 00 00 00 00 00 00 00 00",
    ]
    for type_, codes in sorted((capabilities or {}).items()):
        mask = 0
        for code in codes:
            mask |= 1 << code
        data = mask.to_bytes(max(8, (mask.bit_length() + 63) // 64 * 8), "little")
        for start in range(0, len(data), 8):
            lines.append(f"B: {type_:02x} " + " ".join(f"{b:02x}" for b in data[start : start + 8]))
    for code, info in sorted(absinfo.items()):
        lines.append(
            f"A: {code:02x} {info.minimum} {info.maximum} {info.fuzz} {info.flat} {info.resolution}"
        )
    for line in lines:
        stream.write(line + "\n")
    stream.flush()


def write_evemu_event(stream: IO[str], seconds: float, type_: int, code: int, value: int) -> None:
    """Write one ``E:`` line and flush it (a crash loses at most this line)."""
    whole = int(seconds)
    micro = round((seconds - whole) * 1_000_000)
    if micro >= 1_000_000:
        whole, micro = whole + 1, micro - 1_000_000
    stream.write(f"E: {whole}.{micro:06d} {type_:04x} {code:04x} {value}\n")
    stream.flush()


def _open_evdev(path: str) -> Any:
    try:
        import evdev
    except ImportError as error:
        raise EvemuError(
            "recording evdev devices needs python-evdev (the 'linux' extra)"
        ) from error
    return evdev.InputDevice(path)


def record_evemu(
    device_path: str,
    out_path: str | Path,
    seconds: float | None = None,
    *,
    open_device: Callable[[str], Any] = _open_evdev,
    clock: Callable[[], float] = time.monotonic,
) -> int:
    """Record ``seconds`` of a live evdev device to ``out_path``; returns the events written.

    ``seconds`` None records until interrupted (``KeyboardInterrupt`` passes
    through after the device is closed; every line written so far is on disk).
    A missing python-evdev raises :class:`EvemuError`; a missing or
    unreadable node, :class:`OSError`.

    ``open_device`` returns a python-evdev ``InputDevice`` (or a stand-in with
    ``name``, ``info``, ``capabilities(absinfo=True)``, ``fileno()``,
    ``read()`` and ``close()``).
    """
    device = open_device(device_path)
    count = 0
    try:
        info = device.info
        capabilities = device.capabilities(absinfo=True)
        absinfo = absinfo_of(capabilities)
        plain: dict[int, list[int]] = {
            type_: [int(entry[0] if isinstance(entry, tuple) else entry) for entry in codes]
            for type_, codes in capabilities.items()
        }
        with open(out_path, "w", encoding="utf-8") as stream:
            write_evemu_header(
                stream,
                device.name,
                (info.bustype, info.vendor, info.product, info.version),
                absinfo,
                plain,
            )
            deadline = None if seconds is None else clock() + seconds
            while True:
                remaining = 0.1 if deadline is None else deadline - clock()
                if remaining <= 0:
                    break
                ready, _, _ = select.select([device.fileno()], [], [], min(remaining, 0.1))
                if not ready:
                    continue
                try:
                    events = list(device.read())
                except BlockingIOError:
                    continue
                for event in events:
                    write_evemu_event(
                        stream, event.sec + event.usec / 1e6, event.type, event.code, event.value
                    )
                    count += 1
    finally:
        device.close()
    return count
