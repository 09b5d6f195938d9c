"""HID report descriptor parser: items in, fields and the collection tree out.

What it is for: turning the bytes a HID device declares about itself (its
*report descriptor*) into :class:`ReportField` values (where each value sits in
a report, how wide, which usage, which logical and physical range) and the
tree of :class:`Collection` values, so :mod:`drivers.hid.digitizer` can find
the pen and decode its reports. It must not touch devices or decode reports.

Byte layout (Device Class Definition for HID 1.11, section 6.2.2):

- **Short item** (6.2.2.2): one prefix byte, then 0, 1, 2 or 4 data bytes,
  little-endian. Prefix bits 0-1 ``bSize`` (0, 1, 2, and 3 meaning 4 bytes),
  bits 2-3 ``bType`` (0 main, 1 global, 2 local, 3 reserved), bits 4-7
  ``bTag``.
- **Long item** (6.2.2.3): prefix ``0xFE``, then ``bDataSize``,
  ``bLongItemTag`` and that many data bytes. No long item tags are defined;
  they are skipped.
- **Main items** (6.2.2.4), tags: ``0x8`` Input, ``0x9`` Output, ``0xB``
  Feature, ``0xA`` Collection, ``0xC`` End Collection. Input/Output/Feature
  data bits (6.2.2.5): bit 0 Constant (else Data), bit 1 Variable (else
  Array), bit 2 Relative, bit 3 Wrap, bit 4 Non Linear, bit 5 No Preferred,
  bit 6 Null State, bit 7 Volatile, bit 8 Buffered Bytes. Collection types
  (6.2.2.6): 0 Physical, 1 Application, 2 Logical, 3 Report, 4 Named Array,
  5 Usage Switch, 6 Usage Modifier.
- **Global items** (6.2.2.7), tags: ``0x0`` Usage Page, ``0x1`` Logical
  Minimum, ``0x2`` Logical Maximum, ``0x3`` Physical Minimum, ``0x4``
  Physical Maximum, ``0x5`` Unit Exponent (a 4-bit two's-complement nibble),
  ``0x6`` Unit, ``0x7`` Report Size (bits), ``0x8`` Report ID, ``0x9``
  Report Count, ``0xA`` Push, ``0xB`` Pop. Minima and maxima are signed
  (two's complement in the item's size). As the Linux kernel does
  (``hid-core.c``), a maximum is read unsigned when its minimum is not
  negative, because many devices write ``Logical Maximum (255)`` as the one
  byte ``0xFF``.
- **Local items** (6.2.2.8), tags: ``0x0`` Usage, ``0x1`` Usage Minimum,
  ``0x2`` Usage Maximum, then designator and string indices and ``0xA``
  Delimiter (ignored here). A 4-byte usage is an *extended usage* carrying its
  own page in the high 16 bits; a shorter one takes the current Usage Page.
  Local items are cleared after each main item.
- **Reports** (5.6, 8.1): when a descriptor declares any Report ID, every
  report starts with its one-byte id and fields follow it; otherwise reports
  carry data only. Fields of one report type and id are packed in order, least
  significant bit first. :attr:`ReportField.bit_offset` counts from the
  first byte of the report as read from the device (the id byte included), so
  decoders slice the buffer they read directly.
- **Usages for variable fields** (6.2.2.8, remarks): the n-th element takes
  the n-th usage; when there are fewer usages than elements the last one
  repeats.

Malformed input raises :class:`DescriptorError` (a ``ValueError``), never
anything else.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

__all__ = [
    "Collection",
    "DescriptorError",
    "ReportDescriptor",
    "ReportField",
    "parse_report_descriptor",
]

# Main item tags.
_INPUT, _OUTPUT, _COLLECTION, _FEATURE, _END_COLLECTION = 0x8, 0x9, 0xA, 0xB, 0xC
# Global item tags.
_USAGE_PAGE, _LOGICAL_MIN, _LOGICAL_MAX, _PHYSICAL_MIN, _PHYSICAL_MAX = 0, 1, 2, 3, 4
_UNIT_EXPONENT, _UNIT, _REPORT_SIZE, _REPORT_ID, _REPORT_COUNT, _PUSH, _POP = 5, 6, 7, 8, 9, 10, 11
# Local item tags.
_USAGE, _USAGE_MIN, _USAGE_MAX = 0, 1, 2

_REPORT_TYPES = {_INPUT: "input", _OUTPUT: "output", _FEATURE: "feature"}
#: Largest report the kernel accepts (HID_MAX_BUFFER_SIZE, 16 KiB), in bits.
_MAX_REPORT_BITS = 16384 * 8
#: At most this many usages are kept per main item (a fuzzed Usage Minimum 0,
#: Maximum 0xFFFFFFFF would otherwise expand to four billion).
_MAX_USAGES = 4096
_MAX_DEPTH = 64

#: Flag bits of Input/Output/Feature items (HID 1.11, 6.2.2.5).
FLAG_CONSTANT = 0x01
FLAG_VARIABLE = 0x02
FLAG_RELATIVE = 0x04
FLAG_NULL_STATE = 0x40


class DescriptorError(ValueError):
    """The report descriptor is malformed; the message says what and at which byte."""


@dataclass(frozen=True, slots=True)
class Collection:
    """One Collection ... End Collection: its type, usage, parent index, depth."""

    index: int
    kind: int
    usage: int
    parent: int | None
    depth: int

    @property
    def kind_name(self) -> str:
        names = ("physical", "application", "logical", "report", "named array")
        return names[self.kind] if self.kind < len(names) else f"0x{self.kind:02x}"


@dataclass(frozen=True, slots=True)
class ReportField:
    """One Input, Output or Feature main item: ``count`` values of ``bit_size`` bits.

    ``usages`` holds one usage per element for a variable field (expanded as
    the spec says), or the possible usages for an array field. ``collection``
    is the index of the innermost enclosing collection (or None).
    """

    report_type: str
    report_id: int
    bit_offset: int
    bit_size: int
    count: int
    usages: tuple[int, ...]
    flags: int
    logical_minimum: int
    logical_maximum: int
    physical_minimum: int
    physical_maximum: int
    unit_exponent: int
    unit: int
    collection: int | None

    @property
    def is_constant(self) -> bool:
        return bool(self.flags & FLAG_CONSTANT)

    @property
    def is_variable(self) -> bool:
        return bool(self.flags & FLAG_VARIABLE)

    @property
    def is_array(self) -> bool:
        return not self.flags & FLAG_VARIABLE

    @property
    def is_relative(self) -> bool:
        return bool(self.flags & FLAG_RELATIVE)

    @property
    def is_signed(self) -> bool:
        """Values are two's complement when the logical minimum is negative."""
        return self.logical_minimum < 0

    def element_usage(self, element: int) -> int:
        """The usage of the element-th value of a variable field (0 if none declared)."""
        if not self.usages:
            return 0
        return self.usages[min(element, len(self.usages) - 1)]

    def element_offset(self, element: int) -> int:
        return self.bit_offset + element * self.bit_size


