"""The visit as a state machine, driven by synthetic pen samples with time advanced by hand."""

from __future__ import annotations

import json
import socket
from pathlib import Path

import pygame
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.animation.model import Animation
from kiosk.app.pipeline import Pipeline
from kiosk.app.visit import KioskApp, Phase
from kiosk.gallery import Gallery
from kiosk.service import Notifier
from tests.app.conftest import CAT_OFFSET, CAT_SCALE, SIZE, make_app, small_config
from tests.app.visitor import CatPipeline, Visitor


def visitor_for(app: KioskApp, surface: pygame.Surface | None = None) -> Visitor:
    return Visitor(app, surface=surface, scale=CAT_SCALE, offset=CAT_OFFSET)


def test_whole_visit(visitor: Visitor, gallery: Gallery) -> None:
    app = visitor.app
    visitor.wait(1.0)
    assert app.phase is Phase.ATTRACT
    # Touching the screen in attract starts drawing, and that first stroke counts.
    first = visitor.cat.strokes[0]
    visitor.stroke(first.points)
    visitor.wait(0.2)
    assert app.phase is Phase.DRAW
    assert len(app.strokes) == 1 and app.progress.links == 1
    for stroke in visitor.cat.strokes[1:7]:
        visitor.stroke(stroke.points)
    visitor.wait(0.2)
    assert app.progress.links == 7 and app.progress.total == 12
    for stroke in visitor.cat.strokes[7:]:
        visitor.stroke(stroke.points)
    visitor.wait(0.2)
    assert app.phase is Phase.DECORATE and app.character is not None
    visitor.press("make_it_move")
    assert app.phase is Phase.MOTION
    visitor.draw_walk()
    visitor.wait(0.2)
    assert app.segments, "the walk doodle was read"
    assert app.phase is Phase.MOTION and app.play_at is not None  # waits for the pen to rest
    visitor.wait(app.config.animation.play_delay)
    assert app.phase is Phase.PLAY and app.animation is not None
    recording = app.recording
    assert recording is not None and recording.exists()
    duration = app.animation.duration
    visitor.wait(duration * app.config.animation.loops + 0.5)
    assert app.played_through
    gallery.wait()
    entries = gallery.entries()
    assert len(entries) == 1
    kept = gallery.animation_file(entries[0])
    assert kept is not None and kept.suffix == ".webp" and kept.stat().st_size > 1000
    lines = (entries[0] / "session.jsonl").read_text().splitlines()
    assert len(lines) > 200 and json.loads(lines[0])  # a header, then the samples
    # Walk away: the countdown shows first, then attract, the drawing gone.
    quiet_since = app.last_input
    while app.countdown_left() is None and app.phase is Phase.PLAY:
        visitor.wait(0.1)
    assert app.phase is Phase.PLAY  # the countdown comes before the reset
    assert visitor.now - quiet_since >= app.config.idle.play_warning_after
    left = app.countdown_left()
    assert left is not None and 0 < left <= app.config.idle.countdown
    visitor.wait(left + 0.05)
    assert app.phase is Phase.ATTRACT
    assert app.strokes == [] and app.character is None and app.doodle == []
    assert app.animation is None and app.live == []
    assert not recording.exists()  # the unfinished copy is wiped, the kept one is in the gallery
    assert list((gallery.directory / "current").iterdir()) == []


def test_about_fifteen_seconds_need_no_waiting(visitor: Visitor) -> None:
    """Twelve strokes, one tap, one doodle: the animation starts with no step adding waiting."""
    app = visitor.app
    visitor.draw_cat(pause=0.3)
    visitor.press("make_it_move")
    visitor.draw_walk()
    visitor.wait(app.config.animation.play_delay + 0.05)
    assert app.phase is Phase.PLAY
    assert visitor.now < 15.0


def test_play_button_plays_at_once(visitor: Visitor) -> None:
    app = visitor.app
    visitor.draw_cat()
    visitor.press("make_it_move")
    visitor.draw_walk()
    visitor.press("play")
    assert app.phase is Phase.PLAY


