"""``render`` to MP4, WebP, APNG and transparent GIF, read back; batches; bad arguments."""

from __future__ import annotations

import argparse
import io
import json
from pathlib import Path

import av
import numpy as np
import pytest
from PIL import Image

from kiosk.cli import main
from kiosk.cli.animate import load
from kiosk.cli.batch import Progress, jobs_for
from kiosk.errors import UnusableInput
from tests.conftest import REPO

CAT = REPO / "examples" / "cat.inkml"
WALK = REPO / "examples" / "walk.inkml"
TROT = REPO / "examples" / "trot.inkml"
SEQUENCE = REPO / "examples" / "doodle_sequence.inkml"
FPS = 10.0


@pytest.fixture(scope="module")
def walk_frames() -> int:
    """How many frames the walk animates to at ``FPS``."""
    args = argparse.Namespace(cat=str(CAT), doodle=str(WALK), fps=FPS, speed=1.0, config=None)
    return len(load(args)[1].frames)


def render(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["render", str(CAT), *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("suffix", [".mp4", ".webp", ".apng", ".gif"])
def test_render_writes_a_file_standard_readers_play(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], walk_frames: int, suffix: str
) -> None:
    path = tmp_path / f"walk{suffix}"
    extra = ["--background", "transparent"] if suffix == ".gif" else []
    code, out, err = render(
        capsys, str(WALK), "-o", str(path), "--size", "192x108", "--fps", "10", *extra
    )
    assert (code, err) == (0, "")  # not a terminal: no progress
    assert out.startswith(f"wrote {walk_frames} frames")
    seconds = walk_frames / FPS
    if suffix == ".mp4":
        with av.open(str(path)) as container:
            stream = container.streams.video[0]
            frames = [f.to_ndarray(format="rgb24") for f in container.decode(stream)]
            assert stream.duration is not None
            assert float(stream.duration * stream.time_base) == pytest.approx(seconds)
        assert len(frames) == walk_frames and frames[0].shape == (108, 192, 3)
        first, last = frames[0], frames[-1]
    else:
        with Image.open(path) as image:
            assert image.size == (192, 108)
            durations, images = [], []
            for index in range(image.n_frames):
                image.seek(index)
                image.load()
                durations.append(image.info["duration"])
                images.append(np.asarray(image.convert("RGBA")))
        assert sum(durations) == pytest.approx(seconds * 1000.0)
        assert len(durations) == walk_frames
        assert all(d == pytest.approx(1000.0 / FPS) for d in durations)
        first, last = images[0], images[-1]
        if suffix == ".gif":
            assert first[0, 0, 3] == 0 and (first[:, :, 3] == 255).mean() > 0.01
        else:
            assert first[0, 0, 3] == 255
    # The cat walks: the ink is somewhere else at the end.
    assert not np.array_equal(first, last)


@pytest.mark.parametrize(
    ("suffix", "background"),
    [(".mp4", "paper"), (".webp", "transparent"), (".apng", "white"), (".gif", "transparent")],
)
def test_a_render_with_still_stretches_keeps_every_frame(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], suffix: str, background: str
) -> None:
    """doodle_sequence stands, then later sits: stretches of identical frames. Each is in
    the file, so readers count the animation's frames and its length."""
    args = argparse.Namespace(cat=str(CAT), doodle=str(SEQUENCE), fps=FPS, speed=1.0, config=None)
    animation = load(args)[1]
    count = len(animation.frames)
    held = sum(
        np.array_equal(a.joints, b.joints)
        for a, b in zip(animation.frames, animation.frames[1:], strict=False)
    )
    assert held >= 5  # the still stretches this test is about
    path = tmp_path / f"sequence{suffix}"
    code, _, err = render(
        capsys, str(SEQUENCE), "-o", str(path), "--size", "192x108", "--fps", "10",
        "--background", background,
    )  # fmt: skip
    assert (code, err) == (0, "")
    if suffix == ".mp4":
        with av.open(str(path)) as container:
            stream = container.streams.video[0]
            assert sum(1 for _ in container.decode(stream)) == count
            assert stream.duration is not None
            assert float(stream.duration * stream.time_base) == pytest.approx(count / FPS)
        return
    with Image.open(path) as image:
        assert image.n_frames == count
        total = 0
        for index in range(image.n_frames):
            image.seek(index)
            image.load()
            total += image.info["duration"]
    assert total == pytest.approx(count / FPS * 1000.0)


def test_the_pen_pressure_shapes_the_lines() -> None:
    """Drawn with the kiosk's pen: the same cat drawn lightly has thinner lines."""
    from kiosk.animation import animate
    from kiosk.app.footage import footage
    from kiosk.files.drawing import read_drawing
    from kiosk.sketch.recognize import recognize
    from kiosk.strokes import Stroke

    def ink(pressure: float) -> int:
        strokes = [
            Stroke(s.points, s.times, np.full(len(s.points), pressure)) for s in read_drawing(CAT)
        ]
        character = recognize(strokes)
        animation = animate(character, [], fps=FPS)
        frame = footage(character, animation, (480, 270)).frame(0)
        return int((np.asarray(frame.convert("L")) < 128).sum())

    firm, light = ink(1.0), ink(0.3)
    assert light < 0.7 * firm


