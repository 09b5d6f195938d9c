"""The report descriptor parser: item format, globals, locals, collections, malformed input."""

from __future__ import annotations

import contextlib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.hid.descriptor import (
    DescriptorError,
    ReportDescriptor,
    parse_report_descriptor,
)
from drivers.hid.usages import usage, usage_name

# A pen with report id 7: 3 switch bits + 5 padding, 16-bit X/Y (signed
# physical range, pushed units), 12-bit pressure, signed 8-bit tilts.
PEN = bytes.fromhex(
    "05 0d 09 02 a1 01 85 07 09 20 a0"  # Digitizers / Pen app, report 7, Stylus physical
    "14 25 01 75 01 95 03 09 42 09 44 09 32 81 02"  # Tip, Barrel, In Range: 1 bit each
    "95 05 81 03"  # 5 constant padding bits
    "a4 05 01 65 11 55 0e 34 46 10 27 26 ff 7f 75 10 95 01 09 30 81 02"  # push; X 0..32767
    "09 31 81 02 b4"  # Y, then pop
    "09 30 75 0c 95 01 26 ff 0f 81 02"  # Tip Pressure 12 bits, 0..4095 (Pop restored count 5)
    "75 04 95 01 81 03"  # 4 bits padding
    "15 c4 25 3c 35 c4 45 3c 65 14 55 00 75 08 95 02 09 3d 09 3e 81 02"  # tilts -60..60 deg
    "c0 c0"
)


def test_pen_fields_have_the_declared_layout() -> None:
    descriptor = parse_report_descriptor(PEN)
    assert descriptor.uses_report_ids
    by_usage = {f.usages[0]: f for f in descriptor.input_fields() if f.usages}
    tip = by_usage[usage("Digitizers", "Tip Switch")]
    assert (tip.report_id, tip.bit_offset, tip.bit_size, tip.count) == (7, 8, 1, 3)
    assert tip.usages == (
        usage("Digitizers", "Tip Switch"),
        usage("Digitizers", "Barrel Switch"),
        usage("Digitizers", "In Range"),
    )
    x = by_usage[usage("Generic Desktop", "X")]
    assert (x.bit_offset, x.bit_size, x.logical_maximum, x.physical_maximum) == (
        16,
        16,
        32767,
        10000,
    )
    assert (x.unit, x.unit_exponent) == (0x11, -2)
    y = by_usage[usage("Generic Desktop", "Y")]
    assert y.bit_offset == 32 and y.unit == 0x11
    pressure = by_usage[usage("Digitizers", "Tip Pressure")]
    # Pop restored the unit and exponent pushed before X.
    assert (pressure.bit_offset, pressure.bit_size, pressure.unit, pressure.unit_exponent) == (
        48,
        12,
        0,
        0,
    )
    tilt = by_usage[usage("Digitizers", "X Tilt")]
    assert tilt.is_signed and (tilt.logical_minimum, tilt.logical_maximum) == (-60, 60)
    assert tilt.bit_offset == 64 and tilt.element_usage(1) == usage("Digitizers", "Y Tilt")
    assert descriptor.report_length("input", 7) == 10
    padding = [f for f in descriptor.input_fields() if f.is_constant]
    assert [p.bit_size * p.count for p in padding] == [5, 4]


def test_collection_tree() -> None:
    descriptor = parse_report_descriptor(PEN)
    application, stylus = descriptor.collections
    assert application.kind_name == "application" and application.usage == usage(
        "Digitizers", "Pen"
    )
    assert stylus.kind_name == "physical" and stylus.parent == 0 and stylus.depth == 1
    x = next(
        f for f in descriptor.input_fields() if f.usages[:1] == (usage("Generic Desktop", "X"),)
    )
    assert descriptor.collection_chain(x.collection) == (stylus, application)
    assert descriptor.application_of(x.collection) == application