def test_pen_down_again_delays_play(visitor: Visitor) -> None:
    app = visitor.app
    visitor.draw_cat()
    visitor.press("make_it_move")
    points = visitor.walk_points()
    visitor.stroke(points[:75], rate=120.0)
    visitor.wait(0.2)
    visitor.stroke(points[75:], rate=120.0)  # the visitor goes on drawing
    assert app.phase is Phase.MOTION and len(app.doodle) == 2
    visitor.wait(app.config.animation.play_delay + 0.1)
    assert app.phase is Phase.PLAY


def test_a_stroke_ended_by_the_next_one_does_not_start_the_countdown(visitor: Visitor) -> None:
    """A short lift (no hover samples): the segmenter ends the first stroke only when the
    second has begun. Play waits for the pen to rest after the second, however long it took."""
    app = visitor.app
    visitor.draw_cat()
    visitor.press("make_it_move")
    points = visitor.walk_points()
    for x, y in points[:75]:
        visitor.sample(x, y, True)
        visitor.tick()
    visitor.sample(*points[74], False)
    visitor.wait(0.05)  # longer than the chatter time, shorter than the stroke settle
    for x, y in points[75:]:
        visitor.sample(x, y, True)
        visitor.wait(2 / 120)  # the rest slowly: longer than the play delay
    assert len(app.doodle) == 1 and app.segments and app.play_at is None
    visitor.sample(*points[-1], False)
    visitor.wait(0.3)
    assert app.phase is Phase.MOTION and len(app.doodle) == 2
    visitor.wait(app.config.animation.play_delay)
    assert app.phase is Phase.PLAY


def test_undo_and_start_over(visitor: Visitor) -> None:
    app = visitor.app
    visitor.draw_cat()
    assert app.phase is Phase.DECORATE
    visitor.press("undo")
    assert app.phase is Phase.DRAW and len(app.strokes) == 11 and app.character is None
    assert app.progress.links == 11
    visitor.stroke(visitor.cat.strokes[11].points)
    visitor.wait(0.2)
    assert app.phase is Phase.DECORATE
    visitor.press("start_over")
    assert app.phase is Phase.DRAW and app.strokes == []


def test_decorations_are_kept_with_the_animal(visitor: Visitor) -> None:
    app = visitor.app
    visitor.draw_cat()
    head = visitor.cat.joint("head")
    visitor.stroke(
        [(head[0] - 10, head[1] - 30), (head[0], head[1] - 50), (head[0] + 10, head[1] - 30)]
    )
    visitor.wait(0.2)
    assert app.phase is Phase.DECORATE and len(app.strokes) == 13
    assert app.character is not None and len(app.character.strokes) == 13


def test_play_screen_buttons(visitor: Visitor) -> None:
    app = visitor.app
    visitor.draw_cat()
    visitor.press("make_it_move")
    visitor.draw_walk()
    visitor.press("play")
    visitor.wait(0.5)
    visitor.press("play_again")
    assert app.phase is Phase.PLAY and app.play_started == pytest.approx(visitor.now, abs=0.1)
    visitor.press("change_motion")
    assert app.phase is Phase.MOTION and app.doodle == [] and app.character is not None
    visitor.draw_walk()
    visitor.press("play")
    visitor.press("new_animal")
    assert app.phase is Phase.DRAW and app.strokes == [] and app.character is None


def test_touch_cancels_the_countdown_without_drawing(visitor: Visitor) -> None:
    app = visitor.app
    visitor.draw_cat()
    visitor.wait(app.config.idle.warning_after + 1.0)
    assert app.countdown_left() is not None
    visitor.stroke([(600, 300), (650, 320), (700, 300)])
    visitor.wait(0.3)
    assert app.countdown_left() is None
    assert app.phase is Phase.DECORATE and len(app.strokes) == 12


def test_real_recogniser_in_the_visit(gallery: Gallery) -> None:
    """With the real pipeline: the cat is recognised; twelve dashes are not, with a hint."""
    app = make_app(gallery, pipeline=Pipeline())
    visitor = visitor_for(app)
    visitor.draw_cat()
    assert app.phase is Phase.DECORATE and app.character is not None
    assert app.character.facing == "right"
    visitor.press("start_over")
    for i in range(12):
        x = 150 + 40 * i
        visitor.stroke([(x, 200), (x + 15, 205)])
    assert app.phase is Phase.DRAW and app.character is None
    assert app.hint and "\n" not in app.hint


