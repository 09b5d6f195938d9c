"""read_drawing picks the reader by suffix; device recordings land on the 1920x1080 surface."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kiosk.errors import UnusableInput
from kiosk.files import drawing
from kiosk.files.drawing import read_device_recording, read_drawing, recording_samples
from kiosk.files.inkml import pen_down_runs

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_inkml_and_session_examples() -> None:
    assert len(read_drawing(EXAMPLES / "scribble.inkml")) == 4
    assert len(read_drawing(EXAMPLES / "no-time.inkml")) == 3
    assert len(read_drawing(EXAMPLES / "session.jsonl")) == 4
    assert len(read_drawing(EXAMPLES / "session.jsonl", phase="character")) == 3
    (doodle,) = read_drawing(EXAMPLES / "session.jsonl", phase="motion")
    assert doodle.duration == pytest.approx(1.79)


def test_suffix_is_case_insensitive(tmp_path: Path) -> None:
    path = tmp_path / "UPPER.INKML"
    path.write_bytes((EXAMPLES / "no-time.inkml").read_bytes())
    assert len(read_drawing(path)) == 3


@pytest.mark.parametrize("name", ["drawing.svg", "drawing", "notes.txt"])
def test_unknown_suffix(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    path.write_text("x")
    with pytest.raises(UnusableInput, match="unknown kind of drawing"):
        read_drawing(path)


def test_missing_and_folder(tmp_path: Path) -> None:
    with pytest.raises(UnusableInput, match="no such file"):
        read_drawing(tmp_path / "gone.inkml")
    folder = tmp_path / "folder.inkml"
    folder.mkdir()
    with pytest.raises(UnusableInput, match="folder"):
        read_drawing(folder)


def test_session_without_strokes(tmp_path: Path) -> None:
    path = tmp_path / "empty.jsonl"
    path.write_text('{"format": "motion-doodles-session", "version": 1}\n')
    with pytest.raises(UnusableInput, match="no strokes"):
        read_drawing(path)


def test_without_the_driver_code_device_recordings_are_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(drawing.DEVICE_SUFFIXES, ".hid", ("drivers.not_there", "read"))
    path = tmp_path / "pen.hid"
    path.write_text("R: 0\n")
    with pytest.raises(UnusableInput, match="need the drivers package"):
        read_drawing(path)


@pytest.mark.parametrize(
    "name",
    [
        "hid/Wacom_Intuos_S_056a_030E.hid",
        "hid/Wacom_Bamboo_Pen_056a_00D4.hid",
        "hid/n-trig_1b96_1000.hid",
        "hid/n-trig_1b96_1000.expected-pen.ev",
        "evemu/UC-LOGIC_Tablet_WP5540U_Pen.events",
        "evemu/Wacom_Intuos4_6x9.stylus-drag.events",
    ],
)
def test_real_device_recordings_fit_the_surface_keeping_aspect(
    device_data: Path, name: str
) -> None:
    path = device_data / name
    recording = read_device_recording(path)
    strokes = read_drawing(path)
    assert strokes
    points = np.vstack([s.points for s in strokes])
    assert points[:, 0].min() >= 0 and points[:, 0].max() <= 1920
    assert points[:, 1].min() >= 0 and points[:, 1].max() <= 1080
    samples = recording_samples(recording)
    ranges = recording.ranges
    # One frame one sample; the x and y scales match the tablet's physical aspect.
    assert len(samples) == len(recording.frames)
    pairs = list(zip(recording.frames, samples, strict=True))
    (fa, sa), (fb, sb) = min(pairs, key=lambda p: p[0].x), max(pairs, key=lambda p: p[0].x)
    (fc, sc), (fd, sd) = min(pairs, key=lambda p: p[0].y), max(pairs, key=lambda p: p[0].y)
    pixels_per_unit_x = (sb.x - sa.x) / (fb.x - fa.x)
    pixels_per_unit_y = (sd.y - sc.y) / (fd.y - fc.y)
    if ranges.width_mm and ranges.height_mm:
        # Keeping the aspect ratio: as many pixels per millimetre across as down.
        per_mm_x = pixels_per_unit_x * (ranges.x_max - ranges.x_min) / ranges.width_mm
        per_mm_y = pixels_per_unit_y * (ranges.y_max - ranges.y_min) / ranges.height_mm
        assert per_mm_x == pytest.approx(per_mm_y, rel=1e-6)
    else:
        assert pixels_per_unit_x == pytest.approx(pixels_per_unit_y, rel=1e-6)
    # Roughly as many strokes as the device's own pen-down runs (hysteresis may merge some).
    assert 1 <= len(strokes) <= len(pen_down_runs(recording))


def test_broken_device_recording_is_unusable(device_data: Path, tmp_path: Path) -> None:
    path = tmp_path / "broken.hid"
    path.write_text("this is not a recording\n")
    with pytest.raises(UnusableInput) as caught:
        read_drawing(path)
    assert str(path) in str(caught.value)


def test_a_device_unit_session_lands_where_its_recording_does(
    device_data: Path, tmp_path: Path
) -> None:
    import subprocess
    import sys

    source = device_data / "hid" / "n-trig_1b96_1000.hid"
    converted = tmp_path / "ntrig.jsonl"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "kiosk",
            "convert",
            str(source),
            "--to",
            "jsonl",
            "-o",
            str(converted),
        ],
        check=True,
    )
    direct, via_session = read_drawing(source), read_drawing(converted)
    assert len(direct) == len(via_session)
    for a, b in zip(direct, via_session, strict=True):
        np.testing.assert_allclose(a.points, b.points, atol=0.01)


def test_a_recording_of_a_hovering_pen_has_no_strokes(device_data: Path) -> None:
    # The Genius recording never reports BTN_TOUCH: the pen only hovers.
    path = device_data / "evemu" / "Genius_EasyPen_i405X.events"
    assert not any(frame.tip_down for frame in read_device_recording(path).frames)
    with pytest.raises(UnusableInput, match="no strokes"):
        read_drawing(path)
