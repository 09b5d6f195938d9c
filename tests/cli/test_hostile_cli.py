"""Issue 14's reproducer classes as a user types them: one line on stderr, exit 2 or 3.

The files' own classes are in ``tests/files/test_hostile.py`` and the
configuration's in ``tests/test_config.py``; these are the ones that were
only tested below the command line (absurd doodles, hundreds of strokes, a
replay that names nothing that exists, on-disk settings at ``run``) and
arguments that asked for unbounded time or memory (``--speed 1e-300`` ran
a replay for ever and made ``animate`` fail with exit 1; ``--fps 1e300``
the same).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kiosk.cli import main
from tests.conftest import REPO

CAT = REPO / "examples" / "cat.inkml"
WALK = REPO / "examples" / "walk.inkml"


def one_line(capsys: pytest.CaptureFixture[str], *argv: str | Path) -> tuple[int, str]:
    try:
        code = main([str(a) for a in argv])
    except SystemExit as stop:  # argparse refuses an argument by exiting
        code = stop.code if isinstance(stop.code, int) else 1
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err
    assert len(err.splitlines()) == 1, err
    return code, err


def inkml(path: Path, points: list[tuple[float, float, float]]) -> Path:
    """One trace of ``(x, y, t ms)`` points."""
    trace = ", ".join(f"{x!r} {y!r} {t!r}" for x, y, t in points)
    path.write_text(
        '<ink xmlns="http://www.w3.org/2003/InkML"><traceFormat>'
        '<channel name="X" type="decimal"/><channel name="Y" type="decimal"/>'
        '<channel name="T" type="decimal" units="ms"/></traceFormat>'
        f"<trace>{trace}</trace></ink>\n"
    )
    return path


GAP = [(100.0, 800.0, 0.0), (150.0, 760.0, 10.0), (200.0, 800.0, 20.0)] + [
    (250.0 + 50 * k, 760.0 + 40 * (k % 2), float(2**32 + 10 * k)) for k in range(3)
]
FAR = [(100.0 + 50 * k, 800.0 - 40 * (k % 2), 10.0 * k) for k in range(6)]
FAR[3] = (1e20, 760.0, 30.0)


@pytest.mark.parametrize("command", ["interpret", "animate", "render"])
@pytest.mark.parametrize(
    ("points", "said"), [(GAP, "pauses for"), (FAR, "pixels away")], ids=["gap-2^32-ms", "x-1e20"]
)
def test_absurd_doodles_are_exit_2_at_every_command(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    command: str,
    points: list[tuple[float, float, float]],
    said: str,
) -> None:
    doodle = inkml(tmp_path / "doodle.inkml", points)
    extra = ["-o", str(tmp_path / "out.png")] if command == "render" else []
    code, err = one_line(capsys, command, CAT, doodle, *extra)
    assert code == 2, err
    assert said in err


def test_hundreds_of_strokes_are_one_sentence_and_exit_3(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rng = np.random.default_rng(14)
    traces = "".join(
        "<trace>"
        + ", ".join(f"{x:.1f} {y:.1f}" for x, y in rng.uniform(0, 1000, (4, 2)))
        + "</trace>"
        for _ in range(800)
    )
    path = tmp_path / "many.inkml"
    path.write_text(f'<ink xmlns="http://www.w3.org/2003/InkML">{traces}</ink>\n')
    code, err = one_line(capsys, "recognize", path)
    assert code == 3, err
    assert "too many strokes (800" in err


@pytest.mark.parametrize(
    "argv",
    [
        ["replay", WALK, "--headless", "--speed", "1e-300"],
        ["replay", WALK, "--headless", "--speed", "1e300"],
        ["animate", CAT, WALK, "--speed", "1e-300"],
        ["animate", CAT, WALK, "--fps", "1e300"],
        ["render", CAT, WALK, "-o", "out.png", "--speed", "1e-300"],
        ["render", CAT, WALK, "-o", "out.png", "--fps", "1e300"],
    ],
    ids=["replay-slow", "replay-fast", "animate-slow", "animate-fps", "render-slow", "render-fps"],
)
def test_speeds_and_frame_rates_out_of_range_are_exit_2(
    capsys: pytest.CaptureFixture[str], argv: list[str | Path]
) -> None:
    code, err = one_line(capsys, *argv)
    assert code == 2, err
    assert "--speed" in err or "--fps" in err


def test_replaying_a_file_that_does_not_exist_names_it(capsys: pytest.CaptureFixture[str]) -> None:
    code, err = one_line(capsys, "run", "--headless", "--input", "replay:/nonexistent/visit.jsonl")
    assert code == 2, err
    assert "input.source" in err and "/nonexistent/visit.jsonl" in err and "no such file" in err


def test_on_disk_settings_that_cannot_work_are_exit_2_at_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    regular = tmp_path / "a-file"
    regular.write_text("not a folder, not a port\n")
    for text, key in [
        (f"[gallery]\ndirectory = '{regular}'\n", "gallery.directory"),
        (f"[gallery]\ndirectory = '{regular}/gallery'\n", "gallery.directory"),
        (f"[input]\nserial_ports = ['{regular}']\n", "input.serial_ports[0]"),
        (f"[input]\nsource = 'serial:{regular}'\n", "input.source"),
    ]:
        config = tmp_path / "bad.toml"
        config.write_text(text)
        code, err = one_line(capsys, "run", "--headless", "--config", config, "--exit-after", "1")
        assert code == 2, err
        assert key in err, (text, err)


def test_a_dependency_missing_from_a_broken_install_is_one_line_not_a_traceback(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """``replay`` imports the kiosk (pygame) when its command is named: with pygame gone (a
    half-finished install, a venv without the project's dependencies) it said so in a
    40-line traceback."""
    import importlib

    import kiosk.cli

    real = importlib.import_module

    def without_pygame(name: str, package: str | None = None) -> object:
        if name == "kiosk.cli.replay":
            raise ModuleNotFoundError("No module named 'pygame'", name="pygame")
        return real(name, package)

    monkeypatch.setattr(kiosk.cli.importlib, "import_module", without_pygame)
    code, err = one_line(capsys, "replay", REPO / "examples" / "session.jsonl")
    assert code == 1
    assert "cannot load pygame" in err and "reinstall" in err
