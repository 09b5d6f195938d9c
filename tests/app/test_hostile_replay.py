"""Hostile visits replayed headless to their end (issue 14), and frames repeated, not redrawn.

The three reproducer classes of the done-when, generated
(:mod:`tests.app.hostile_visits`) at a small surface so that the tests stay
quick (and the visit's cap of 40 strokes lowered to :data:`CAP`): random
strokes past the cap, out-of-order timestamps, and
coordinates up to 1e300. Each replays headless through the command line to
exit 0 with nothing on stderr. ``benchmarks/replay_hostile.py`` replays them
at full size (hundreds of strokes) and prints the worst tick.

A screen waiting for the pen is not drawn again
(:attr:`~kiosk.app.visit.KioskApp.repeat_unchanged_frames`): the frames of a
whole visit (a cat, its doodle, the animation) and of a visit past the cap
are byte for byte those that drawing every frame afresh gives.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import kiosk.app.visit as visit_module
import kiosk.cli.replay as replay_command
from kiosk.app.application import Application
from kiosk.app.factory import make_application
from kiosk.app.replay import ReplayDirector, ReplayFeed, samples_from_strokes
from kiosk.app.runner import RunOptions, run_application
from kiosk.app.state import Phase
from kiosk.app.visit import KioskApp
from kiosk.cli import main
from kiosk.config import AnimationSettings, DisplaySettings, KioskConfig
from kiosk.files.drawing import read_drawing
from kiosk.strokes import Stroke
from tests.app.hostile_visits import (
    huge_coordinate_visit,
    out_of_order_visit,
    random_visit,
    write_visit,
)
from tests.conftest import REPO

SMALL = (480, 270)

#: The visit's cap in these tests: the same code as the kiosk's 40, reached in fewer strokes.
CAP = 10

VISITS: dict[str, Callable[[], str]] = {
    "random strokes past the cap": lambda: random_visit(3 * CAP, surface=SMALL),
    "out-of-order timestamps": lambda: out_of_order_visit(20, surface=SMALL),
    "coordinates up to 1e300": lambda: huge_coordinate_visit(12, surface=SMALL),
}


@pytest.fixture
def small(tmp_path: Path) -> Path:
    config = tmp_path / "small.toml"
    # 20 frames a second: a third of the frames to draw, the same screens.
    config.write_text(
        f"[display]\nwidth = {SMALL[0]}\nheight = {SMALL[1]}\n[animation]\nfps = 20.0\n"
    )
    return config


@pytest.fixture
def small_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(visit_module, "MAX_VISIT_STROKES", CAP)


@pytest.fixture
def directed(monkeypatch: pytest.MonkeyPatch) -> list[KioskApp]:
    """The kiosk apps the replay command directs, to look at after it ran."""
    apps: list[KioskApp] = []

    class Recording(ReplayDirector):
        def __init__(self, app: Application, *args: object, **kwargs: object) -> None:
            assert isinstance(app, KioskApp)
            apps.append(app)
            super().__init__(app, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(replay_command, "ReplayDirector", Recording)
    return apps


@pytest.mark.usefixtures("small_cap")
@pytest.mark.parametrize("name", list(VISITS))
def test_a_hostile_visit_replays_headless_to_its_end(
    name: str,
    tmp_path: Path,
    small: Path,
    directed: list[KioskApp],
    capsys: pytest.CaptureFixture[str],
) -> None:
    visit = write_visit(tmp_path / "visit.jsonl", VISITS[name]())
    code = main(["replay", str(visit), "--headless", "--stats", "--config", str(small)])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert err == ""
    assert "stopped: application finished" in out
    (app,) = directed
    assert app.failures == 0
    assert app.strokes, "the character phase left strokes on the canvas"
    width, height = SMALL
    for stroke in app.strokes:
        # Samples enter the app clamped to one surface size beyond each edge, in time order.
        assert np.isfinite(stroke.points).all()
        assert (stroke.points >= (-width, -height)).all()
        assert (stroke.points <= (2 * width, 2 * height)).all()
        assert (np.diff(stroke.times) >= 0).all()
    if name.startswith("random"):
        assert len(app.strokes) == CAP
        assert app.hint is not None and "strokes" in app.hint  # "That is plenty of strokes..."


def _frame_hashes(directory: Path) -> list[str]:
    frames = sorted(directory.glob("frame_*.png"))
    return [hashlib.sha256(path.read_bytes()).hexdigest() for path in frames]


def _scaled(path: Path, scale: float) -> list[Stroke]:
    return [
        Stroke.from_points(s.points * scale, times=s.times, pressure=s.pressure)
        for s in read_drawing(path)
    ]


def _replay_cat_and_doodle(directory: Path) -> tuple[list[str], KioskApp, list[str]]:
    """The example cat and walk, scaled to the small surface, replayed with frames out."""
    config = KioskConfig(
        display=DisplaySettings(width=SMALL[0], height=SMALL[1]),
        animation=AnimationSettings(fps=20.0, loops=1),  # a headless replay shows 20 frames/s
    )
    scale = SMALL[0] / 1920
    cat = samples_from_strokes(_scaled(REPO / "examples" / "cat.inkml", scale))
    doodle = samples_from_strokes(_scaled(REPO / "examples" / "walk.inkml", scale))
    feed = ReplayFeed([cat, doodle], speed=3.0)  # a quicker visitor: fewer frames, same screens
    feed.release(0, 0.0)
    apps: list[KioskApp] = []
    directors: list[ReplayDirector] = []

    def make(config: KioskConfig, size: tuple[int, int], now: float) -> Application:
        app = make_application(
            config, size, now, finish_after_play=True, use_gallery=False, live_in_thread=False
        )
        apps.append(app)
        return app

    def direct(app: Application) -> Application:
        directors.append(ReplayDirector(app, feed, pause=0.5, play_timeout=30.0))
        return directors[0]

    result = run_application(
        config,
        RunOptions(headless=True, frames_out=directory, exit_after=120.0, simulated=True),
        None,
        wrap=direct,
        before_tick=lambda now, queue: feed.feed_until(now, queue.put),
        application=make,
    )
    assert result.reason == "application finished"
    return _frame_hashes(directory), apps[0], directors[0].commands


def test_a_whole_visit_gives_the_same_frames_repeated_or_redrawn(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    repeated, app, commands = _replay_cat_and_doodle(tmp_path / "repeated")
    assert commands == ["motion", "play"]
    assert app.phase is Phase.PLAY and app.animation is not None
    monkeypatch.setattr(KioskApp, "repeat_unchanged_frames", False)
    redrawn, _, _ = _replay_cat_and_doodle(tmp_path / "redrawn")
    assert len(repeated) > 100
    assert repeated == redrawn
    assert len(set(repeated)) > 50  # drawing, doodling and playing change the screen


@pytest.mark.usefixtures("small_cap")
def test_a_visit_past_the_cap_gives_the_same_frames_repeated_or_redrawn(
    tmp_path: Path, small: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    visit = write_visit(tmp_path / "visit.jsonl", random_visit(CAP + 3, surface=SMALL))

    def frames(name: str) -> list[str]:
        out = tmp_path / name
        argv = [
            "replay",
            str(visit),
            "--headless",
            "--frames-out",
            str(out),
            "--config",
            str(small),
        ]
        assert main(argv) == 0
        return _frame_hashes(out)

    repeated = frames("repeated")
    monkeypatch.setattr(KioskApp, "repeat_unchanged_frames", False)
    assert frames("redrawn") == repeated
