"""hid-recorder files: every recording decodes to smooth strokes; the writer round-trips."""

from __future__ import annotations

import io
import itertools
import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.hidrecorder import (
    HidRecordingError,
    HidRecordingWriter,
    parse_hid_recording,
    read_hid_recording,
)
from drivers.raw import Recording


def pen_down_strokes(recording: Recording) -> list[list[tuple[int, int]]]:
    strokes: list[list[tuple[int, int]]] = []
    down = False
    for frame in recording.frames:
        if frame.tip_down:
            if not down:
                strokes.append([])
            strokes[-1].append((frame.x, frame.y))
        down = frame.tip_down
    return strokes


@pytest.mark.parametrize(
    "name",
    [
        "Wacom_Bamboo_Pen_056a_00D4.hid",
        "Wacom_Intuos_S_056a_030E.hid",
        "Wacom_Intuos_Pro_S_056a_0314.hid",
        "n-trig_1b96_1000.hid",
    ],
)
def test_every_recording_decodes_to_smooth_strokes_inside_its_range(
    device_data: Path, name: str
) -> None:
    recording = read_hid_recording(device_data / "hid" / name)
    ranges = recording.ranges
    strokes = pen_down_strokes(recording)
    assert len(strokes) >= 4
    diagonal = math.hypot(ranges.x_max - ranges.x_min, ranges.y_max - ranges.y_min)
    for stroke in strokes:
        for x, y in stroke:
            assert ranges.x_min <= x <= ranges.x_max and ranges.y_min <= y <= ranges.y_max
        for (x0, y0), (x1, y1) in itertools.pairwise(stroke):
            # 250 Hz or so: consecutive points are a few percent of the tablet apart at most.
            assert math.hypot(x1 - x0, y1 - y0) < 0.05 * diagonal
    times = [frame.time for frame in recording.frames]
    assert times == sorted(times)
    assert all(0 <= frame.pressure <= ranges.pressure_max for frame in recording.frames)


def test_the_pen_interface_is_chosen(device_data: Path) -> None:
    recording = read_hid_recording(device_data / "hid" / "Wacom_Intuos_Pro_S_056a_0314.hid")
    assert (recording.vendor_id, recording.product_id) == (0x056A, 0x0314)
    assert recording.ranges.x_max == 31496  # the pen's profile, not the touch interface


def test_malformed_and_cut_off_lines_are_skipped() -> None:
    text = (
        "# a comment\nD: 0\nR: 3 85 01 c0\nN: Thing\nI: 3 056a 00d4\nP: usb-1/input0\n"
        "E: 0.000000 2 01 02\nE: nonsense\nE: 0.5 3 01 02\nR: zz\nE: 1.000000 2 01"
    )
    (interface,) = parse_hid_recording(io.StringIO(text))
    assert interface.reports == [(0.0, b"\x01\x02")]
    assert (interface.vendor_id, interface.product_id, interface.name) == (0x056A, 0xD4, "Thing")
    assert interface.descriptor == bytes.fromhex("85 01 c0") and interface.usb_interface == 0


def test_errors_are_one_line_value_errors(tmp_path: Path) -> None:
    with pytest.raises(HidRecordingError, match="cannot read"):
        read_hid_recording(tmp_path / "missing.hid")
    empty = tmp_path / "empty.hid"
    empty.write_text("hello\n")
    with pytest.raises(HidRecordingError, match="not a hid-recorder file"):
        read_hid_recording(empty)
    mouse = tmp_path / "mouse.hid"
    mouse.write_text("R: 8 05 01 09 02 a1 01 c0 00\nN: Mouse\nI: 3 1 2\nE: 0.0 1 00\n")
    with pytest.raises(HidRecordingError, match="declares no pen"):
        read_hid_recording(mouse)


def test_writer_round_trips_a_recording(device_data: Path, tmp_path: Path) -> None:
    source = device_data / "hid" / "n-trig_1b96_1000.hid"
    with source.open() as handle:
        (interface,) = parse_hid_recording(handle)
    output = tmp_path / "copy.hid"
    with output.open("w") as stream:
        writer = HidRecordingWriter(stream)
        writer.header(
            name=interface.name,
            descriptor=interface.descriptor,
            vendor_id=interface.vendor_id,
            product_id=interface.product_id,
        )
        for timestamp, report in interface.reports:
            writer.report(report, timestamp)
    original = read_hid_recording(source)
    copy = read_hid_recording(output)
    assert copy.ranges == original.ranges and copy.name == original.name
    assert [(f.x, f.y, f.pressure, f.tip_down) for f in copy.frames] == [
        (f.x, f.y, f.pressure, f.tip_down) for f in original.frames
    ]
    assert copy.frames[-1].time == pytest.approx(original.frames[-1].time - original_start(source))


def original_start(path: Path) -> float:
    with path.open() as handle:
        (interface,) = parse_hid_recording(handle)
    return interface.reports[0][0]


def test_writer_flushes_every_line() -> None:
    class Counting(io.StringIO):
        flushes = 0

        def flush(self) -> None:
            self.flushes += 1

    stream = Counting()
    writer = HidRecordingWriter(stream)
    writer.report(b"\x01\x02", 10.0)
    writer.report(b"\x01\x03", 10.25)
    assert stream.flushes == 2
    assert stream.getvalue().splitlines() == ["E: 0.000000 2 01 02", "E: 0.250000 2 01 03"]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.text(max_size=40), max_size=20))
def test_arbitrary_lines_never_raise(lines: list[str]) -> None:
    for interface in parse_hid_recording(lines):
        assert all(isinstance(report, bytes) for _, report in interface.reports)


KEYBOARD = "05 01 09 06 a1 01 85 01 05 07 19 e0 29 e7 75 01 95 08 81 02 c0"


def recording_text(vendor_product: str, reports: list[str], descriptor: str = KEYBOARD) -> str:
    size = len(descriptor.split())
    lines = [f"R: {size} {descriptor}", "N: Tablet", f"I: 3 {vendor_product}"]
    lines += [f"E: 0.{i:06d} {len(r.split())} {r}" for i, r in enumerate(reports)]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    ("vendor_product", "reports", "says"),
    [
        # An Intuos2 recorded before the kernel switched it: boot-mouse reports only.
        ("056a 0041", ["01 00 02 fe 00"] * 3, "mouse mode"),
        # An Intuos3 used with its lens cursor: pen report id 2, mouse packets only.
        ("056a 00b1", ["02 c2 09 40 00 00 00 00 00 00", "02 f0 10 00 10 00 00 00 00 00"],
         "puck"),
        # A Bamboo 2FG: the kernel's table knows it as a touch pad.
        ("056a 00d0", ["02 00 00 00 00 00 00 00 00"], "a touch pad with no pen"),
        # Any id no profile names.
        ("056a 7fff", ["01 00 00 00 00 00 00 00 00"], "not a known tablet"),
    ],
)  # fmt: skip
def test_a_recording_without_a_pen_says_why(
    tmp_path: Path, vendor_product: str, reports: list[str], says: str
) -> None:
    path = tmp_path / "tablet.hid"
    path.write_text(recording_text(vendor_product, reports))
    with pytest.raises(HidRecordingError, match=says):
        read_hid_recording(path)
