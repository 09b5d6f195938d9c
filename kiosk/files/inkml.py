"""W3C InkML (Recommendation of 20 September 2011): read drawings, write strokes and recordings.

Reading (:func:`read_inkml`) follows the contract (``docs/contract.md``): the trace format comes
from a ``<traceFormat>`` directly in ``<ink>``, or from a ``<context>`` (in
``<definitions>`` or in the stream) through its ``<inkSource>``, its own
``<traceFormat>``, a ``traceFormatRef`` / ``inkSourceRef`` / ``contextRef``;
a ``<trace>`` or ``<traceGroup>`` picks one with ``contextRef``. Channels
``X`` and ``Y`` are required (taken as surface pixels: their ``units`` and
``orientation`` are not applied, except that ``read_inkml(..., surface=)``
maps ``units="dev"`` coordinates with declared ranges onto the surface),
``T`` and ``F`` optional; other channels are decoded and ignored.

Trace text, as the Recommendation's grammar (section 3.2.1) has it::

    trace            ::= wsp* point (wsp* "," wsp* point)* wsp*
    point            ::= value (wsp* value)*
    value            ::= difference_order? wsp* "-"? wsp* number
                       | "T" | "F" | "*" | "?"
    number           ::= decimal | double | hex
    decimal          ::= digit+ ("." digit*)? | "." digit+
    double           ::= decimal ("e" | "E") ("+" | "-")? digit+
    hex              ::= "#" hexdigit+
    difference_order ::= "!" | "'" | '"'

``!`` is an explicit value, ``'`` a first difference (from the previous
point), ``"`` a second difference (from the previous first difference); a
prefix stays in force for its channel until another one is given, and
values run together wherever a prefix or sign separates them (``'23'43``,
``3-5``). ``T``/``F`` are booleans (1/0). ``?`` is a value not known: an
unknown X or Y drops that point, an unknown T or F is interpolated from its
neighbours (F is 1 when none is known). ``*`` keeps the channel's previous value (this
reader's reading of the wildcard). A leading ``+`` sign is accepted too,
as older drafts wrote it.

Times: with a ``T`` channel, seconds from its values (plus the trace's
``timeOffset``; units ``s``, ``ms``, ``us``, ``ns``, anything else read as
ms); without one, a nominal 200 Hz, continuing from stroke to
stroke. Pressure: ``F`` scaled to 0..1 by the channel's declared ``min`` /
``max``, else by the largest force in the file when any exceeds 1; 1 when
the file has no ``F``. ``<trace type="penUp">`` (hover) is skipped;
``continuation`` fragments are joined to their ``priorRef``;
``<traceGroup>`` nests in document order; ``<traceView>`` is not followed
(it shows traces that are drawn elsewhere in the file).

Decoding takes time linear in the text: numpy for all-explicit traces and
for numbers with difference marks, a tokenizer for everything else.

Writing: :func:`write_inkml` keeps X, Y, T (ms from the first point) and F;
:func:`write_device_inkml` writes a device recording in raw device units
(X and Y ``units="dev"``) with the channel ranges and, when known, the
resolutions declared, as ``convert`` does.

Every problem is one :class:`~kiosk.errors.UnusableInput` naming the file.
This module must not import pygame.
"""

from __future__ import annotations

import io
import math
import re
import xml.etree.ElementTree as ElementTree
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import IO, Literal, cast

import numpy as np

from drivers.limits import FileRefused, read_regular_bytes
from drivers.raw import RawPenFrame, Recording
from kiosk.errors import UnusableInput
from kiosk.strokes import Stroke

__all__ = [
    "INKML_NAMESPACE",
    "MAX_GROUP_DEPTH",
    "NOMINAL_RATE",
    "Channel",
    "decode_trace",
    "pen_down_runs",
    "read_inkml",
    "write_device_inkml",
    "write_inkml",
]

INKML_NAMESPACE = "http://www.w3.org/2003/InkML"
_XML_ID = "{http://www.w3.org/XML/1998/namespace}id"
#: Points per second assumed for a file without a T channel.
NOMINAL_RATE = 200.0

_TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "ns": 1e-9, "min": 60.0}


@dataclass(frozen=True, slots=True)
class Channel:
    """One channel of a trace format: its name, declared range and units."""

    name: str
    type: str = "decimal"
    units: str | None = None
    minimum: float | None = None
    maximum: float | None = None
    intermittent: bool = False
    #: Units per millimetre, from the ink source's ``channelProperties``.
    resolution: float | None = None


_DEFAULT_FORMAT: tuple[Channel, ...] = (Channel("X"), Channel("Y"))

