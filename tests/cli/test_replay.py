"""``motion-doodles replay FILE --headless --frames-out DIR --stats`` on real files, twice."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ENVIRONMENT = {**os.environ, "SDL_VIDEODRIVER": "dummy", "SDL_AUDIODRIVER": "dummy"}


def reading_is_built() -> bool:
    from kiosk.files.drawing import read_drawing

    probe = Path(__file__).with_name("probe-does-not-exist.inkml")
    try:
        read_drawing(probe)
    except NotImplementedError:
        return False
    except Exception:
        return True
    return True


needs_readers = pytest.mark.skipif(
    not reading_is_built(), reason="kiosk.files.drawing.read_drawing is not built in this checkout"
)


def inkml(path: Path, strokes: list[list[tuple[float, float, float]]]) -> Path:
    traces = "\n".join(
        "<trace>" + ", ".join(f"{x:.1f} {y:.1f} {t:.0f}" for x, y, t in stroke) + "</trace>"
        for stroke in strokes
    )
    path.write_text(
        '<ink xmlns="http://www.w3.org/2003/InkML"><traceFormat>'
        '<channel name="X" type="decimal"/><channel name="Y" type="decimal"/>'
        '<channel name="T" type="decimal" units="ms"/></traceFormat>\n'
        f"{traces}\n</ink>\n"
    )
    return path


def wave(k: int, start_ms: float) -> list[tuple[float, float, float]]:
    return [(20 + 5 * i, 40 + 30 * k + (i % 7), start_ms + 5 * i) for i in range(50)]


def replay(*args: str, frames: Path, config: Path) -> tuple[str, list[str]]:
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "kiosk",
            "replay",
            *args,
            "--headless",
            "--stats",
            "--frames-out",
            str(frames),
            "--config",
            str(config),
        ],
        capture_output=True,
        text=True,
        env=ENVIRONMENT,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    hashes = [hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(frames.glob("*.png"))]
    return result.stdout, hashes


@needs_readers
def test_replay_of_an_inkml_cat_and_doodle_is_byte_identical(tmp_path: Path) -> None:
    config = tmp_path / "small.toml"
    config.write_text("[display]\nwidth = 320\nheight = 240\n")
    cat = inkml(tmp_path / "cat.inkml", [wave(k, 400 * k) for k in range(3)])
    doodle = inkml(tmp_path / "doodle.inkml", [wave(4, 0)])
    stdout, first = replay(str(cat), str(doodle), frames=tmp_path / "a", config=config)
    _, second = replay(str(cat), str(doodle), frames=tmp_path / "b", config=config)
    assert len(first) > 60
    assert first == second
    assert "added latency" in stdout and "CPU per tick" in stdout


def test_replay_of_a_session_recording(tmp_path: Path) -> None:
    pytest.importorskip("kiosk.files.session")
    from kiosk.files import session

    if not hasattr(session, "read_session"):
        pytest.skip("the session reader is not built in this checkout")
    lines = [
        {
            "format": "motion-doodles-session",
            "version": 1,
            "device": {"name": "test"},
            "surface": {"width": 320, "height": 240},
        },
        {"phase": "character", "t": 10.0},
    ]
    for i in range(60):
        lines.append({"s": [10.0 + i * 0.005, 30 + 4 * i, 80.0, 0.5, 1, 1]})
    lines.append({"s": [10.31, 270.0, 80.0, 0.0, 0, 1]})
    lines.append({"phase": "motion", "t": 11.0})
    for i in range(60):
        lines.append({"s": [11.0 + i * 0.005, 30 + 4 * i, 150.0, 0.5, 1, 1]})
    lines.append({"s": [11.31, 270.0, 150.0, 0.0, 0, 1]})
    recording = tmp_path / "visit.jsonl"
    recording.write_text("".join(json.dumps(line) + "\n" for line in lines))
    config = tmp_path / "small.toml"
    config.write_text("[display]\nwidth = 320\nheight = 240\n")
    try:
        stdout, frames = replay(str(recording), frames=tmp_path / "frames", config=config)
    except AssertionError as error:
        if "not built yet" in str(error):
            pytest.skip("the session reader is not built in this checkout")
        raise
    assert frames
    assert "samples shown 122," in stdout  # the 61 + 61 recorded samples of both phases
