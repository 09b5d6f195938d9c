"""``motion-doodles interpret CAT DOODLE [--json]``: output and exit codes of the contract."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from kiosk.cli import main
from kiosk.doodle.model import MOTION_TYPES
from kiosk.strokes import Stroke
from tests.characters import make_cat
from tests.doodle.make_examples import DOODLES, EXAMPLES, inkml
from tests.doodle.synthetic import DoodleBuilder

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def fake_readers(monkeypatch, tmp_path):
    """Drawings by name without the file readers and recogniser (they are tested elsewhere)."""
    import kiosk.files.drawing
    import kiosk.sketch.recognize

    # See test_the_example_doodles_end_to_end: pygame's banner is not this command's output.
    monkeypatch.setenv("PYGAME_HIDE_SUPPORT_PROMPT", "1")

    drawings: dict[str, list[Stroke]] = {"cat.inkml": list(make_cat().strokes)}

    def read_drawing(path):
        return drawings[Path(path).name]

    monkeypatch.setattr(kiosk.files.drawing, "read_drawing", read_drawing)
    monkeypatch.setattr(kiosk.sketch.recognize, "recognize", lambda strokes, **_: make_cat())
    return drawings


def test_json_output_is_the_contracts(fake_readers, capsys) -> None:
    fake_readers["doodle.inkml"] = DoodleBuilder().trot(steps=2).jump().sit().build().strokes
    assert main(["interpret", "cat.inkml", "doodle.inkml", "--json"]) == 0
    body = json.loads(capsys.readouterr().out)
    segments = body["segments"]
    assert [s["type"] for s in segments] == ["trot", "jump", "sit"]
    for segment in segments:
        assert segment["type"] in MOTION_TYPES
        assert {"t_start", "t_end", "x_start", "x_end"} <= set(segment)
    trot, jump, sit = segments
    assert len(trot["footholds"]) == 3 and "apex_height" not in trot
    assert jump["apex_height"] == pytest.approx(1.5 * 295, rel=0.05)
    assert jump["apex_x"] == pytest.approx(875, abs=10)
    assert "footholds" not in sit and "apex_height" not in sit
    assert trot["t_start"] == 0.0


def test_plain_output_is_one_line_per_segment(fake_readers, capsys) -> None:
    fake_readers["doodle.inkml"] = DoodleBuilder().stand().trot().build().strokes
    assert main(["interpret", "cat.inkml", "doodle.inkml"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == ["stand", "trot"]
    assert "footholds" in lines[1]


def test_a_doodle_that_is_no_motion_exits_3_with_the_hint(fake_readers, capsys) -> None:
    fake_readers["sky.inkml"] = [Stroke.from_points([[300 + i * 3, 300] for i in range(200)])]
    assert main(["interpret", "cat.inkml", "sky.inkml", "--json"]) == 3
    captured = capsys.readouterr()
    assert json.loads(captured.out) == {
        "error": "Draw bumps along the ground to trot, a tall arc to jump, a loop to sit.",
        "code": "no_motion",
    }
    assert captured.err.strip().startswith("Draw bumps")


def test_an_unusable_doodle_exits_2_with_one_line(fake_readers, capsys) -> None:
    fake_readers["tap.inkml"] = [Stroke.from_points([[500, 700]])]
    assert main(["interpret", "cat.inkml", "tap.inkml"]) == 2
    err = capsys.readouterr().err
    assert "single tap" in err and len(err.strip().splitlines()) == 1


def test_the_config_file_doodle_table_is_used(fake_readers, tmp_path, capsys) -> None:
    fake_readers["trot.inkml"] = DoodleBuilder().trot(steps=3, stride=250).build().strokes
    config = tmp_path / "kiosk.toml"
    config.write_text("[doodle]\ngallop_spacing = 0.5\n")
    assert main(["interpret", "cat.inkml", "trot.inkml", "--json", "--config", str(config)]) == 0
    assert [s["type"] for s in json.loads(capsys.readouterr().out)["segments"]] == ["gallop"]
    config.write_text("[doodle]\ngallop_spacing = 99.0\n")
    assert main(["interpret", "cat.inkml", "trot.inkml", "--config", str(config)]) == 2
    assert "doodle.gallop_spacing" in capsys.readouterr().err
    assert main(["interpret", "cat.inkml", "trot.inkml", "--config", str(tmp_path / "no")]) == 2


def _readers_work(tmp_path: Path) -> bool:
    from kiosk.files.drawing import read_drawing

    probe = tmp_path / "probe.inkml"
    probe.write_text(inkml(make_cat().strokes, "cat"))
    try:
        read_drawing(probe)
    except NotImplementedError:
        return False
    return True


@pytest.mark.parametrize("name", sorted(DOODLES))
def test_the_example_doodles_end_to_end(name: str, tmp_path: Path) -> None:
    if not _readers_work(tmp_path):
        pytest.skip("kiosk.files.drawing.read_drawing is not built yet")
    cat = EXAMPLES / "cat.inkml"
    if not cat.exists():
        cat = tmp_path / "cat.inkml"
        cat.write_text(inkml(make_cat().strokes, "the test cat"))
    # pygame prints a banner on stdout when some command module imports it at start-up;
    # that is not this command's output (reported to the integrator), so keep it quiet here.
    env = {**os.environ, "PYGAME_HIDE_SUPPORT_PROMPT": "1"}
    result = subprocess.run(
        [sys.executable, "-m", "kiosk", "interpret", str(cat), str(EXAMPLES / name), "--json"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
        env=env,
    )
    assert result.returncode == 0, result.stderr
    types = [s["type"] for s in json.loads(result.stdout)["segments"]]
    assert tuple(types) == DOODLES[name][2]


def test_the_example_files_are_what_the_generator_writes() -> None:
    for name, (title, draw, _) in DOODLES.items():
        assert (EXAMPLES / name).read_text(encoding="utf-8") == inkml(draw().strokes, title), name


@pytest.mark.parametrize("name", sorted(DOODLES))
def test_the_example_files_read_as_their_segments(name: str) -> None:
    inkml_module = pytest.importorskip("kiosk.files.inkml")
    read_inkml = getattr(inkml_module, "read_inkml", None)
    if read_inkml is None:
        pytest.skip("kiosk.files.inkml.read_inkml is not built yet")
    from kiosk.doodle.interpret import interpret

    segments = interpret(read_inkml(EXAMPLES / name), make_cat(), surface=(1920, 1080))
    assert tuple(s.type for s in segments) == DOODLES[name][2]


def test_a_doodle_off_the_given_surface_exits_2(fake_readers, capsys) -> None:
    fake_readers["far.inkml"] = DoodleBuilder(x=3000).trot().build().strokes
    assert main(["interpret", "cat.inkml", "far.inkml", "--surface", "1920x1080"]) == 2
    assert "off the drawing surface" in capsys.readouterr().err
    assert main(["interpret", "cat.inkml", "far.inkml"]) == 0
    with pytest.raises(SystemExit) as usage:
        main(["interpret", "cat.inkml", "far.inkml", "--surface", "big"])
    assert usage.value.code == 2