# One token of trace text. Order matters: a number before the booleans, so
# that the "F" of a boolean is never read inside a number (numbers hold none).
# Possessive spaces and atomic numbers: a token never backtracks into its
# neighbours, so decoding stays linear in the length of the text.
_TOKEN = re.compile(
    r"""\s*+(?:
      (?P<comma>,)
    | (?P<order>[!'"])
    | (?P<number>(?>[-+]?\s*+(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?))
    | (?P<hex>(?>-?\s*+\#[0-9A-Fa-f]+))
    | (?P<boolean>[TF])
    | (?P<wildcard>\*)
    | (?P<unknown>\?)
    )""",
    re.VERBOSE,
)
_EXPLICIT, _FIRST, _SECOND = 0, 1, 2
_ORDERS = {"!": _EXPLICIT, "'": _FIRST, '"': _SECOND}
# Characters of the plain form (explicit decimals, spaces and commas only),
# which numpy can decode without the tokenizer.
_PLAIN = re.compile(r"[\d\s,.eE+-]*")


class _TraceSyntaxError(ValueError):
    pass


def decode_trace(text: str, channel_count: int, regular_count: int | None = None) -> np.ndarray:
    """Decode trace text into ``(N, channel_count) float`` channel values.

    ``regular_count`` is how many leading channels every point must give (the
    rest are intermittent and may be left off; they are then NaN, as are
    ``?`` values). Raises ``ValueError`` with a short reason on bad syntax.
    """
    fast = _decode_plain(text, channel_count)
    if fast is None:
        fast = _decode_marked(text, channel_count)
    if fast is not None:
        return fast
    return _decode_tokens(text, channel_count, regular_count)


def _decode_tokens(text: str, channel_count: int, regular_count: int | None) -> np.ndarray:
    """The general decoder: one token at a time, every construct of the grammar."""
    regular = channel_count if regular_count is None else regular_count
    rows: list[list[float]] = []
    modes = [_EXPLICIT] * channel_count
    previous = [math.nan] * channel_count
    velocity = [0.0] * channel_count
    known = [False] * channel_count
    row: list[float] = []
    pending_order: int | None = None
    position = 0

    def close_point() -> None:
        if pending_order is not None:
            raise _TraceSyntaxError("a difference mark with no value after it")
        if not row:
            return
        if len(row) < regular:
            raise _TraceSyntaxError(
                f"point {len(rows) + 1} has {len(row)} values, the trace format has "
                f"{regular} channels"
            )
        row.extend([math.nan] * (channel_count - len(row)))
        rows.append(row.copy())
        row.clear()

    length = len(text)
    while position < length:
        match = _TOKEN.match(text, position)
        if match is None:
            break  # what follows is no token: reported below
        position = match.end()
        kind = match.lastgroup
        token = match.group(kind) if kind else ""
        if kind == "comma":
            close_point()
            continue
        if kind == "order":
            if pending_order is not None:
                raise _TraceSyntaxError("two difference marks in a row")
            pending_order = _ORDERS[token]
            continue
        channel = len(row)
        if channel >= channel_count:
            raise _TraceSyntaxError(
                f"point {len(rows) + 1} has more values than the {channel_count} channels"
            )
        if pending_order is not None:
            modes[channel] = pending_order
            pending_order = None
        if kind == "unknown":
            row.append(math.nan)
            continue
        if kind == "wildcard":
            row.append(previous[channel] if known[channel] else math.nan)
            velocity[channel] = 0.0
            continue
        if kind == "boolean":
            value = 1.0 if token == "T" else 0.0
        elif kind == "hex":
            compact = "".join(token.split())
            negative = compact.startswith("-")
            digits = compact.lstrip("-#")
            if len(digits) > 16:  # more than 64 bits: no channel holds such a value
                raise _TraceSyntaxError(f"the hex value #{digits[:12]}... is out of range")
            value = float(int(digits, 16)) * (-1.0 if negative else 1.0)
        else:
            value = float("".join(token.split()))
        mode = modes[channel]
        if mode == _EXPLICIT or not known[channel]:
            # A difference with nothing before it counts from zero.
            base = previous[channel] if known[channel] else 0.0
            current = value if mode == _EXPLICIT else base + value
        elif mode == _FIRST:
            current = previous[channel] + value
        else:
            current = previous[channel] + velocity[channel] + value
        velocity[channel] = current - previous[channel] if known[channel] else 0.0
        previous[channel] = current
        known[channel] = True
        row.append(current)
    rest = text[position:].strip()
    if rest:
        raise _TraceSyntaxError(f"unexpected {rest[:12]!r}")
    close_point()
    if not rows:
        return np.empty((0, channel_count))
    return np.array(rows, dtype=np.float64)


