"""Replay: samples from strokes, the director's phases, and byte-identical headless frames."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pygame
import pytest

from drivers.notice import Notice
from drivers.sample import PenSample
from kiosk.app.application import Application
from kiosk.app.drawing_app import DOODLE_INK, DrawingApp
from kiosk.app.replay import ReplayDirector, ReplayFeed, samples_from_strokes
from kiosk.app.runner import RunOptions, run_application
from kiosk.config import DisplaySettings, KioskConfig
from kiosk.errors import UnusableInput
from kiosk.strokes import Stroke


def wavy_strokes(count: int, offset: float = 0.0) -> list[Stroke]:
    strokes = []
    for k in range(count):
        t = np.linspace(0.0, 0.3, 40)
        x = 30 + 250 * t / 0.3
        y = 40 + 30 * k + 10 * np.sin(t * 30 + k) + offset
        strokes.append(
            Stroke.from_points(np.stack([x, y], axis=1), times=t + k * 0.5, pressure=0.3 + t * 2)
        )
    return strokes


def test_samples_from_strokes_are_down_moves_up_in_time_order() -> None:
    strokes = wavy_strokes(3)
    samples = samples_from_strokes(strokes)
    times = [s.time for s in samples]
    assert times == sorted(times) and times[0] == 0.0
    down = [s.tip_down for s in samples]
    # A hover lead-in, then three runs of 40 tip-down samples each ended by a pen-up.
    assert down == [False] + ([True] * 40 + [False]) * 3
    assert samples[1].x == pytest.approx(30.0)


def test_overlapping_stroke_times_are_laid_end_to_end() -> None:
    # No T channel: every stroke starts at time 0.
    strokes = [Stroke.from_points([[0, 0], [10, 0]]), Stroke.from_points([[0, 5], [10, 5]])]
    samples = samples_from_strokes(strokes)
    times = [s.time for s in samples]
    assert times == sorted(times)
    second_down = [s for s in samples if s.tip_down][2]
    assert second_down.time > samples[3].time  # after the first pen-up


class Script:
    """A minimal application recording the replay's order of events."""

    def __init__(self) -> None:
        self.log: list[str] = []
        self.finished_flag = False

    def handle_sample(self, sample: PenSample) -> None:
        self.log.append("down" if sample.tip_down else "up")

    def handle_event(self, event: pygame.event.Event) -> None:
        pass

    def command(self, name: str) -> None:
        self.log.append(name)

    def show_notice(self, notice: Notice) -> None:
        pass

    @property
    def kiosk_mode(self) -> bool:
        return False

    def update(self, now: float, dt: float) -> None:
        if "play" in self.log and now > 5.0:
            self.finished_flag = True

    def render(self, surface: pygame.Surface) -> None:
        pass

    @property
    def finished(self) -> bool:
        return self.finished_flag


def test_director_draws_cat_then_motion_then_doodle_then_play() -> None:
    cat = samples_from_strokes(wavy_strokes(2))
    doodle = samples_from_strokes(wavy_strokes(1, offset=100))
    feed = ReplayFeed([cat, doodle], speed=2.0)
    script = Script()
    director = ReplayDirector(script, feed, pause=0.25, play_timeout=60.0)
    feed.release(0, 0.0)
    put: list[PenSample] = []
    now, dt = 0.0, 1 / 120
    while not director.finished and now < 30:
        before = len(put)
        feed.feed_until(now, put.append)
        for sample in put[before:]:
            director.handle_sample(sample)
        director.update(now, dt)
        now += dt
    assert director.finished and not director.timed_out
    log = script.log
    assert log.index("motion") == len(cat)  # every cat sample before the phase change
    assert log.index("play") == len(cat) + 1 + len(doodle)
    assert director.commands == ["motion", "play"]
    # At speed 2 the cat's samples come at half their recorded times.
    assert put[len(cat) - 1].time == pytest.approx(cat[-1].time / 2, abs=1e-9)


def test_director_times_out_when_the_app_never_finishes() -> None:
    feed = ReplayFeed([samples_from_strokes(wavy_strokes(1))])
    director = ReplayDirector(DrawingApp(surface_size=(64, 64), linger=1e9), feed, play_timeout=1.0)
    feed.release(0, 0.0)
    now = 0.0
    while not director.finished and now < 10:
        feed.feed_until(now, director.handle_sample)
        director.update(now, 0.01)
        now += 0.01
    assert director.timed_out
    assert 1.5 < now < 3.0


def test_bad_speed_is_unusable_input() -> None:
    with pytest.raises(UnusableInput):
        ReplayFeed([[]], speed=0.0)


def headless_replay(directory: Path) -> tuple[list[str], int]:
    config = KioskConfig(display=DisplaySettings(width=320, height=240, fullscreen=False))
    cat = samples_from_strokes(wavy_strokes(3))
    doodle = samples_from_strokes(wavy_strokes(1, offset=60))
    feed = ReplayFeed([cat, doodle])
    feed.release(0, 0.0)

    def direct(app: Application) -> Application:
        return ReplayDirector(app, feed, pause=0.2, play_timeout=2.0)

    result = run_application(
        config,
        RunOptions(headless=True, frames_out=directory, exit_after=30.0, simulated=True),
        None,
        wrap=direct,
        before_tick=lambda now, queue: feed.feed_until(now, queue.put),
        application=lambda c, size, now: DrawingApp(c, size, now=now, linger=0.3),
    )
    assert result.reason == "application finished"
    frames = sorted(directory.glob("frame_*.png"))
    return [hashlib.sha256(path.read_bytes()).hexdigest() for path in frames], result.frames


def test_two_headless_replays_give_identical_frames(tmp_path: Path) -> None:
    first, count = headless_replay(tmp_path / "a")
    second, _ = headless_replay(tmp_path / "b")
    assert len(first) == count > 60
    assert first == second
    assert len(set(first)) > 30  # the drawing changes from frame to frame
    assert (tmp_path / "a" / "frame_000001.png").is_file()
    last = pygame.surfarray.array3d(
        pygame.image.load(str(tmp_path / "a" / f"frame_{count:06d}.png"))
    ).reshape(-1, 3)
    colours = {tuple(int(v) for v in pixel) for pixel in last}
    assert (24, 24, 32) in colours  # the character's ink
    assert DOODLE_INK in colours  # and the doodle's
