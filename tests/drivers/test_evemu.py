"""Tests for evemu recordings: the real files in tests/data, variants, writing, recording."""

from __future__ import annotations

import contextlib
import itertools
import math
import os
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drivers.evdev_decode import ABS_PRESSURE, ABS_X, ABS_Y, EV_ABS, EV_KEY, EV_SYN, AbsInfo
from drivers.evemu import (
    EvemuError,
    parse_evemu,
    read_evemu,
    read_evemu_recording,
    record_evemu,
    write_evemu_event,
    write_evemu_header,
)
from drivers.raw import AxisRanges, RawPenFrame, Recording

#: The Linux kernel's table entry for the Intuos4 6x9 (wacom_wac.c), whose
#: recording carries no description: the real range its values must lie in.
INTUOS4_6X9 = AxisRanges(0, 44704, 0, 27940, 2047)

RECORDINGS = {
    "evemu/UC-LOGIC_Tablet_WP5540U_Pen.events": ("UC-LOGIC Tablet WP5540U Pen", 1),
    "evemu/Wacom_Intuos4_6x9.stylus-drag.events": ("Wacom_Intuos4_6x9.stylus-drag", 1),
    "evemu/Genius_EasyPen_i405X.events": ("Genius EasyPen i405X", 0),
    "hid/n-trig_1b96_1000.expected-pen.ev": ("N-trig DuoSense Pen", 7),
}


def runs(frames: tuple[RawPenFrame, ...], key: str) -> list[list[RawPenFrame]]:
    groups = itertools.groupby(frames, key=lambda frame: bool(getattr(frame, key)))
    return [list(group) for flag, group in groups if flag]


@pytest.mark.parametrize("relative", sorted(RECORDINGS))
def test_recording_decodes_to_smooth_strokes_inside_the_range(
    device_data: Path, relative: str
) -> None:
    name, stroke_count = RECORDINGS[relative]
    recording = read_evemu_recording(device_data / relative)
    assert recording.name == name
    assert len(recording.frames) > 300
    declared = INTUOS4_6X9 if "Intuos4" in relative else recording.ranges
    for frame in recording.frames:
        if frame.in_range:
            assert declared.x_min <= frame.x <= declared.x_max
            assert declared.y_min <= frame.y <= declared.y_max
            assert 0 <= frame.pressure <= declared.pressure_max
    diagonal = math.hypot(declared.x_max - declared.x_min, declared.y_max - declared.y_min)
    strokes = runs(recording.frames, "tip_down")
    assert len(strokes) == stroke_count
    # Smooth: while the pen is in range no report jumps more than 2% of the
    # tablet's diagonal, and time only moves forward.
    for stroke in runs(recording.frames, "in_range"):
        for before, after in itertools.pairwise(stroke):
            assert math.hypot(after.x - before.x, after.y - before.y) < 0.02 * diagonal
            assert after.time >= before.time
    for stroke in strokes:
        assert all(frame.pressure > 0 for frame in stroke[1:-1])


def test_uclogic_declares_axes_with_resolution(device_data: Path) -> None:
    recording = read_evemu_recording(device_data / "evemu/UC-LOGIC_Tablet_WP5540U_Pen.events")
    assert (recording.vendor_id, recording.product_id) == (0x5543, 0x0004)
    assert recording.ranges.x_max == 32767 and recording.ranges.pressure_max == 1023
    assert recording.ranges.width_mm == pytest.approx(32767 / 235)


def test_genius_takes_its_description_from_the_sibling_desc(device_data: Path) -> None:
    parsed = read_evemu(device_data / "evemu/Genius_EasyPen_i405X.events")
    assert parsed.name == "Genius EasyPen i405X"
    assert (parsed.vendor_id, parsed.product_id) == (0x0458, 0x5010)
    assert parsed.absinfo[ABS_X] == AbsInfo(0, 14080)
    assert parsed.absinfo[ABS_PRESSURE].maximum == 1023


def test_a_scenario_recording_finds_the_desc_of_its_device(
    device_data: Path, tmp_path: Path
) -> None:
    """The evemu database names recordings ``Name.scenario.events`` beside ``Name.desc``."""
    (tmp_path / "Genius.desc").write_text(
        (device_data / "evemu/Genius_EasyPen_i405X.desc").read_text()
    )
    events = (device_data / "evemu/Genius_EasyPen_i405X.events").read_text()
    (tmp_path / "Genius.hover.events").write_text(events)
    parsed = read_evemu(tmp_path / "Genius.hover.events")
    assert parsed.name == "Genius EasyPen i405X"
    assert parsed.absinfo[ABS_X] == AbsInfo(0, 14080)