def _decode_plain(text: str, channel_count: int) -> np.ndarray | None:
    """The common all-explicit form decoded by numpy, or None when it is not that form."""
    if _PLAIN.fullmatch(text) is None:
        return None
    # A sign glued to the previous value ("3-5") needs a separator first.
    if "e" in text or "E" in text:
        spaced = re.sub(r"(?<=[\d.])([-+])", r" \1", text)
    else:  # no exponents: every sign may take a space before it
        spaced = text.replace("-", " -").replace("+", " +")
    # Every point (blank ones aside) has one value per channel; then numpy reads all the
    # values as one flat list (a nested list of strings takes it twice as long).
    counts = set(map(len, map(str.split, spaced.split(","))))
    counts.discard(0)
    if counts - {channel_count}:
        return None
    try:
        array = np.array(spaced.replace(",", " ").split(), dtype=np.float64)
    except ValueError:
        return None
    return array.reshape(-1, channel_count)


# Numbers with difference marks only (what difference writers emit). Atomic
# numbers and possessive repeats: the match never backtracks, so hostile text
# (a long run of digits ending in something else) fails in linear time.
_MARKED_NUMBER = r"""[!'"]?\s*+[-+]?(?>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)"""
_NUMBER_TOKEN, _COMMA_TOKEN = 3, 4
_TOKEN_KINDS = {"!": _EXPLICIT, "'": _FIRST, '"': _SECOND, ",": _COMMA_TOKEN}
_marked_traces: dict[int, re.Pattern[str]] = {}


def _marked_trace(channel_count: int) -> re.Pattern[str]:
    """A pattern for a whole trace of such points, ``channel_count`` values each."""
    pattern = _marked_traces.get(channel_count)
    if pattern is None:
        point = _MARKED_NUMBER + (r"\s*+" + _MARKED_NUMBER) * (channel_count - 1)
        pattern = re.compile(rf"\s*+{point}(?:\s*+,\s*+{point})*+\s*+,?\s*+")
        _marked_traces[channel_count] = pattern
    return pattern


def _decode_marked(text: str, channel_count: int) -> np.ndarray | None:
    """Numbers with ``!``/``'``/``"`` marks decoded with numpy, or None for anything else.

    Gives what :func:`_decode_tokens` gives; a trace it cannot take (other
    tokens, missing values, a bad mark) goes to that decoder, which also
    words the errors.
    """
    if channel_count < 1 or _marked_trace(channel_count).fullmatch(text) is None:
        return None
    # The pattern has vouched for the structure: cut the text into tokens with
    # str methods (marks and commas spaced out, a space before each sign).
    spaced = text.replace("'", " ' ").replace('"', ' " ').replace("!", " ! ").replace(",", " , ")
    if "e" in text or "E" in text:
        spaced = re.sub(r"(?<=[\d.])([-+])", r" \1", spaced)
    else:
        spaced = spaced.replace("-", " -").replace("+", " +")
    tokens = spaced.split()
    kinds = np.array([_TOKEN_KINDS.get(token, _NUMBER_TOKEN) for token in tokens])
    where = np.flatnonzero(kinds == _NUMBER_TOKEN)
    count = len(where) // channel_count
    if count == 0 or len(where) != count * channel_count:
        return None
    numbers = [tokens[i] for i in where.tolist()]
    values = np.array(list(map(float, numbers))).reshape(count, channel_count)
    # A mark is the token just before its number; anything else there means none.
    before = kinds[np.maximum(where - 1, 0)]
    before[where == 0] = _NUMBER_TOKEN
    codes = np.where(before <= _SECOND, before, -1).reshape(count, channel_count)
    decoded = np.empty_like(values)
    decoded[0] = values[0]  # the first point: explicit, or a difference from zero
    index = np.arange(count)
    for channel in range(channel_count):
        code = codes[:, channel].copy()
        code[0] = max(code[0], _EXPLICIT)
        # Each mark stays in force until the channel's next one.
        mode = code[np.maximum.accumulate(np.where(code >= 0, index, 0))]
        starts = [1, *(np.flatnonzero(np.diff(mode[1:])) + 2).tolist()]
        ends = [*starts[1:], count]
        column, out = values[:, channel], decoded[:, channel]
        for start, end in zip(starts, ends, strict=True):
            if start >= end:
                continue
            kind = mode[start]
            if kind == _EXPLICIT:
                out[start:end] = column[start:end]
            elif kind == _FIRST:
                out[start:end] = out[start - 1] + np.cumsum(column[start:end])
            else:
                velocity = out[start - 1] - out[start - 2] if start >= 2 else 0.0
                velocities = velocity + np.cumsum(column[start:end])
                out[start:end] = out[start - 1] + np.cumsum(velocities)
    return decoded


