"""``--species`` and ``--mix`` on animate and render; ``species`` in recognize and animate JSON."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from kiosk.cli import main
from tests.conftest import REPO

CAT = REPO / "examples" / "cat.inkml"
GALLOP = REPO / "examples" / "gallop.inkml"


def test_recognize_json_names_the_species(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["recognize", str(CAT), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["species"] == "cat"
    assert data["species_form"] == "cat"
    assert set(data["species_scores"]) >= {"cat", "dog", "horse"}
    assert sum(data["species_scores"].values()) == pytest.approx(1.0, abs=1e-5)
    assert max(data["species_scores"], key=data["species_scores"].get) == "cat"


def _animate(capsys: pytest.CaptureFixture[str], *more: str) -> dict[str, object]:
    assert main(["animate", str(CAT), str(GALLOP), "--json", "--fps", "20", *more]) == 0
    return json.loads(capsys.readouterr().out)  # type: ignore[no-any-return]


def test_animate_json_says_the_species_and_the_scale(capsys: pytest.CaptureFixture[str]) -> None:
    guessed = _animate(capsys)
    assert guessed["species"] == "cat"
    horse = _animate(capsys, "--species", "horse")
    assert horse["species"] == "horse"
    mix = _animate(capsys, "--mix", "cat:0.3,horse:0.7")
    assert mix["species"] == {"cat": pytest.approx(0.3), "horse": pytest.approx(0.7)}
    cat_scale, horse_scale = float(guessed["metres_per_pixel"]), float(horse["metres_per_pixel"])  # type: ignore[arg-type]
    assert horse_scale / cat_scale == pytest.approx(1.60 / 0.30)
    assert cat_scale < float(mix["metres_per_pixel"]) < horse_scale  # type: ignore[arg-type]
    kitten = _animate(capsys, "--species", "kitten")
    assert kitten["species"] == "cat" and kitten["species_form"] == "kitten"


@pytest.mark.parametrize(
    "more",
    [
        ["--species", "unicorn"],
        ["--mix", "cat:0.3,unicorn:0.7"],
        ["--mix", "cat"],
        ["--mix", "cat:abc"],
        ["--mix", "cat:0,horse:1"],
        ["--mix", "cat:-0.5,horse:1"],
        ["--species", "cat", "--mix", "cat:1"],
    ],
)
@pytest.mark.parametrize("command", ["animate", "render"])
def test_bad_species_or_mix_exits_2_with_one_line(
    command: str, more: list[str], capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    argv = [command, str(CAT), str(GALLOP), *more]
    if command == "render":
        argv += ["-o", str(tmp_path / "x.gif")]
    try:
        code = main(argv)
    except SystemExit as exit_:  # argparse's own errors
        code = int(exit_.code or 0)
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err
