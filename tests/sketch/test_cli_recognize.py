"""``motion-doodles recognize``: JSON per the contract, JSON Lines, exit codes 0, 2 and 3.

The in-process tests read the InkML files with :func:`kiosk.files.inkml.read_inkml`
(standing in for :func:`kiosk.files.drawing.read_drawing` until that lands);
the subprocess tests run the real command and skip while ``read_drawing`` is
not built.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import kiosk.files.drawing
from kiosk.cli import main
from kiosk.files.inkml import read_inkml
from kiosk.sketch.model import BONES, JOINT_NAMES, PART_NAMES
from tests.conftest import REPO
from tests.sketch.make_examples import example_drawing, inkml_text
from tests.sketch.synthetic import make_drawing

EXAMPLES = REPO / "examples"


@pytest.fixture
def inkml_reader(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(kiosk.files.drawing, "read_drawing", read_inkml)


@pytest.fixture
def real_reader() -> None:
    try:
        kiosk.files.drawing.read_drawing(EXAMPLES / "cat.inkml")
    except NotImplementedError:
        pytest.skip("kiosk.files.drawing.read_drawing is not built yet")


def _broken_cat(tmp_path: Path) -> Path:
    drawing = make_drawing(np.random.default_rng(40))
    path = tmp_path / "eleven.inkml"
    path.write_text(inkml_text(drawing.strokes[:11]))
    return path


def test_the_example_files_are_the_generators(inkml_reader: None) -> None:
    for name in ("cat.inkml", "cat_left.inkml", "cat_with_ears.inkml"):
        assert (EXAMPLES / name).read_text() == inkml_text(example_drawing(name).strokes)


def test_json_has_every_field_of_the_contract(
    inkml_reader: None, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["recognize", str(EXAMPLES / "cat_with_ears.inkml"), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    truth = example_drawing("cat_with_ears.inkml")
    assert result["parts"] == truth.parts
    assert list(result["parts"]) == list(PART_NAMES)
    assert result["annotations"] == [
        {"stroke": i, "part": p} for i, p in sorted(truth.annotations.items())
    ]
    assert result["facing"] == "right"
    assert list(result["joints"]) == list(JOINT_NAMES)
    assert all(len(v) == 2 for v in result["joints"].values())
    assert result["bones"] == [list(pair) for pair in BONES]
    assert result["ground_y"] > result["jump_line_y"]
    toes = [truth.strokes[truth.parts[p]].points[:, 1].max() for p in ("fore_toes", "rear_toes")]
    assert result["ground_y"] == pytest.approx(max(toes), abs=0.01)


def test_several_inputs_give_json_lines(
    inkml_reader: None, capsys: pytest.CaptureFixture[str]
) -> None:
    files = [str(EXAMPLES / n) for n in ("cat.inkml", "cat_left.inkml")]
    assert main(["recognize", *files, "--json"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [json.loads(line)["facing"] for line in lines] == ["right", "left"]


def test_jump_line_factor_moves_the_jump_line(
    inkml_reader: None, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(EXAMPLES / "cat.inkml")
    main(["recognize", path, "--json"])
    main(["recognize", path, "--json", "--jump-line-factor", "2"])
    first, second = (json.loads(line) for line in capsys.readouterr().out.splitlines())
    height = first["ground_y"] - first["jump_line_y"]
    assert second["ground_y"] - second["jump_line_y"] == pytest.approx(2 * height)


def test_without_json_a_short_summary(
    inkml_reader: None, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["recognize", str(EXAMPLES / "cat_left.inkml")]) == 0
    out = capsys.readouterr().out
    assert "facing left" in out and "ground line" in out and "torso" in out


def test_an_uninterpretable_drawing_exits_3_with_its_reason(
    inkml_reader: None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _broken_cat(tmp_path)
    assert main(["recognize", str(path), "--json"]) == 3
    captured = capsys.readouterr()
    assert json.loads(captured.out) == {
        "error": "11 parts so far, one more.",
        "code": "too_few_parts",
    }
    assert captured.err.strip() == "11 parts so far, one more."


def test_one_bad_input_among_several_keeps_the_lines_aligned(
    inkml_reader: None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = [str(EXAMPLES / "cat.inkml"), str(_broken_cat(tmp_path))]
    assert main(["recognize", *files, "--json"]) == 3
    first, second = capsys.readouterr().out.splitlines()
    assert "parts" in json.loads(first)
    assert json.loads(second)["code"] == "too_few_parts"


def test_nan_coordinates_exit_2(
    inkml_reader: None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "nan.inkml"
    path.write_text(
        inkml_text(make_drawing(np.random.default_rng(41)).strokes).replace(
            "<trace>", "<trace>NaN NaN 0, ", 1
        )
    )
    code = main(["recognize", str(path)])
    captured = capsys.readouterr()
    assert code == 2
    assert len(captured.err.strip().splitlines()) == 1
    assert "Traceback" not in captured.err


def test_the_real_command_recognises_the_examples(real_reader: None) -> None:
    files = [str(EXAMPLES / n) for n in ("cat.inkml", "cat_left.inkml", "cat_with_ears.inkml")]
    result = subprocess.run(
        [sys.executable, "-m", "kiosk", "recognize", *files, "--json"],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert result.returncode == 0, result.stderr
    objects = [json.loads(line) for line in result.stdout.splitlines()]
    assert [o["facing"] for o in objects] == ["right", "left", "right"]
    assert len(objects[2]["annotations"]) == 5


def test_the_real_command_exits_2_for_a_missing_file(real_reader: None, tmp_path: Path) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "kiosk", "recognize", str(tmp_path / "none.inkml")],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_the_real_command_exits_3_with_json(real_reader: None, tmp_path: Path) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "kiosk", "recognize", str(_broken_cat(tmp_path)), "--json"],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert result.returncode == 3
    assert json.loads(result.stdout)["code"] == "too_few_parts"


def test_real_device_recordings_are_refused_with_a_sentence(
    real_reader: None, device_data: Path
) -> None:
    """Pen strokes from real tablets, which are not cats: exit 3 or 2, one line, no traceback."""
    files = sorted(device_data.glob("hid/*.hid")) + sorted(device_data.glob("evemu/*.events"))
    assert files
    for path in files:
        result = subprocess.run(
            [sys.executable, "-m", "kiosk", "recognize", str(path), "--json"],
            capture_output=True,
            text=True,
            cwd=REPO,
        )
        assert result.returncode in (2, 3), (path, result.stderr)
        assert "Traceback" not in result.stderr
        if result.returncode == 3:
            assert set(json.loads(result.stdout)) == {"error", "code"}


def test_real_strokes_give_progress_without_failing(real_reader: None, device_data: Path) -> None:
    from kiosk.sketch.progress import describe_progress

    strokes = kiosk.files.drawing.read_drawing(
        device_data / "hid" / "Wacom_Intuos_Pro_S_056a_0314.hid"
    )
    progress = describe_progress(strokes)
    assert len(progress.labels) == len(strokes)
    assert not progress.complete
    # Fewer than twelve links: no hint yet; twelve or more that do not read: a sentence.
    assert (progress.hint is None) == (progress.links < 12)