def _local(tag: object) -> str:
    """The element name without the InkML namespace (``None`` for foreign elements)."""
    if not isinstance(tag, str):
        return ""
    if tag.startswith("{"):
        namespace, _, name = tag[1:].partition("}")
        return name if namespace == INKML_NAMESPACE else ""
    return tag  # no namespace at all: read leniently as InkML


def _float_attribute(element: ElementTree.Element, name: str) -> float | None:
    text = element.get(name)
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        return None


class _Document:
    """Resolves references (``#id``) and trace formats within one InkML document."""

    def __init__(self, root: ElementTree.Element, name: str) -> None:
        self.name = name
        self.by_id: dict[str, ElementTree.Element] = {}
        for element in root.iter():
            identifier = element.get(_XML_ID) or element.get("id")
            if identifier:
                self.by_id.setdefault(identifier, element)
        self._format_cache: dict[int, tuple[Channel, ...]] = {}

    def reference(self, uri: str, depth: int) -> ElementTree.Element | None:
        if depth > 16:
            raise UnusableInput(f"{self.name}: references nest too deeply (a cycle?)")
        uri = uri.strip()
        if uri in ("#DefaultContext", "DefaultContext"):
            return None
        if not uri.startswith("#"):
            raise UnusableInput(f"{self.name}: external reference {uri!r} is not supported")
        element = self.by_id.get(uri[1:])
        if element is None:
            raise UnusableInput(f"{self.name}: reference {uri!r} names nothing in the file")
        return element

    def trace_format(self, element: ElementTree.Element, depth: int = 0) -> tuple[Channel, ...]:
        channels: list[Channel] = []
        for child in element:
            name = _local(child.tag)
            if name == "channel":
                channels.append(_channel(child, intermittent=False))
            elif name == "intermittentChannels":
                channels.extend(
                    _channel(c, intermittent=True) for c in child if _local(c.tag) == "channel"
                )
        if not channels and element.get("href"):
            target = self.reference(element.get("href", ""), depth + 1)
            if target is not None:
                return self.format_of(target, None, depth + 1)
        return tuple(channels) if channels else _DEFAULT_FORMAT

    def format_of(
        self,
        element: ElementTree.Element,
        inherited: tuple[Channel, ...] | None,
        depth: int = 0,
    ) -> tuple[Channel, ...]:
        """The trace format a context, ink source or trace format element stands for."""
        kind = _local(element.tag)
        if kind == "traceFormat":
            return self.trace_format(element, depth)
        for child in element:
            if _local(child.tag) == "traceFormat":
                return _with_properties(self.trace_format(child, depth), element)
        if kind == "context":
            for child in element:
                if _local(child.tag) == "inkSource":
                    return self.format_of(child, inherited, depth + 1)
            for attribute in ("traceFormatRef", "inkSourceRef", "contextRef"):
                uri = element.get(attribute)
                if uri:
                    target = self.reference(uri, depth + 1)
                    if target is None:
                        return _DEFAULT_FORMAT
                    return self.format_of(target, inherited, depth + 1)
        if kind == "inkSource":
            return _DEFAULT_FORMAT
        return inherited if inherited is not None else _DEFAULT_FORMAT

    def context_format(
        self, uri: str | None, inherited: tuple[Channel, ...]
    ) -> tuple[Channel, ...]:
        if not uri:
            return inherited
        target = self.reference(uri, 0)
        if target is None:
            return _DEFAULT_FORMAT
        return self.format_of(target, inherited)


_PER_MILLIMETRE = {"1/mm": 1.0, "1/cm": 0.1, "1/m": 0.001, "1/in": 1 / 25.4}


def _with_properties(
    channels: tuple[Channel, ...], holder: ElementTree.Element
) -> tuple[Channel, ...]:
    """Channels with the ``resolution`` their ink source's ``channelProperties`` declare."""
    resolutions: dict[str, float] = {}
    for properties in holder:
        if _local(properties.tag) != "channelProperties":
            continue
        for item in properties:
            value = _float_attribute(item, "value")
            factor = _PER_MILLIMETRE.get(item.get("units", "1/mm"))
            if item.get("name") == "resolution" and value and value > 0 and factor:
                resolutions[item.get("channel", "")] = value * factor
    if not resolutions:
        return channels
    return tuple(replace(c, resolution=resolutions.get(c.name, c.resolution)) for c in channels)


def _channel(element: ElementTree.Element, intermittent: bool) -> Channel:
    return Channel(
        name=element.get("name", ""),
        type=element.get("type", "decimal"),
        units=element.get("units"),
        minimum=_float_attribute(element, "min"),
        maximum=_float_attribute(element, "max"),
        intermittent=intermittent,
    )


@dataclass(slots=True)
class _RawTrace:
    """One decoded trace before times and pressure are settled."""

    points: np.ndarray  # (N, 2) float
    times: np.ndarray | None  # (N,) float seconds, NaN where unknown; None: no T channel
    force: np.ndarray | None  # (N,) float as written, NaN where unknown; None: no F channel
    force_scaled: bool  # True when ``force`` is already 0..1 by a declared range