def test_no_report_ids_means_offsets_from_byte_zero() -> None:
    descriptor = parse_report_descriptor(
        bytes.fromhex("05 01 09 02 a1 01 05 09 19 01 29 03 15 00 25 01 75 01 95 03 81 02 c0")
    )
    (buttons,) = descriptor.fields
    assert not descriptor.uses_report_ids and buttons.bit_offset == 0
    assert [usage_name(u) for u in buttons.usages] == ["Button / 1", "Button / 2", "Button / 3"]
    assert descriptor.report_length("input", 0) == 1


def test_extended_usage_long_item_and_signed_maximum() -> None:
    data = bytes.fromhex(
        "06 00 ff"  # vendor page
        "0b 30 00 01 00"  # 4-byte usage: Generic Desktop X despite the vendor page
        "fe 02 10 aa bb"  # a long item, skipped
        "15 81 25 7f 75 08 95 01 81 06"  # -127..127 relative
        "15 00 25 ff 81 02"  # Logical Maximum 0xFF with minimum 0 reads 255
    )
    first, second = parse_report_descriptor(data).fields
    assert first.usages == (usage("Generic Desktop", "X"),)
    assert first.is_signed and first.is_relative and first.logical_minimum == -127
    assert second.logical_maximum == 255 and not second.is_signed
    assert second.usages == ()  # local items are cleared after each main item


def test_usages_repeat_the_last_for_extra_elements() -> None:
    (field,) = parse_report_descriptor(bytes.fromhex("05 01 09 30 09 31 75 08 95 04 81 02")).fields
    assert [field.element_usage(i) for i in range(4)] == [
        usage("Generic Desktop", "X"),
        usage("Generic Desktop", "Y"),
        usage("Generic Desktop", "Y"),
        usage("Generic Desktop", "Y"),
    ]


def test_reports_are_counted_per_type_and_id() -> None:
    descriptor = parse_report_descriptor(
        bytes.fromhex("85 01 75 08 95 02 81 02 b1 02 85 02 95 03 81 02 85 01 95 01 81 02")
    )
    offsets = [(f.report_type, f.report_id, f.bit_offset) for f in descriptor.fields]
    assert offsets == [("input", 1, 8), ("feature", 1, 8), ("input", 2, 8), ("input", 1, 24)]
    assert descriptor.report_length("input", 1) == 4
    assert descriptor.report_length("feature", 1) == 3


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ("c0", "End Collection without"),
        ("b4", "Pop without Push"),
        ("26 ff", "cut off"),
        ("85 00", "report id 0"),
        ("0c", "reserved item type"),
        ("d0", "unknown main item"),
        ("fe 05 00 01", "long item"),
        ("75 ff 96 ff ff 81 02", "16 KiB"),
    ],
)
def test_malformed_descriptors_raise_descriptor_error(data: str, message: str) -> None:
    with pytest.raises(DescriptorError, match=message):
        parse_report_descriptor(bytes.fromhex(data))


def test_real_descriptors_parse(device_data) -> None:  # type: ignore[no-untyped-def]
    from drivers.hidrecorder import parse_hid_recording

    for path in sorted((device_data / "hid").glob("*.hid")):
        with path.open() as handle:
            for interface in parse_hid_recording(handle):
                descriptor = parse_report_descriptor(interface.descriptor)
                assert descriptor.fields, path.name
                assert all(c.kind <= 6 for c in descriptor.collections)


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=300))
def test_arbitrary_bytes_parse_or_raise_descriptor_error(data: bytes) -> None:
    try:
        descriptor = parse_report_descriptor(data)
    except DescriptorError:
        return
    assert isinstance(descriptor, ReportDescriptor)
    for field in descriptor.fields:
        assert field.bit_offset >= 0 and len(field.usages) <= 4096


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=60))
def test_garbage_appended_to_a_real_descriptor_never_escapes(tail: bytes) -> None:
    with contextlib.suppress(DescriptorError):
        parse_report_descriptor(PEN + tail)