class _Boom(RuntimeError):
    pass


class _BrokenController(CatPipeline):
    """A pipeline whose animation controller fails in the middle of playing."""

    def animate(self, character, segments, fps, speed, body=None):  # type: ignore[no-untyped-def]
        animation = super().animate(character, segments, fps, speed, body)

        class Frames(list):  # type: ignore[type-arg]
            def __getitem__(self, index):  # type: ignore[no-untyped-def]
                if isinstance(index, int) and index > 5:
                    raise _Boom("the walk controller lost its footing")
                return super().__getitem__(index)

        return Animation(
            animation.fps, animation.duration, animation.ground_y, Frames(animation.frames)
        )


def test_an_exception_during_play_returns_to_attract_and_keeps_the_recording(
    gallery: Gallery, surface: pygame.Surface, caplog: pytest.LogCaptureFixture
) -> None:
    app = make_app(gallery, pipeline=_BrokenController(CAT_SCALE, CAT_OFFSET))
    visitor = visitor_for(app, surface)
    visitor.draw_cat()
    visitor.press("make_it_move")
    visitor.draw_walk()
    visitor.press("play")
    recording = app.recording
    assert recording is not None
    visitor.wait(1.0)
    assert app.phase is Phase.ATTRACT
    assert app.message == app.texts.get("error.sorry")
    assert app.failures == 1
    kept = app.last_diagnostic
    assert kept is not None and (kept / "session.jsonl").exists()
    assert "lost its footing" in (kept / "error.txt").read_text()
    assert len((kept / "session.jsonl").read_text().splitlines()) > 100
    assert any("visit failed" in r.getMessage() for r in caplog.records)
    assert app.strokes == [] and app.character is None
    # The message goes after a while; the kiosk carries on with the next visitor.
    visitor.wait(app.config.idle.message_time + 0.1)
    assert app.message is None
    visitor.draw_cat()
    assert app.phase is Phase.DECORATE


class _BrokenRecogniser(CatPipeline):
    def progress(self, strokes, settings=None):  # type: ignore[no-untyped-def]
        if len(strokes) >= 12:
            raise ZeroDivisionError("recogniser bug")
        return super().progress(strokes, settings)

    def recognize(self, strokes, *args, **kwargs):  # type: ignore[no-untyped-def]
        raise ZeroDivisionError("recogniser bug")


def _broken_renderer(*args: object, **kwargs: object) -> None:
    raise ValueError("renderer bug")