def _load(source: str | Path | bytes) -> tuple[bytes, str]:
    if isinstance(source, bytes):
        return source, "<InkML data>"
    if isinstance(source, str) and source.lstrip().startswith("<"):
        return source.encode("utf-8"), "<InkML text>"
    path = Path(source)
    try:
        return read_regular_bytes(path), str(path)
    except FileRefused as error:
        raise UnusableInput(str(error)) from None
    except FileNotFoundError:
        raise UnusableInput(f"{path}: no such file") from None
    except IsADirectoryError:
        raise UnusableInput(f"{path}: is a folder, not an InkML file") from None
    except OSError as error:
        raise UnusableInput(f"{path}: cannot read it ({error.strerror or error})") from None


def read_inkml(
    source: str | Path | bytes, *, surface: tuple[int, int] | None = None
) -> list[Stroke]:
    """The pen-down traces of an InkML document, in document order, as strokes.

    ``source`` is a path, or the document itself as bytes (or as a str
    beginning with ``<``). At least one stroke, or ``UnusableInput``.
    With ``surface``, traces in device units (X and Y declared
    ``units="dev"`` with ``min``/``max``, as :func:`write_device_inkml`
    writes them) are mapped onto a surface of that size; without it every
    coordinate is returned as written.
    """
    data, name = _load(source)
    try:
        root = ElementTree.fromstring(data)
    except ElementTree.ParseError as error:
        line, column = getattr(error, "position", (0, 0))
        reason = str(error).split(":")[0]
        raise UnusableInput(
            f"{name}: broken XML at line {line}, column {column + 1}: {reason}"
        ) from None
    except (LookupError, ValueError) as error:  # e.g. an unknown declared encoding
        raise UnusableInput(f"{name}: cannot read the XML ({error})") from None
    if _local(root.tag) != "ink":
        raise UnusableInput(f"{name}: not an InkML document (the root element is not <ink>)")
    document = _Document(root, name)
    raw: list[_RawTrace] = []
    trace_index: dict[str, int] = {}
    for trace, channels in _traces(document, root, _DEFAULT_FORMAT):
        decoded = _decode_element(document, trace, channels, len(raw) + 1, surface)
        if decoded is None:
            continue
        continuation = trace.get("continuation", "")
        prior = trace.get("priorRef", "").lstrip("#")
        if continuation in ("middle", "end") and prior in trace_index:
            _extend(raw[trace_index[prior]], decoded)
            index = trace_index[prior]
        else:
            raw.append(decoded)
            index = len(raw) - 1
        identifier = trace.get(_XML_ID) or trace.get("id")
        if identifier:
            trace_index[identifier] = index
    if not raw:
        raise UnusableInput(f"{name}: no traces (nothing was drawn)")
    return _settle(raw)


#: Deepest ``<traceGroup>`` nesting read (far beyond any drawing program's).
MAX_GROUP_DEPTH = 64


def _traces(
    document: _Document,
    parent: ElementTree.Element,
    inherited: tuple[Channel, ...],
    depth: int = 0,
) -> Iterator[tuple[ElementTree.Element, tuple[Channel, ...]]]:
    """Every drawable trace under ``parent`` in document order, with its trace format."""
    if depth > MAX_GROUP_DEPTH:
        raise UnusableInput(f"{document.name}: trace groups nest deeper than {MAX_GROUP_DEPTH}")
    current = inherited
    for child in parent:
        kind = _local(child.tag)
        if kind == "trace":
            yield child, document.context_format(child.get("contextRef"), current)
        elif kind == "traceGroup":
            group = document.context_format(child.get("contextRef"), current)
            yield from _traces(document, child, group, depth + 1)
        elif kind == "context" and _local(parent.tag) == "ink":
            # A context in the stream becomes the current one for what follows.
            current = document.format_of(child, current)
        elif kind == "traceFormat" and _local(parent.tag) == "ink":
            current = document.trace_format(child)


