"""``motion-doodles animate`` and ``render`` end to end: a drawn cat, a synthetic doodle."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from kiosk.cli import main
from kiosk.sketch.model import JOINT_NAMES, LEG_NAMES
from tests.conftest import REPO

CAT = REPO / "examples" / "cat.inkml"


@pytest.fixture(scope="module")
def doodle(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A walk, a jump and a trot drawn for ``examples/cat.inkml``, as InkML."""
    try:
        from kiosk.files.drawing import read_drawing
        from kiosk.files.inkml import write_inkml
        from kiosk.sketch.recognize import recognize
        from tests.doodle.synthetic import DoodleBuilder

        cat = recognize(read_drawing(CAT))
    except (ImportError, NotImplementedError) as error:
        pytest.skip(f"the readers or the recogniser are not there yet: {error}")
    centre = (cat.joint("root")[0] + cat.joint("spine_3")[0]) / 2.0
    built = (
        DoodleBuilder(
            x=float(centre),
            ground_y=cat.ground_y,
            standing_height=cat.standing_height,
            height=0.3 * cat.standing_height,
        )
        .walk(steps=2)
        .jump(length=300, apex=1.0)
        .trot(steps=2, stride=160)
        .build()
    )
    path = tmp_path_factory.mktemp("doodle") / "doodle.inkml"
    write_inkml(built.strokes, path)
    return path


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    try:
        code = main(list(argv))
    except NotImplementedError as error:  # pragma: no cover - a stage not landed yet
        pytest.skip(str(error))
    out, err = capsys.readouterr()
    if code == 1 and "NotImplementedError" in err:
        pytest.skip(err)
    return code, out, err


def test_animate_json_is_the_contract(doodle: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, "animate", str(CAT), str(doodle), "--json", "--fps", "30")
    assert code == 0
    data = json.loads(out)
    assert data["fps"] == 30
    assert len(data["frames"]) == int(data["duration"] * 30 + 1e-9) + 1
    assert tuple(data["bones"][0]) == ("root", "spine_1")
    for frame in data["frames"][::20]:
        assert set(frame["joints"]) == set(JOINT_NAMES)
        assert set(frame["contacts"]) == set(LEG_NAMES)
        assert all(y <= data["ground_y"] + 0.5 for _, y in frame["joints"].values())
    played = {f["segment"] for f in data["frames"]}
    assert played == set(range(len(played))) and len(played) >= 2
    assert data["frames"][-1]["joints"]["root"][0] > data["frames"][0]["joints"]["root"][0] + 300


def test_animate_summary_and_speed(doodle: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, "animate", str(CAT), str(doodle), "--speed", "2", "--fps", "10")
    assert code == 0
    assert "frames at 10 fps" in out


def test_render_gif_png_and_folder(
    doodle: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    gif = tmp_path / "cat.gif"
    code, out, _ = _run(
        capsys,
        "render",
        str(CAT),
        str(doodle),
        "-o",
        str(gif),
        "--width",
        "320",
        "--height",
        "180",
        "--fps",
        "10",
    )
    assert code == 0 and gif.exists()
    assert out.startswith("wrote ")
    with Image.open(gif) as image:
        assert image.n_frames > 10 and image.size == (320, 180)
    png = tmp_path / "still.png"
    code, _, _ = _run(
        capsys,
        "render",
        str(CAT),
        str(doodle),
        "-o",
        str(png),
        "--skeleton",
        "--width",
        "320",
        "--height",
        "180",
    )
    assert code == 0
    with Image.open(png) as image:
        assert image.size == (320, 180)
    folder = tmp_path / "frames"
    code, _, _ = _run(
        capsys,
        "render",
        str(CAT),
        str(doodle),
        "-o",
        str(folder),
        "--width",
        "160",
        "--height",
        "90",
        "--fps",
        "5",
    )
    assert code == 0
    assert len(list(folder.glob("frame_*.png"))) > 5


def test_unusable_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(capsys, "animate", str(tmp_path / "missing.inkml"), str(CAT))
    assert code == 2 and err.count("\n") == 1
    with pytest.raises(SystemExit) as stop:
        main(["render", str(CAT), str(CAT), "-o", "x.gif", "--fps", "0"])
    assert stop.value.code == 2
