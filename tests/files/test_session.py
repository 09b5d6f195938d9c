"""The session recording: written as samples arrive, read back whole or up to a crash."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.sample import PenSample
from kiosk.errors import UnusableInput
from kiosk.files.session import (
    FORMAT_NAME,
    PRESEGMENTED,
    SessionWriter,
    read_session,
    samples_from_strokes,
    write_session,
)
from kiosk.strokes import Stroke

REPO = Path(__file__).resolve().parents[2]
DEVICE = {"name": "Test Tablet", "vendor_id": "056a"}


def stroke_samples(t: float, x: float, count: int) -> list[PenSample]:
    """A horizontal stroke of ``count`` points and one tip-up sample after it."""
    samples = [PenSample(t + i * 0.005, x + i, 100.0, 0.5, True, True) for i in range(count)]
    samples.append(PenSample(t + count * 0.005, x + count, 100.0, 0.0, False, True))
    return samples


samples_strategy = st.builds(
    PenSample,
    time=st.floats(0, 1e6),
    x=st.floats(-5000, 5000),
    y=st.floats(-5000, 5000),
    pressure=st.floats(0, 1),
    tip_down=st.booleans(),
    in_range=st.booleans(),
    tilt_x=st.none() | st.floats(-90, 90),
    tilt_y=st.none() | st.floats(-90, 90),
    buttons=st.integers(0, 3),
    eraser=st.booleans(),
)


@settings(max_examples=50, deadline=None)
@given(st.lists(samples_strategy, max_size=40))
def test_samples_round_trip_to_the_precision_written(samples: list[PenSample]) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "s.jsonl"
        with SessionWriter(path, DEVICE, (1920, 1080)) as writer:
            for sample in samples:
                writer.sample(sample)
        session = read_session(path)
    assert session.device == DEVICE and session.surface == (1920, 1080)
    assert not session.truncated
    assert len(session.samples) == len(samples)
    for read, written in zip(session.samples, samples, strict=True):
        assert read.time == pytest.approx(written.time, abs=5e-7 + 1e-9)
        assert read.x == pytest.approx(written.x, abs=0.005 + 1e-9)
        assert read.y == pytest.approx(written.y, abs=0.005 + 1e-9)
        assert read.pressure == pytest.approx(written.pressure, abs=5e-5 + 1e-9)
        assert (read.tip_down, read.in_range, read.buttons, read.eraser) == (
            written.tip_down,
            written.in_range,
            written.buttons,
            written.eraser,
        )
        for a, b in ((read.tilt_x, written.tilt_x), (read.tilt_y, written.tilt_y)):
            assert (a is None) == (b is None) and (
                a is None or a == pytest.approx(b, abs=0.005 + 1e-9)
            )


def test_header_line_is_versioned_and_names_device_and_surface(tmp_path: Path) -> None:
    path = tmp_path / "s.jsonl"
    SessionWriter(path, DEVICE, (1280, 800)).close()
    header = json.loads(path.read_text().splitlines()[0])
    assert header["format"] == FORMAT_NAME and header["version"] == 1
    assert header["device"] == DEVICE
    assert header["surface"] == {"width": 1280, "height": 800}


def test_flushed_at_every_pen_up_and_phase_change(tmp_path: Path) -> None:
    path = tmp_path / "s.jsonl"
    writer = SessionWriter(path, DEVICE, (1920, 1080))
    writer.phase("character", 0.0)
    assert path.read_text().count("\n") == 2  # header and phase, before any close
    for sample in stroke_samples(0.0, 10.0, 20):
        writer.sample(sample)
    # Read by another reader while the writer is still open.
    assert len(read_session(path).samples) == 21
    assert [len(s) for s in read_session(path).strokes()] == [20]
    writer.close()
    writer.close()  # closing twice is harmless
    with pytest.raises(ValueError):
        writer.sample(stroke_samples(1.0, 0.0, 1)[0])


def test_strokes_by_phase(tmp_path: Path) -> None:
    path = tmp_path / "s.jsonl"
    with SessionWriter(path, DEVICE, (1920, 1080), fsync=True) as writer:
        writer.phase("character", 0.0)
        for sample in stroke_samples(0.0, 0.0, 10) + stroke_samples(1.0, 50.0, 5):
            writer.sample(sample)
        writer.phase("motion", 2.0)
        for sample in stroke_samples(2.5, 0.0, 30):
            writer.sample(sample)
    session = read_session(path)
    assert session.phases == [(0.0, "character"), (2.0, "motion")]
    assert [len(s) for s in session.strokes("character")] == [10, 5]
    assert [len(s) for s in session.strokes("motion")] == [30]
    assert [len(s) for s in session.strokes()] == [10, 5, 30]
    with pytest.raises(UnusableInput, match="no 'play' phase"):
        session.strokes("play")


def test_a_cut_off_last_line_is_skipped(tmp_path: Path) -> None:
    path = tmp_path / "s.jsonl"
    with SessionWriter(path, DEVICE, (1920, 1080)) as writer:
        for sample in stroke_samples(0.0, 0.0, 10):
            writer.sample(sample)
    whole = path.read_bytes()
    for cut in range(1, 30):
        path.write_bytes(whole[:-cut])
        session = read_session(path)
        complete_lines = whole[:-cut].count(b"\n") - 1
        assert len(session.samples) in (complete_lines, complete_lines + 1)
        assert [s.x for s in session.samples] == [float(i) for i in range(len(session.samples))]


def test_a_complete_last_line_without_its_newline_is_kept(tmp_path: Path) -> None:
    path = tmp_path / "s.jsonl"
    write_session(path, stroke_samples(0.0, 0.0, 3), DEVICE, (1920, 1080))
    path.write_bytes(path.read_bytes().rstrip(b"\n"))
    session = read_session(path)
    assert len(session.samples) == 4 and not session.truncated


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (b"", "empty"),
        (b"\n", "empty"),
        (b'{"format": "something-else", "version": 1}\n', "not a motion-doodles session"),
        (b"not json at all\n", "not a motion-doodles session"),
        (b'{"s": [0, 0, 0, 0, 1, 1]}\n', "not a motion-doodles session"),
        (b'{"format": "motion-doodles-session", "version": 99}\n', "newer"),
        (b'{"format": "motion-doodles-session"}\n', "version"),
        (
            b'{"format": "motion-doodles-session", "version": 1}\ngarbage\n{"s": [0,0,0,0,1,1]}\n',
            "line 2",
        ),
        (
            b'{"format": "motion-doodles-session", "version": 1}\n{"s": [0, NaN, 0, 0, 1, 1]}\n',
            "line 2",
        ),
        (b'{"format": "motion-doodles-session", "version": 1}\n{"s": [0, 1]}\n', "line 2"),
    ],
)
def test_unusable_sessions(tmp_path: Path, content: bytes, words: str) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_bytes(content)
    with pytest.raises(UnusableInput) as caught:
        read_session(path)
    assert words in str(caught.value) and str(path) in str(caught.value)


def test_missing_session_is_named(tmp_path: Path) -> None:
    with pytest.raises(UnusableInput, match="no such file"):
        read_session(tmp_path / "gone.jsonl")


def test_unknown_objects_and_keys_are_skipped(tmp_path: Path) -> None:
    path = tmp_path / "s.jsonl"
    path.write_text(
        '{"format": "motion-doodles-session", "version": 1, "future": true}\n'
        '{"note": "from a later writer"}\n'
        '{"s": [0, 1, 2, 0.5, 1, 1], "extra": 3}\n'
    )
    assert len(read_session(path).samples) == 1


def test_presegmented_strokes_come_back_exactly(tmp_path: Path) -> None:
    strokes = [
        Stroke.from_points([[0, 0], [1, 0], [2, 0]], [0, 0.01, 0.02], [0.0, 0.5, 0.0]),
        Stroke.from_points([[5, 5]], [0.02], [1.0]),
    ]
    path = tmp_path / "s.jsonl"
    write_session(
        path,
        samples_from_strokes(strokes),
        DEVICE,
        (1920, 1080),
        header={"segmenter": PRESEGMENTED},
    )
    back = read_session(path).strokes()
    assert len(back) == 2
    for a, b in zip(back, strokes, strict=True):
        np.testing.assert_array_equal(a.points, b.points)
        np.testing.assert_allclose(a.pressure, b.pressure)


WRITER = """
import sys
from drivers.sample import PenSample
from kiosk.files.session import SessionWriter
writer = SessionWriter(sys.argv[1], {"name": "killed"}, (1920, 1080))
writer.phase("character", 0.0)
i = 0
while True:
    # Strokes of 25 points, pen up for 5 samples: x counts the samples written.
    down = i % 30 < 25
    writer.sample(PenSample(i * 0.005, float(i), 100.0, 0.5 if down else 0.0, down, True))
    i += 1