def _device_to_surface(
    points: np.ndarray, x: Channel, y: Channel, surface: tuple[int, int]
) -> np.ndarray:
    """Points ``(N, 2)`` in device units (X and Y ``units="dev"`` with ranges) on ``surface``.

    The declared area is fitted in keeping its physical aspect (from the
    resolutions, else the ranges), letterboxed and centred, as a live tablet
    is; other points are returned as they are.
    """
    declared = (x.minimum, x.maximum, y.minimum, y.maximum)
    if x.units != "dev" or y.units != "dev" or any(v is None for v in declared):
        return points
    x_min, x_max, y_min, y_max = (float(v) for v in declared)  # type: ignore[arg-type]
    if x_max <= x_min or y_max <= y_min:
        return points
    width = (x_max - x_min) / (x.resolution or 1.0)
    height = (y_max - y_min) / (y.resolution or 1.0)
    if not (x.resolution and y.resolution):
        width, height = x_max - x_min, y_max - y_min
    scale = min(surface[0] / width, surface[1] / height)  # pixels per physical unit
    left = (surface[0] - width * scale) / 2
    top = (surface[1] - height * scale) / 2
    mapped = np.empty_like(points)
    mapped[:, 0] = left + (points[:, 0] - x_min) / (x_max - x_min) * width * scale
    mapped[:, 1] = top + (points[:, 1] - y_min) / (y_max - y_min) * height * scale
    return mapped


def _decode_element(
    document: _Document,
    trace: ElementTree.Element,
    channels: tuple[Channel, ...],
    number: int,
    surface: tuple[int, int] | None = None,
) -> _RawTrace | None:
    if trace.get("type", "penDown") == "penUp":
        return None
    names = [c.name for c in channels]
    if "X" not in names or "Y" not in names:
        raise UnusableInput(f"{document.name}: trace {number} has no X and Y channels")
    regular = sum(1 for c in channels if not c.intermittent)
    try:
        values = decode_trace(trace.text or "", len(channels), regular)
    except ValueError as error:
        raise UnusableInput(f"{document.name}: trace {number}: {error}") from None
    if len(values) == 0:
        return None
    x, y = names.index("X"), names.index("Y")
    points = values[:, [x, y]]
    if np.isinf(points).any():
        raise UnusableInput(f"{document.name}: trace {number} has a non-finite coordinate")
    if surface is not None:
        points = _device_to_surface(points, channels[x], channels[y], surface)
    keep = ~np.isnan(points).any(axis=1)  # '?' coordinates: the point is not known
    if not keep.any():
        return None
    times: np.ndarray | None = None
    if "T" in names:
        channel = channels[names.index("T")]
        # Device-specific units ("dev", as Microsoft Office writes) are read as
        # the default, milliseconds, rather than refusing an otherwise good file.
        scale = _TIME_UNITS.get((channel.units or "ms").strip(), 1e-3)
        offset = _float_attribute(trace, "timeOffset") or 0.0
        times = (values[:, names.index("T")] + offset) * scale
        if np.isinf(times).any():
            raise UnusableInput(f"{document.name}: trace {number} has a non-finite time")
        times = _fill(times)[keep]  # interpolated over all points, known or not
    force: np.ndarray | None = None
    scaled = False
    if "F" in names:
        channel = channels[names.index("F")]
        force = values[keep, names.index("F")]
        if channel.maximum is not None:
            low = channel.minimum if channel.minimum is not None else 0.0
            span = channel.maximum - low
            if span > 0:
                force = (force - low) / span
                scaled = True
    return _RawTrace(points[keep], times, force, scaled)


def _extend(target: _RawTrace, more: _RawTrace) -> None:
    target.points = np.vstack([target.points, more.points])
    if target.times is not None and more.times is not None:
        target.times = np.concatenate([target.times, more.times])
    else:
        target.times = None
    if target.force is not None and more.force is not None:
        target.force = np.concatenate([target.force, more.force])
    else:
        target.force = None


def _fill(values: np.ndarray) -> np.ndarray:
    """Unknown (NaN) entries linearly interpolated from their known neighbours."""
    unknown = np.isnan(values)
    if not unknown.any() or unknown.all():
        return values
    index = np.arange(len(values))
    filled = values.copy()
    filled[unknown] = np.interp(index[unknown], index[~unknown], values[~unknown])
    return filled


def _settle(raw: list[_RawTrace]) -> list[Stroke]:
    unscaled = [t.force for t in raw if t.force is not None and not t.force_scaled]
    finite = [f[np.isfinite(f)] for f in unscaled]
    largest = max((float(f.max()) for f in finite if len(f)), default=1.0)
    divisor = largest if largest > 1.0 else 1.0
    strokes: list[Stroke] = []
    clock = 0.0
    period = 1.0 / NOMINAL_RATE
    for trace in raw:
        n = len(trace.points)
        times = None if trace.times is None else _fill(trace.times)
        if times is None or np.isnan(times).all():
            times = clock + np.arange(n) * period
        times = np.maximum.accumulate(times)  # a stroke's times never run backwards
        clock = float(times[-1]) + period
        if trace.force is None:
            pressure = np.ones(n)
        else:
            force = _fill(trace.force)
            force = np.where(np.isnan(force), 1.0, force)
            if not trace.force_scaled:
                force = force / divisor
            pressure = np.clip(force, 0.0, 1.0)
        strokes.append(Stroke(trace.points.astype(np.float64), times, pressure))
    return strokes


