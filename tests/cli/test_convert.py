"""``motion-doodles convert`` run as a user runs it: exit codes, one-line errors, round trips."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from kiosk.files.drawing import read_device_recording
from kiosk.files.inkml import pen_down_runs, read_inkml
from kiosk.files.session import read_session

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"


def convert(*arguments: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "kiosk", "convert", *map(str, arguments)],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )


def assert_same_strokes(a_path: Path, b_path: Path) -> None:
    a, b = read_inkml(a_path), read_inkml(b_path)
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(x.points, y.points, atol=0.005)
        np.testing.assert_allclose(x.times, y.times, atol=1e-6)
        np.testing.assert_allclose(x.pressure, y.pressure, atol=1e-4)


@pytest.mark.parametrize("encoding", ["explicit", "difference"])
def test_inkml_to_jsonl_to_inkml_keeps_points_times_and_pressure(
    tmp_path: Path, encoding: str
) -> None:
    session = tmp_path / "scribble.jsonl"
    back = tmp_path / "back.inkml"
    first = convert(EXAMPLES / "scribble.inkml", "--to", "jsonl", "-o", session)
    assert first.returncode == 0, first.stderr
    header = json.loads(session.read_text().splitlines()[0])
    assert header["format"] == "motion-doodles-session"
    second = convert(session, "--to", "inkml", "--encoding", encoding, "-o", back)
    assert second.returncode == 0, second.stderr
    assert_same_strokes(EXAMPLES / "scribble.inkml", back)


def test_session_to_inkml_to_session_keeps_the_strokes(tmp_path: Path) -> None:
    inkml = tmp_path / "session.inkml"
    again = tmp_path / "again.jsonl"
    assert convert(EXAMPLES / "session.jsonl", "--to", "inkml", "-o", inkml).returncode == 0
    assert convert(inkml, "--to", "jsonl", "-o", again).returncode == 0
    original = read_session(EXAMPLES / "session.jsonl").strokes()
    converted = read_session(again).strokes()
    assert len(original) == len(converted) == 4
    origin = read_session(EXAMPLES / "session.jsonl").samples[0].time
    for a, b in zip(original, converted, strict=True):
        np.testing.assert_allclose(a.points, b.points, atol=0.005)
        np.testing.assert_allclose(a.times - origin, b.times, atol=1e-6)
        np.testing.assert_allclose(a.pressure, b.pressure, atol=1e-4)


def test_output_goes_to_stdout_without_o() -> None:
    result = convert(EXAMPLES / "no-time.inkml", "--to", "inkml")
    assert result.returncode == 0
    assert len(read_inkml(result.stdout.encode())) == 3
    result = convert(EXAMPLES / "session.jsonl", "--to", "jsonl", "--phase", "motion")
    assert result.returncode == 0
    lines = result.stdout.splitlines()
    assert json.loads(lines[1]) == {"phase": "motion", "t": 1001.215}
    assert len(lines) == 1 + 1 + 181


def test_device_recording_to_inkml_keeps_device_units(device_data: Path, tmp_path: Path) -> None:
    source = device_data / "hid" / "n-trig_1b96_1000.hid"
    out = tmp_path / "ntrig.inkml"
    result = convert(source, "--to", "inkml", "-o", out)
    assert result.returncode == 0, result.stderr
    recording = read_device_recording(source)
    text = out.read_text()
    ranges = recording.ranges
    assert f'name="X" type="integer" units="dev" min="{ranges.x_min}" max="{ranges.x_max}"' in text
    strokes = read_inkml(out)
    runs = pen_down_runs(recording)
    assert len(strokes) == len(runs)
    origin = recording.frames[0].time
    for stroke, run in zip(strokes, runs, strict=True):
        np.testing.assert_array_equal(stroke.points, [[f.x, f.y] for f in run])
        np.testing.assert_allclose(stroke.times, [f.time - origin for f in run], atol=1e-6)
        assert stroke.pressure.max() <= 1.0


def test_device_recording_to_jsonl_keeps_every_frame(device_data: Path, tmp_path: Path) -> None:
    source = device_data / "hid" / "Wacom_Intuos_S_056a_030E.hid"
    out = tmp_path / "intuos.jsonl"
    assert convert(source, "--to", "jsonl", "-o", out).returncode == 0
    session = read_session(out)
    recording = read_device_recording(source)
    assert session.header["units"] == "device"
    assert len(session.samples) == len(recording.frames)
    assert session.samples[0].time == 0.0
    assert [s.x for s in session.samples[:50]] == [f.x for f in recording.frames[:50]]


def one_line_error(result: subprocess.CompletedProcess[str]) -> str:
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    return lines[0]


def test_broken_xml_is_exit_2_one_line_with_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "broken.inkml"
    path.write_text('<ink xmlns="http://www.w3.org/2003/InkML">\n<trace>1 2</trace>\n<trace>')
    line = one_line_error(convert(path, "--to", "jsonl"))
    assert "broken.inkml" in line and "line 3" in line


@pytest.mark.parametrize(
    ("name", "content", "words"),
    [
        ("gone.inkml", None, "no such file"),
        ("empty.inkml", '<ink xmlns="http://www.w3.org/2003/InkML"/>', "no traces"),
        ("nan.inkml", "<ink><trace>1 NaN, 2 3</trace></ink>", "trace 1"),
        ("picture.svg", "<svg/>", "unknown kind of drawing"),
        ("bad.jsonl", "hello\n", "not a motion-doodles session"),
    ],
)
def test_unusable_input_is_exit_2_one_line(
    tmp_path: Path, name: str, content: str | None, words: str
) -> None:
    path = tmp_path / name
    if content is not None:
        path.write_text(content)
    line = one_line_error(convert(path, "--to", "inkml"))
    assert words in line and name in line


def test_bad_arguments_are_exit_2() -> None:
    one_line_error(convert(EXAMPLES / "no-time.inkml"))
    one_line_error(convert(EXAMPLES / "no-time.inkml", "--to", "svg"))


def test_a_hovering_pen_recording_is_exit_2(device_data: Path) -> None:
    source = device_data / "evemu" / "Genius_EasyPen_i405X.events"
    for target in ("inkml", "jsonl"):
        line = one_line_error(convert(source, "--to", target))
        assert "Genius_EasyPen_i405X.events" in line and "no strokes" in line


@pytest.mark.parametrize(
    ("recording", "middle", "last"),
    [
        ("hid/Wacom_Intuos_S_056a_030E.hid", "inkml", "jsonl"),
        ("hid/Wacom_Intuos_S_056a_030E.hid", "jsonl", "inkml"),
        ("evemu/UC-LOGIC_Tablet_WP5540U_Pen.events", "inkml", "jsonl"),
        ("evemu/UC-LOGIC_Tablet_WP5540U_Pen.events", "jsonl", "inkml"),
    ],
)
def test_a_device_recording_converted_twice_lands_on_the_surface(
    device_data: Path, tmp_path: Path, recording: str, middle: str, last: str
) -> None:
    """Device units survive a second conversion as surface pixels, where the recording draws.

    Before, the device units of the first conversion (device-unit InkML, or a
    device-unit session) were written out as pixels of a 1920x1080 surface,
    so an Intuos S drawing was 15200 pixels wide.
    """
    from kiosk.files.drawing import SURFACE, read_drawing

    source = device_data / recording
    first = tmp_path / f"first.{middle}"
    second = tmp_path / f"second.{last}"
    assert convert(source, "--to", middle, "-o", first).returncode == 0
    result = convert(first, "--to", last, "-o", second)
    assert result.returncode == 0, result.stderr
    converted = read_drawing(second)
    direct = read_drawing(source)
    assert len(converted) == len(direct)
    for ours, theirs in zip(converted, direct, strict=True):
        assert (ours.points >= 0).all() and (ours.points <= SURFACE).all()
        np.testing.assert_allclose(ours.points, theirs.points, atol=0.01)