@pytest.mark.parametrize("broken", ["recogniser", "renderer"])
def test_any_failure_is_survived(
    gallery: Gallery, surface: pygame.Surface, broken: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    pipeline = CatPipeline(CAT_SCALE, CAT_OFFSET)
    if broken == "recogniser":
        pipeline = _BrokenRecogniser(CAT_SCALE, CAT_OFFSET)
    else:
        monkeypatch.setattr("kiosk.app.screens.common.render_frame", _broken_renderer)
    app = make_app(gallery, pipeline=pipeline)
    visitor = visitor_for(app, surface)
    visitor.draw_cat()
    if app.phase is Phase.DECORATE:
        visitor.press("make_it_move")
        visitor.draw_walk()
        visitor.press("play")
        visitor.wait(0.5)
    assert app.phase is Phase.ATTRACT and app.failures >= 1
    assert not app.finished
    app.render(surface)  # the fallback still draws a frame


def test_privacy_keeps_nothing(tmp_path: Path, surface: pygame.Surface) -> None:
    directory = tmp_path / "gallery"
    (directory / "entries" / "old").mkdir(parents=True)
    gallery = Gallery(directory, keep_visitor_drawings=False)
    config = small_config(gallery={"keep_visitor_drawings": False})
    app = make_app(gallery, config)
    visitor = visitor_for(app, surface)
    visitor.draw_cat()
    assert app.recording is None
    visitor.press("make_it_move")
    visitor.draw_walk()
    visitor.press("play")
    visitor.wait(app.animation.duration * 2 + 1 if app.animation else 1)
    gallery.wait()
    assert [p for p in directory.rglob("*") if p.is_file()] == []
    assert gallery.entries() == []


@pytest.mark.parametrize("keep_failed_visits", ["auto", True])
def test_privacy_covers_failed_visits(
    tmp_path: Path, surface: pygame.Surface, keep_failed_visits: object
) -> None:
    settings = {"keep_visitor_drawings": False, "keep_failed_visits": keep_failed_visits}
    config = small_config(gallery={**settings, "directory": str(tmp_path)})
    gallery = Gallery.from_settings(config.gallery)
    app = make_app(gallery, config, pipeline=_BrokenController(CAT_SCALE, CAT_OFFSET))
    visitor = visitor_for(app, surface)
    visitor.draw_cat()
    visitor.press("make_it_move")
    visitor.draw_walk()
    visitor.press("play")
    visitor.wait(1.0)
    assert app.phase is Phase.ATTRACT and app.failures == 1
    gallery.wait()
    kept = sorted(p.relative_to(tmp_path).parts[0] for p in tmp_path.rglob("*") if p.is_file())
    if keep_failed_visits is True:  # asked for explicitly: the failed visit is kept for diagnosis
        assert app.last_diagnostic is not None and set(kept) == {"diagnostics"}
    else:  # "auto" follows keep_visitor_drawings = false: nothing at all
        assert app.last_diagnostic is None and kept == []


def test_idle_reset_deletes_an_unfinished_recording(visitor: Visitor) -> None:
    app = visitor.app
    visitor.draw_cat()
    recording = app.recording
    assert recording is not None and recording.exists()
    visitor.wait(app.config.idle.warning_after + app.config.idle.countdown + 0.5)
    assert app.phase is Phase.ATTRACT and not recording.exists()


def corner_taps(visitor: Visitor, count: int = 3) -> None:
    for _ in range(count):
        visitor.tap(20, 20)
        visitor.wait(0.1)


def test_hidden_gesture_and_pin_quit(gallery: Gallery) -> None:
    app = make_app(gallery, small_config(lockdown={"pin": "4711"}))
    visitor = visitor_for(app)
    corner_taps(visitor)
    assert app.keypad.is_open and app.phase is Phase.ATTRACT  # the taps drew nothing
    for key in "4712":
        visitor.press(f"key:{key}")
    visitor.press("key:ok")
    assert app.keypad.is_open and not app.finished and app.keypad.message
    for key in "4711":
        visitor.press(f"key:{key}")
    visitor.press("key:ok")
    assert app.finished


def test_repeated_wrong_pins_lock_the_keypad(gallery: Gallery) -> None:
    lockdown = {"pin": "4711", "max_attempts": 2, "lockout_seconds": 120.0}
    app = make_app(gallery, small_config(lockdown=lockdown))
    visitor = visitor_for(app)
    corner_taps(visitor)
    for _ in range(2):
        for key in "1234":
            visitor.press(f"key:{key}")
        visitor.press("key:ok")
    assert app.keypad.message == app.texts.get("lockdown.locked", minutes=2)
    for key in "4711":  # the right PIN, but locked
        visitor.press(f"key:{key}")
    visitor.press("key:ok")
    assert not app.finished and app.keypad.message == app.texts.get("lockdown.locked", minutes=2)


def test_keypad_closes_by_itself_and_without_pin_never_opens(gallery: Gallery) -> None:
    app = make_app(gallery, small_config(lockdown={"pin": "1234"}))
    visitor = visitor_for(app)
    corner_taps(visitor)
    assert app.keypad.is_open
    visitor.wait(app.config.lockdown.keypad_timeout + 0.5)
    assert not app.keypad.is_open and not app.finished
    no_pin = make_app(gallery)
    visitor = visitor_for(no_pin)
    corner_taps(visitor, 6)
    assert not no_pin.keypad.is_open


def test_no_key_or_window_close_quits_in_kiosk_mode(gallery: Gallery) -> None:
    app = make_app(gallery, kiosk_mode=True)
    for event in (
        pygame.event.Event(pygame.QUIT),
        pygame.event.Event(pygame.KEYDOWN, key=pygame.K_ESCAPE, mod=0),
        pygame.event.Event(pygame.KEYDOWN, key=pygame.K_F4, mod=pygame.KMOD_ALT),
        pygame.event.Event(pygame.KEYDOWN, key=pygame.K_q, mod=pygame.KMOD_CTRL),
    ):
        app.handle_event(event)
    assert not app.finished
    windowed = make_app(gallery, kiosk_mode=False)
    windowed.handle_event(pygame.event.Event(pygame.QUIT))
    assert windowed.finished


def test_commands_from_a_replay(gallery: Gallery) -> None:
    app = make_app(gallery, finish_after_play=True)
    visitor = visitor_for(app)
    for stroke in visitor.cat.strokes:
        visitor.stroke(stroke.points)
    app.command("motion")
    assert app.phase is Phase.MOTION
    visitor.draw_walk()
    app.command("play")
    assert app.phase is Phase.PLAY
    visitor.wait(10.0)
    assert app.finished
    app.command("reset")
    assert app.phase is Phase.ATTRACT
    app.command("no-such-command")  # logged, harmless


def test_ready_after_the_first_frame_and_watchdog(tmp_path: Path, surface: pygame.Surface) -> None:
    path = tmp_path / "notify.sock"
    server = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    server.bind(str(path))
    server.setblocking(False)
    try:
        notifier = Notifier(str(path), watchdog_interval=0.01)
        app = KioskApp(small_config(), SIZE, now=0.0, notifier=notifier, pipeline=CatPipeline())
        app.update(0.0, 0.01)
        messages = []
        try:
            while True:
                messages.append(server.recv(100).decode())
        except BlockingIOError:
            pass
        assert "READY=1" not in messages  # nothing shown yet
        app.render(surface)
        app.update(0.01, 0.01)
        try:
            while True:
                messages.append(server.recv(100).decode())
        except BlockingIOError:
            pass
        assert "READY=1" in messages and "WATCHDOG=1" in messages
    finally:
        server.close()


def test_under_the_journal_logs_are_structured(monkeypatch: pytest.MonkeyPatch) -> None:
    """The app leaves logging alone; ``run`` sets up one structured journal handler."""
    import logging

    from kiosk.cli.run import journal_logging
    from kiosk.logs import JournalFormatter

    root = logging.getLogger()
    saved, level = list(root.handlers), root.level
    monkeypatch.setenv("JOURNAL_STREAM", "8:1234")
    try:
        make_app(None, use_gallery=False)
        assert root.handlers == saved
        assert journal_logging() and journal_logging()  # configured once, not twice
        journal = [h for h in root.handlers if isinstance(h.formatter, JournalFormatter)]
        assert len(journal) == 1 and journal[0].formatter.journal_prefix  # type: ignore[union-attr]
        monkeypatch.delenv("JOURNAL_STREAM")
        assert not journal_logging()
    finally:
        root.handlers[:] = saved
        root.setLevel(level)


_samples = st.lists(
    st.tuples(
        st.floats(-50, SIZE[0] + 50),
        st.floats(-50, SIZE[1] + 50),
        st.booleans(),
        st.floats(0.0, 1.0),
        st.floats(0.0, 0.5),
    ),
    max_size=120,
)


@settings(max_examples=40, deadline=None)
@given(_samples)
def test_no_pen_input_ever_stops_the_kiosk(
    stream: list[tuple[float, float, bool, float, float]],
) -> None:
    """Whatever the pen does (taps, scribbles, off-screen, long pauses), the kiosk stays up."""
    from drivers.sample import PenSample

    app = make_app(None, use_gallery=False)
    surface = pygame.Surface((64, 64))
    now = 0.0
    for index, (x, y, down, pressure, pause) in enumerate(stream):
        app.handle_sample(
            PenSample(now, x, y, pressure if down else 0.0, down, True, source="fuzz")
        )
        now += pause
        app.update(now, 1 / 120)
        if index % 20 == 0:
            app.render(surface)
        assert isinstance(app.phase, Phase)
    app.update(now + 100.0, 1 / 120)
    assert not app.finished
    assert app.failures == 0
    assert app.phase is Phase.ATTRACT  # a long silence always ends in attract mode