EGALAX = """# EVEMU 1.3
N: eGalax Inc. USB TouchController
I: 0003 0eef 0001 0100
P: 00 00 00 00 00 00 00 00
B: 00 0b 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 01 00 00 00 00 00 00 00 00
B: 03 0f 00 00 00 00 00 00 00
A: 00 0 2047 0 0 0
A: 01 0 2047 0 0 0
A: 02 0 2047 0 0 0
A: 03 0 2047 0 0 0
E: 0.000000 0003 0002 1000
E: 0.000000 0003 0003 500
E: 0.000000 0001 014a 1
E: 0.000000 0000 0000 0
E: 0.010000 0003 0002 1010
E: 0.010000 0003 0003 510
E: 0.010000 0000 0000 0
E: 0.020000 0003 0002 1020
E: 0.020000 0001 014a 0
E: 0.020000 0000 0000 0
"""


def test_a_position_on_other_declared_axes_is_used(tmp_path: Path) -> None:
    """An eGalax whose X and Y never move, its position coming on ABS_Z and ABS_RX."""
    path = tmp_path / "egalax.events"
    path.write_text(EGALAX)
    recording = read_evemu_recording(path)
    assert [(f.x, f.y, f.tip_down) for f in recording.frames] == [
        (1000, 500, True),
        (1010, 510, True),
        (1020, 510, False),
    ]
    assert (recording.ranges.x_max, recording.ranges.y_max) == (2047, 2047)


def test_description_only_in_comments(device_data: Path, tmp_path: Path) -> None:
    description = (device_data / "evemu/Genius_EasyPen_i405X.desc").read_text()
    comments = [line for line in description.splitlines() if line.startswith("#")]
    events = (device_data / "evemu/Genius_EasyPen_i405X.events").read_text()
    path = tmp_path / "comments_only.events"
    path.write_text("\n".join(comments) + "\n" + events)
    parsed = read_evemu(path)
    assert not parsed.absinfo
    assert parsed.comment_absinfo[ABS_Y] == AbsInfo(0, 10240, value=0)
    assert parsed.comment_ids == (0x03, 0x458, 0x5010, 0x111)
    recording = read_evemu_recording(path)
    assert recording.name == "Genius EasyPen i405X"
    assert (recording.ranges.x_max, recording.ranges.y_max) == (14080, 10240)
    assert recording.vendor_id == 0x458


def test_ntrig_expected_output_has_pen_and_eraser(device_data: Path) -> None:
    recording = read_evemu_recording(device_data / "hid/n-trig_1b96_1000.expected-pen.ev")
    assert recording.ranges == AxisRanges(0, 9600, 0, 7200, 256, 9600 / 37, 7200 / 50)
    assert any(frame.eraser for frame in recording.frames)
    assert any(frame.buttons for frame in recording.frames)
    first_down = next(frame for frame in recording.frames if frame.tip_down)
    # From the file: BTN_TOUCH 1 with ABS_Y 7156 and pressure 41, X carried over as 80.
    assert (first_down.x, first_down.y, first_down.pressure) == (80, 7156, 41)


def test_malformed_lines_name_the_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.events"
    path.write_text("N: x\nE: 1.0 0003 0000 10\nE: 1.0 zz\n")
    with pytest.raises(EvemuError, match=r"bad.events:3"):
        read_evemu(path)
    empty = tmp_path / "empty.events"
    empty.write_text("# nothing\n")
    with pytest.raises(EvemuError, match="no events"):
        read_evemu(empty)
    with pytest.raises(EvemuError, match="cannot read"):
        read_evemu(tmp_path / "missing.events")
    keys_only = tmp_path / "keys.events"
    keys_only.write_text("E: 1.0 0001 014a 1\nE: 1.0 0000 0000 0\n")
    with pytest.raises(EvemuError, match="not a pen recording"):
        read_evemu_recording(keys_only)


@settings(max_examples=150, deadline=None)
@given(st.text(max_size=300))
def test_fuzz_parse_raises_only_evemu_error(text: str) -> None:
    with contextlib.suppress(EvemuError):
        parse_evemu(text)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(
        st.sampled_from(["E: 1.5 0003 0000 7", "E: 2.0 0000 0000 0", "A: 00 0 10 0 0 0", "# x"])
        | st.text(alphabet="EANIB: 0123456789abcdef.#-\t", max_size=40),
        max_size=30,
    )
)
def test_fuzz_line_soup(lines: list[str]) -> None:
    with contextlib.suppress(EvemuError):
        parse_evemu("\n".join(lines))


def write_recording(path: Path, recording: Recording) -> None:
    absinfo = {
        ABS_X: AbsInfo(recording.ranges.x_min, recording.ranges.x_max, resolution=10),
        ABS_Y: AbsInfo(recording.ranges.y_min, recording.ranges.y_max, resolution=10),
        ABS_PRESSURE: AbsInfo(0, recording.ranges.pressure_max),
    }
    with path.open("w") as stream:
        write_evemu_header(
            stream,
            recording.name,
            (3, recording.vendor_id, recording.product_id, 1),
            absinfo,
            {EV_KEY: [0x14A, 0x140], EV_ABS: [0, 1, 0x18]},
        )
        for frame in recording.frames:
            write_evemu_event(stream, frame.time, EV_KEY, 0x140, int(frame.in_range))
            write_evemu_event(stream, frame.time, EV_KEY, 0x14A, int(frame.tip_down))
            write_evemu_event(stream, frame.time, EV_ABS, ABS_X, frame.x)
            write_evemu_event(stream, frame.time, EV_ABS, ABS_Y, frame.y)
            write_evemu_event(stream, frame.time, EV_ABS, ABS_PRESSURE, frame.pressure)
            write_evemu_event(stream, frame.time, EV_SYN, 0, 0)