# ---------------------------------------------------------------- writing


def _number(value: int, decimals: int) -> str:
    """``value / 10**decimals`` written with no trailing zeros (``1250, 2 -> "12.5"``)."""
    if decimals == 0:
        return str(value)
    sign = "-" if value < 0 else ""
    whole, fraction = divmod(abs(value), 10**decimals)
    digits = str(fraction).rjust(decimals, "0").rstrip("0")
    return f"{sign}{whole}.{digits}" if digits else f"{sign}{whole}"


def _numbers(values: np.ndarray, decimals: int) -> list[str]:
    """:func:`_number` over an integer array (the same text, a little faster)."""
    if decimals == 0:
        return [str(v) for v in values.tolist()]
    pattern = f"%.{decimals}f"
    # Exact to the digit: |value| stays far below 2**53 / 10**decimals here.
    return [(pattern % v).rstrip("0").rstrip(".") for v in (values / 10**decimals).tolist()]


def _trace_text(columns: Sequence[tuple[np.ndarray, int]], encoding: str) -> str:
    """Trace text for channels given as (integer values ``(N,)``, decimals) pairs."""
    count = len(columns[0][0])
    rendered = [_numbers(values, d) for values, d in columns]
    if encoding == "explicit" or count < 2:
        return ", ".join(map(" ".join, zip(*rendered, strict=True)))
    differences = [_numbers(np.diff(values), d) for values, d in columns]
    points = [" ".join(col[0] for col in rendered)]
    # The first differenced point carries the "'" marks; they stay in force after it.
    points.append("".join("'" + col[0] for col in differences))
    for values in zip(*(col[1:] for col in differences), strict=True):
        # A minus sign separates values by itself: "3-5" rather than "3 -5".
        text = values[0]
        for value in values[1:]:
            text += value if value[0] == "-" else " " + value
        points.append(text)
    return ",".join(points)


def _open_text(destination: str | Path | IO[str] | IO[bytes]) -> tuple[IO[str], bool]:
    if isinstance(destination, (str, Path)):
        try:
            return open(destination, "w", encoding="utf-8", newline="\n"), True
        except OSError as error:
            raise UnusableInput(
                f"{destination}: cannot write it ({error.strerror or error})"
            ) from None
    if isinstance(destination, io.TextIOBase):
        return cast(IO[str], destination), False
    binary = cast(IO[bytes], destination)
    return io.TextIOWrapper(cast(io.BufferedWriter, binary), encoding="utf-8", newline="\n"), False


def _write_document(
    destination: str | Path | IO[str] | IO[bytes],
    source_attributes: str,
    channel_lines: Sequence[str],
    properties: Sequence[str],
    traces: Sequence[str],
) -> None:
    out, owned = _open_text(destination)
    try:
        out.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        out.write(f'<ink xmlns="{INKML_NAMESPACE}">\n')
        out.write("  <definitions>\n")
        out.write('    <context xml:id="ctx0">\n')
        out.write(f'      <inkSource xml:id="src0"{source_attributes}>\n')
        out.write("        <traceFormat>\n")
        for line in channel_lines:
            out.write(f"          {line}\n")
        out.write("        </traceFormat>\n")
        if properties:
            out.write("        <channelProperties>\n")
            for line in properties:
                out.write(f"          {line}\n")
            out.write("        </channelProperties>\n")
        out.write("      </inkSource>\n")
        out.write("    </context>\n")
        out.write("  </definitions>\n")
        for text in traces:
            out.write(f'  <trace contextRef="#ctx0">{text}</trace>\n')
        out.write("</ink>\n")
        out.flush()
    finally:
        if owned:
            out.close()
        elif isinstance(out, io.TextIOWrapper) and not isinstance(destination, io.TextIOBase):
            out.detach()


#: The largest coordinate (pixels) and time span (seconds) :func:`write_inkml` writes:
#: values are written as integers of hundredths and microseconds, exact below 2**53.
MAX_WRITTEN_COORDINATE = 1e12
MAX_WRITTEN_SECONDS = 1e9