"""


def test_writer_killed_mid_session_reads_back_to_the_last_complete_line(tmp_path: Path) -> None:
    path = tmp_path / "killed.jsonl"
    env = dict(os.environ, PYTHONPATH=str(REPO))
    process = subprocess.Popen([sys.executable, "-c", WRITER, str(path)], env=env)
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            if path.exists() and path.stat().st_size > 200_000:
                break
            time.sleep(0.02)
    finally:
        process.send_signal(signal.SIGKILL)
        process.wait()
    assert process.returncode == -signal.SIGKILL
    session = read_session(path)
    assert len(session.samples) > 1000
    # Every sample read is the one written, in order, with none missing.
    assert [s.x for s in session.samples] == [float(i) for i in range(len(session.samples))]
    assert session.phases == [(0.0, "character")]
    strokes = session.strokes()
    assert all(len(s) == 25 for s in strokes[:-1])


def test_a_long_stroke_is_flushed_every_flush_interval(tmp_path: Path) -> None:
    path = tmp_path / "s.jsonl"
    writer = SessionWriter(path, DEVICE, (1920, 1080), flush_interval=0.5)
    # 2 s of pen-down at 200 Hz with no pen-up at all.
    for i in range(400):
        writer.sample(PenSample(i * 0.005, float(i), 0.0, 0.5, True, True))
    on_disk = len(read_session(path).samples)
    assert 300 <= on_disk < 400
    writer.close()
    assert len(read_session(path).samples) == 400


def test_phase_without_a_time_takes_the_last_samples_and_device_may_be_a_name(
    tmp_path: Path,
) -> None:
    path = tmp_path / "s.jsonl"
    with SessionWriter(path, "Mouse", (800, 600)) as writer:
        writer.phase("character")
        for sample in stroke_samples(3.0, 0.0, 4):
            writer.sample(sample)
        writer.phase("motion")
    session = read_session(path)
    assert session.device == {"name": "Mouse"}
    assert session.phases == [(0.0, "character"), (pytest.approx(3.02), "motion")]


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_mangled_sessions_are_read_or_refused_in_one_line(data: st.DataObject) -> None:
    import tempfile

    original = (REPO / "examples" / "session.jsonl").read_bytes()[:4000]
    mangled = bytearray(original)
    for _ in range(data.draw(st.integers(1, 5))):
        position = data.draw(st.integers(0, len(mangled) - 1))
        byte = data.draw(st.sampled_from(list(b'0123456789-.,:[]{}"\n eNaI')))
        if data.draw(st.booleans()):
            mangled[position] = byte
        else:
            del mangled[position]
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "m.jsonl"
        path.write_bytes(bytes(mangled))
        try:
            session = read_session(path)
        except UnusableInput as error:
            assert "\n" not in str(error)
            return
        for stroke in session.strokes():
            assert np.isfinite(stroke.points).all()
            assert np.all(np.diff(stroke.times) >= 0)