def test_written_file_reads_back_the_same_frames(device_data: Path, tmp_path: Path) -> None:
    original = read_evemu_recording(device_data / "evemu/UC-LOGIC_Tablet_WP5540U_Pen.events")
    path = tmp_path / "copy.evemu"
    write_recording(path, original)
    copy = read_evemu_recording(path)
    assert copy.name == original.name and copy.vendor_id == original.vendor_id
    assert copy.ranges.x_max == original.ranges.x_max
    assert copy.ranges.width_mm == pytest.approx(3276.7)
    assert [(f.x, f.y, f.pressure, f.tip_down) for f in copy.frames] == [
        (f.x, f.y, f.pressure, f.tip_down) for f in original.frames
    ]
    assert [f.time for f in copy.frames] == pytest.approx([f.time for f in original.frames])


class FakeEvdevDevice:
    """Enough of python-evdev's InputDevice for record_evemu."""

    name = "Fake Pen"
    info = SimpleNamespace(bustype=3, vendor=0x56A, product=0x1234, version=1)

    def __init__(self, events: list[tuple[float, int, int, int]]) -> None:
        self._read, self._write = os.pipe()
        os.write(self._write, b"x")
        self._events = events
        self.closed = False

    def capabilities(self, absinfo: bool = True) -> dict[int, list[Any]]:
        axis = SimpleNamespace(value=0, min=0, max=1000, fuzz=0, flat=0, resolution=40)
        return {
            EV_KEY: [0x14A, 0x140],
            EV_ABS: [(ABS_X, axis), (ABS_Y, axis), (ABS_PRESSURE, axis)],
        }

    def fileno(self) -> int:
        return self._read

    def read(self) -> list[SimpleNamespace]:
        os.read(self._read, 1)
        events, self._events = self._events, []
        return [
            SimpleNamespace(sec=int(t), usec=round((t % 1) * 1e6), type=ty, code=c, value=v)
            for t, ty, c, v in events
        ]

    def close(self) -> None:
        self.closed = True
        os.close(self._read)
        os.close(self._write)


def test_record_evemu_writes_a_readable_recording(tmp_path: Path) -> None:
    events = [
        (10.0, EV_KEY, 0x140, 1),
        (10.0, EV_ABS, ABS_X, 500),
        (10.0, EV_ABS, ABS_Y, 250),
        (10.0, EV_SYN, 0, 0),
        (10.25, EV_KEY, 0x14A, 1),
        (10.25, EV_ABS, ABS_PRESSURE, 300),
        (10.25, EV_SYN, 0, 0),
    ]
    device = FakeEvdevDevice(events)
    ticks = iter([0.0, 0.0, 0.05, 0.5])
    path = tmp_path / "live.evemu"
    count = record_evemu(
        "/dev/input/event99", path, 0.2, open_device=lambda _: device, clock=lambda: next(ticks)
    )
    assert count == len(events) and device.closed
    recording = read_evemu_recording(path)
    assert recording.name == "Fake Pen" and recording.vendor_id == 0x56A
    assert recording.ranges.width_mm == pytest.approx(25.0)
    assert [(f.time, f.x, f.y, f.pressure, f.tip_down) for f in recording.frames] == [
        (10.0, 500, 250, 0, False),
        (10.25, 500, 250, 300, True),
    ]


def test_record_until_interrupted_keeps_what_was_written(tmp_path: Path) -> None:
    class Interrupted(Exception):
        """Stands in for Ctrl-C (a real KeyboardInterrupt would stop pytest too)."""

    class InterruptedDevice(FakeEvdevDevice):
        reads = 0

        def read(self) -> list[SimpleNamespace]:
            self.reads += 1
            if self.reads > 1:
                raise Interrupted
            events = super().read()
            os.write(self._write, b"x")  # readable again: the next read interrupts
            return events

    device = InterruptedDevice(
        [(5.0, EV_ABS, ABS_X, 1), (5.0, EV_ABS, ABS_Y, 2), (5.0, EV_SYN, 0, 0)]
    )
    path = tmp_path / "interrupted.evemu"
    with pytest.raises(Interrupted):
        record_evemu("/dev/input/event1", path, None, open_device=lambda _: device)
    assert device.closed
    recording = read_evemu_recording(path)
    assert [(f.x, f.y) for f in recording.frames] == [(1, 2)]


def test_record_without_python_evdev_is_a_clear_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import builtins

    real_import = builtins.__import__

    def no_evdev(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "evdev":
            raise ImportError("No module named 'evdev'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_evdev)
    with pytest.raises(EvemuError, match="python-evdev"):
        record_evemu("/dev/input/event1", tmp_path / "x.evemu", 1.0)