def write_inkml(
    strokes: Sequence[Stroke],
    destination: str | Path | IO[str] | IO[bytes],
    *,
    encoding: Literal["explicit", "difference"] = "explicit",
    decimals: int = 2,
    time_origin: float | None = None,
) -> None:
    """Write ``strokes`` as InkML with channels X, Y, T (ms) and F (0..1).

    X and Y keep ``decimals`` decimals, T is milliseconds from
    ``time_origin`` (default: the first point) to the microsecond, F four
    decimals. ``encoding="difference"`` writes first differences after each
    trace's first point (smaller files; read back the same). A coordinate or
    time it could not write exactly (:data:`MAX_WRITTEN_COORDINATE`,
    :data:`MAX_WRITTEN_SECONDS`) is ``UnusableInput``, never a wrapped number.
    """
    if not strokes:
        raise UnusableInput("no strokes to write")
    origin = float(strokes[0].times[0]) if time_origin is None else time_origin
    traces = []
    for stroke in strokes:
        if not (np.isfinite(stroke.points).all() and np.isfinite(stroke.times).all()):
            raise UnusableInput("a stroke has a non-finite coordinate or time")
        if np.abs(stroke.points).max() > MAX_WRITTEN_COORDINATE:
            raise UnusableInput(
                f"a coordinate beyond ±{MAX_WRITTEN_COORDINATE:g} px cannot be written to InkML"
            )
        if np.abs(stroke.times - origin).max() > MAX_WRITTEN_SECONDS:
            raise UnusableInput(
                f"a time more than {MAX_WRITTEN_SECONDS:g} s from the first cannot be written"
            )
        columns = [
            (np.rint(stroke.points[:, 0] * 10**decimals).astype(np.int64), decimals),
            (np.rint(stroke.points[:, 1] * 10**decimals).astype(np.int64), decimals),
            (np.rint((stroke.times - origin) * 1e6).astype(np.int64), 3),
            (np.rint(np.clip(stroke.pressure, 0, 1) * 1e4).astype(np.int64), 4),
        ]
        traces.append(_trace_text(columns, encoding))
    channels = [
        '<channel name="X" type="decimal"/>',
        '<channel name="Y" type="decimal"/>',
        '<channel name="T" type="decimal" units="ms"/>',
        '<channel name="F" type="decimal" min="0" max="1"/>',
    ]
    _write_document(destination, ' description="motion-doodles"', channels, [], traces)


def pen_down_runs(recording: Recording) -> list[tuple[RawPenFrame, ...]]:
    """The recording's frames grouped into pen-down strokes (consecutive tip-down frames)."""
    runs: list[tuple[RawPenFrame, ...]] = []
    current: list[RawPenFrame] = []
    for frame in recording.frames:
        if frame.tip_down:
            current.append(frame)
        elif current:
            runs.append(tuple(current))
            current = []
    if current:
        runs.append(tuple(current))
    return runs


def _attribute(value: str) -> str:
    return (
        value.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;").replace(">", "&gt;")
    )


def write_device_inkml(
    recording: Recording,
    destination: str | Path | IO[str] | IO[bytes],
    *,
    encoding: Literal["explicit", "difference"] = "explicit",
) -> None:
    """Write a device recording as InkML in raw device units, as ``convert`` does.

    One trace per pen-down stroke, one point per frame while the tip is
    down; X and Y in device units with the ranges the device declares as the
    channels' ``min``/``max``; F normalised to 0..1 by the pressure maximum;
    T in ms from the recording's first frame. ``UnusableInput`` when the pen
    never touched.
    """
    runs = pen_down_runs(recording)
    if not runs:
        raise UnusableInput(f"{recording.name or 'the recording'}: the pen never touched")
    ranges = recording.ranges
    origin = recording.frames[0].time
    pressure_max = max(1, ranges.pressure_max)
    traces = []
    for run in runs:
        columns = [
            (np.array([f.x for f in run], dtype=np.int64), 0),
            (np.array([f.y for f in run], dtype=np.int64), 0),
            (np.rint((np.array([f.time for f in run]) - origin) * 1e6).astype(np.int64), 3),
            (
                np.rint(
                    np.clip(np.array([f.pressure for f in run]) / pressure_max, 0, 1) * 1e4
                ).astype(np.int64),
                4,
            ),
        ]
        traces.append(_trace_text(columns, encoding))
    channels = [
        f'<channel name="X" type="integer" units="dev" min="{ranges.x_min}" max="{ranges.x_max}"/>',
        f'<channel name="Y" type="integer" units="dev" min="{ranges.y_min}" max="{ranges.y_max}"/>',
        '<channel name="T" type="decimal" units="ms"/>',
        '<channel name="F" type="decimal" min="0" max="1"/>',
    ]
    properties = []
    for axis, low, high, size in (
        ("X", ranges.x_min, ranges.x_max, ranges.width_mm),
        ("Y", ranges.y_min, ranges.y_max, ranges.height_mm),
    ):
        if size:
            resolution = (high - low) / size
            properties.append(
                f'<channelProperty channel="{axis}" name="resolution" '
                f'value="{resolution:.4g}" units="1/mm"/>'
            )
    source = (
        f' model="{_attribute(recording.name)}"'
        f' description="device recording, USB {recording.vendor_id:04x}:'
        f'{recording.product_id:04x}"'
    )
    _write_document(destination, source, channels, properties, traces)