@dataclass(frozen=True)
class ReportDescriptor:
    """A parsed report descriptor.

    ``fields`` in declaration order; ``collections`` by index (parents before
    children); ``uses_report_ids`` tells whether reports carry an id byte;
    ``report_bits`` maps ``(report_type, report_id)`` to the report's length
    in bits without the id byte.
    """

    fields: tuple[ReportField, ...]
    collections: tuple[Collection, ...]
    uses_report_ids: bool
    report_bits: dict[tuple[str, int], int] = field(default_factory=dict)

    def report_length(self, report_type: str, report_id: int) -> int:
        """Bytes of one report as read from the device, id byte included."""
        bits = self.report_bits.get((report_type, report_id), 0)
        return (bits + 7) // 8 + (1 if self.uses_report_ids else 0)

    def collection_chain(self, index: int | None) -> tuple[Collection, ...]:
        """The collection at ``index`` and all its ancestors, innermost first."""
        chain: list[Collection] = []
        while index is not None:
            collection = self.collections[index]
            chain.append(collection)
            index = collection.parent
        return tuple(chain)

    def application_of(self, index: int | None) -> Collection | None:
        """The outermost collection enclosing ``index`` (normally an Application)."""
        chain = self.collection_chain(index)
        return chain[-1] if chain else None

    def input_fields(self) -> tuple[ReportField, ...]:
        return tuple(f for f in self.fields if f.report_type == "input")