def test_a_batch_renders_each_doodle_into_the_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "out"
    code, out, err = render(
        capsys, str(WALK), str(TROT), "-o", str(folder), "--format", "webp", "--size", "96x54"
    )
    assert (code, err) == (0, "")
    assert sorted(p.name for p in folder.iterdir()) == ["trot.webp", "walk.webp"]
    assert out.count("wrote ") == 2


def test_animate_over_a_folder_prints_one_object_per_doodle(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    doodles = tmp_path / "doodles"
    doodles.mkdir()
    for source in (WALK, TROT):
        (doodles / source.name).write_bytes(source.read_bytes())
    (doodles / "notes.txt").write_text("not a drawing")
    code = main(["animate", str(CAT), str(doodles), "--json", "--fps", "10"])
    out, err = capsys.readouterr()
    assert (code, err) == (0, "")
    objects = [json.loads(line) for line in out.splitlines()]
    assert [o["fps"] for o in objects] == [10, 10]
    single = main(["animate", str(CAT), str(TROT), "--json", "--fps", "10"])
    assert single == 0 and json.loads(capsys.readouterr().out) == objects[0]


def test_visits_pair_each_recording_with_itself(tmp_path: Path) -> None:
    entry = tmp_path / "entries" / "20260101-120000-1-00001"
    entry.mkdir(parents=True)
    (entry / "session.jsonl").write_text("{}\n")
    [job] = jobs_for(str(tmp_path), [])
    assert (job.cat, job.doodle) == (str(entry / "session.jsonl"),) * 2
    assert (job.cat_phase, job.doodle_phase, job.name) == ("character", "motion", entry.name)
    with pytest.raises(UnusableInput):
        jobs_for(str(CAT), [])
    names = [j.name for j in jobs_for(str(CAT), [str(WALK), str(WALK)])]
    assert names == ["walk", "walk-2"]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["-o", "{tmp}/walk.avi"], "unknown format"),
        (["-o", "{tmp}/walk.gif", "--size", "8x8"], "out of range"),
        (["-o", "{tmp}/walk.gif", "--size", "9000x100"], "out of range"),
        (["-o", "{tmp}/blocker/walk.gif"], "not a folder"),
        (["-o", "{tmp}/walk.mp4", "--background", "transparent"], "no transparency"),
        (["-o", "{tmp}/walk.mp4", "--size", "101x100"], "even width"),
        (["-o", "{tmp}/walk.gif", "--fps", "60"], "at most 50 fps"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    (tmp_path / "blocker").write_text("a file, not a folder")
    code, out, err = render(capsys, str(WALK), *(a.format(tmp=tmp_path) for a in argv))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and message in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blocker"]


@pytest.mark.parametrize("argv", [["--format", "flv"], ["--size", "big"], ["--background", "x"]])
def test_unparsable_options_exit_2(tmp_path: Path, argv: list[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["render", str(CAT), str(WALK), "-o", str(tmp_path / "a.gif"), *argv])
    assert stop.value.code == 2


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_shows_on_a_terminal_only() -> None:
    terminal = _Terminal()
    progress = Progress("rendering", terminal, interval=0.0)
    for done in range(1, 5):
        progress(done, 4)
    progress.close()
    assert terminal.getvalue().count("\r") == 4 and terminal.getvalue().endswith("4/4\n")
    pipe = io.StringIO()
    quiet = Progress("rendering", pipe, interval=0.0)
    quiet(1, 2)
    quiet.close()
    assert pipe.getvalue() == ""


def test_the_line_is_as_bold_at_any_frame_rate_and_species(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A drawing shown small gets the thinnest line, which must be a real stroke every time:
    at 1.5 px the scale's last bits chose between it and a faint hairline, so the kitten
    turning round came out grey at 20 fps and bold at 25 fps."""
    turn = REPO / "examples" / "doodle_right_to_left.inkml"
    ink = {}
    for species, fps in (("cat", "20"), ("kitten", "20"), ("kitten", "25")):
        path = tmp_path / f"{species}-{fps}.png"
        code, _, err = render(
            capsys, str(turn), "-o", str(path), "--size", "320x180", "--fps", fps,
            "--time", "0.5", "--species", species,
        )  # fmt: skip
        assert (code, err) == (0, "")
        ink[species, fps] = int((np.asarray(Image.open(path).convert("L")) < 100).sum())
    cat = ink["cat", "20"]
    assert cat > 200, ink
    assert ink["kitten", "20"] > 0.7 * cat and ink["kitten", "25"] > 0.7 * cat, ink