@dataclass(slots=True)
class _Globals:
    usage_page: int = 0
    logical_minimum: int = 0
    logical_maximum: int = 0
    physical_minimum: int = 0
    physical_maximum: int = 0
    unit_exponent: int = 0
    unit: int = 0
    report_size: int = 0
    report_id: int = 0
    report_count: int = 0
    # The raw maxima (value, size), read once their minimum is known.
    raw_logical_maximum: tuple[int, int] = (0, 0)
    raw_physical_maximum: tuple[int, int] = (0, 0)


def _signed(value: int, size: int) -> int:
    bits = size * 8
    if size and value & (1 << (bits - 1)):
        return value - (1 << bits)
    return value


def _unit_exponent(value: int, size: int) -> int:
    # HID 1.11, 6.2.2.7: a nibble, 0x8..0xF meaning -8..-1; some devices send
    # a full signed byte instead (e.g. 0xFE), which the same rule reads right.
    if value <= 0xF:
        return value - 16 if value & 0x8 else value
    return _signed(value, size)


def parse_report_descriptor(data: bytes | bytearray | memoryview) -> ReportDescriptor:
    """Parse a report descriptor; raise :class:`DescriptorError` if it is malformed."""
    data = bytes(data)
    fields: list[ReportField] = []
    collections: list[Collection] = []
    open_collections: list[int] = []
    state = _Globals()
    stack: list[_Globals] = []
    usages: list[int] = []
    usage_minimum: int | None = None
    report_bits: dict[tuple[str, int], int] = {}
    uses_report_ids = False

    position = 0
    length = len(data)
    while position < length:
        prefix = data[position]
        if prefix == 0xFE:  # long item
            if position + 2 >= length:
                raise DescriptorError(f"long item cut off at byte {position}")
            position += 3 + data[position + 1]
            if position > length:
                raise DescriptorError("long item runs past the end of the descriptor")
            continue
        size = (0, 1, 2, 4)[prefix & 0x3]
        item_type = (prefix >> 2) & 0x3
        tag = prefix >> 4
        if position + 1 + size > length:
            raise DescriptorError(f"item 0x{prefix:02x} at byte {position} is cut off")
        value = int.from_bytes(data[position + 1 : position + 1 + size], "little")
        item_at = position
        position += 1 + size

        if item_type == 0:  # main
            if tag in _REPORT_TYPES:
                report_type = _REPORT_TYPES[tag]
                key = (report_type, state.report_id)
                offset = report_bits.get(key, 0)
                total = state.report_size * state.report_count
                if offset + total > _MAX_REPORT_BITS:
                    raise DescriptorError(
                        f"report {state.report_id} grows past 16 KiB at byte {item_at}"
                    )
                report_bits[key] = offset + total
                if usage_minimum is not None:
                    # A Usage Minimum without its Maximum names one usage.
                    usages.append(usage_minimum)
                fields.append(
                    ReportField(
                        report_type=report_type,
                        report_id=state.report_id,
                        bit_offset=offset,
                        bit_size=state.report_size,
                        count=state.report_count,
                        usages=tuple(usages[:_MAX_USAGES]),
                        flags=value,
                        logical_minimum=state.logical_minimum,
                        logical_maximum=state.logical_maximum,
                        physical_minimum=state.physical_minimum,
                        physical_maximum=state.physical_maximum,
                        unit_exponent=state.unit_exponent,
                        unit=state.unit,
                        collection=open_collections[-1] if open_collections else None,
                    )
                )
            elif tag == _COLLECTION:
                if len(open_collections) >= _MAX_DEPTH:
                    raise DescriptorError(f"collections nested too deep at byte {item_at}")
                collection_usage = usages[0] if usages else (usage_minimum or 0)
                collections.append(
                    Collection(
                        index=len(collections),
                        kind=value & 0xFF,
                        usage=collection_usage,
                        parent=open_collections[-1] if open_collections else None,
                        depth=len(open_collections),
                    )
                )
                open_collections.append(len(collections) - 1)
            elif tag == _END_COLLECTION:
                if not open_collections:
                    raise DescriptorError(f"End Collection without a Collection at byte {item_at}")
                open_collections.pop()
            else:
                raise DescriptorError(f"unknown main item tag 0x{tag:x} at byte {item_at}")
            usages = []
            usage_minimum = None
        elif item_type == 1:  # global
            if tag == _USAGE_PAGE:
                state.usage_page = value & 0xFFFF
            elif tag == _LOGICAL_MIN:
                state.logical_minimum = _signed(value, size)
                state.logical_maximum = _maximum(state.raw_logical_maximum, state.logical_minimum)
            elif tag == _LOGICAL_MAX:
                state.raw_logical_maximum = (value, size)
                state.logical_maximum = _maximum(state.raw_logical_maximum, state.logical_minimum)
            elif tag == _PHYSICAL_MIN:
                state.physical_minimum = _signed(value, size)
                state.physical_maximum = _maximum(
                    state.raw_physical_maximum, state.physical_minimum
                )
            elif tag == _PHYSICAL_MAX:
                state.raw_physical_maximum = (value, size)
                state.physical_maximum = _maximum(
                    state.raw_physical_maximum, state.physical_minimum
                )
            elif tag == _UNIT_EXPONENT:
                state.unit_exponent = _unit_exponent(value, size)
            elif tag == _UNIT:
                state.unit = value
            elif tag == _REPORT_SIZE:
                state.report_size = value
            elif tag == _REPORT_ID:
                if not 1 <= value <= 255:
                    raise DescriptorError(f"report id {value} out of 1..255 at byte {item_at}")
                state.report_id = value
                uses_report_ids = True
            elif tag == _REPORT_COUNT:
                state.report_count = value
            elif tag == _PUSH:
                if len(stack) >= _MAX_DEPTH:
                    raise DescriptorError(f"Push nested too deep at byte {item_at}")
                stack.append(replace(state))
            elif tag == _POP:
                if not stack:
                    raise DescriptorError(f"Pop without Push at byte {item_at}")
                state = stack.pop()
            else:
                raise DescriptorError(f"unknown global item tag 0x{tag:x} at byte {item_at}")
        elif item_type == 2:  # local
            if tag == _USAGE:
                usages.append(value if size == 4 else (state.usage_page << 16) | value)
            elif tag == _USAGE_MIN:
                usage_minimum = value if size == 4 else (state.usage_page << 16) | value
            elif tag == _USAGE_MAX:
                maximum = value if size == 4 else (state.usage_page << 16) | value
                first = usage_minimum if usage_minimum is not None else maximum
                room = _MAX_USAGES - len(usages)
                if room > 0 and maximum >= first:
                    usages.extend(range(first, min(maximum, first + room - 1) + 1))
                usage_minimum = None
            # designators, strings and delimiters carry nothing a decoder needs
        else:
            raise DescriptorError(f"reserved item type at byte {item_at}")

    if uses_report_ids:
        fields = [replace(f, bit_offset=f.bit_offset + 8) for f in fields]
    return ReportDescriptor(
        fields=tuple(fields),
        collections=tuple(collections),
        uses_report_ids=uses_report_ids,
        report_bits=report_bits,
    )


def _maximum(raw: tuple[int, int], minimum: int) -> int:
    value, size = raw
    return value if minimum >= 0 else _signed(value, size)
