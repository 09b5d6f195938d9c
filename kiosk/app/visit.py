"""One visitor's visit as a state machine: attract, draw, decorate, motion, play, and back.

:class:`KioskApp` is the :class:`~kiosk.app.application.Application` the loop
runs. Time only comes in through :meth:`KioskApp.update` (``now``, seconds),
so the whole visit can be driven by synthetic pen samples in a test, with no
display and no clock. Drawing is the screens' job (``kiosk.app.screens``);
this module decides what state they show.

The pen alone drives it: a stroke that starts on a button is a press of that
button (it acts when the pen lifts on it), a stroke that starts in the
top-left corner is a tap for the hidden quit gesture, anything else is ink.
Touching the screen in attract mode starts a visit at once, and that first
stroke counts.

Staying up: every call from the loop is guarded. An exception anywhere
(recogniser, doodle interpreter, animation controller, renderer) is logged as
one structured line, the visit's recording is kept in the gallery's
``diagnostics/``, the visitor sees a friendly message and the kiosk goes back
to attract. Nothing a visitor does makes it exit.

Privacy: an idle reset or "new animal" drops the drawing from memory and the
screen and deletes the unfinished recording; only a finished animation is
kept, and only when ``gallery.keep_visitor_drawings`` allows.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import shutil
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TypeVar

import numpy as np
import pygame

from drivers.notice import Notice
from drivers.sample import PenSample, bounded_sample
from kiosk.animation.body import BodyPlan
from kiosk.animation.model import Animation, Pose
from kiosk.animation.skinning import Skin
from kiosk.app import screens
from kiosk.app.cursor import Cursor
from kiosk.app.keypad import Keypad
from kiosk.app.layout import Layout
from kiosk.app.live import LivePlayer, Reading
from kiosk.app.pipeline import Pipeline, SessionRecorder, Stages, StrokeFeeder
from kiosk.app.previews import PreviewLoader
from kiosk.app.reader import SketchReader
from kiosk.app.render import stage_view
from kiosk.app.screens.common import Painter
from kiosk.app.state import PenTarget, Phase, StageView, VisitView, same_frame
from kiosk.app.texts import Texts, load_texts
from kiosk.app.widgets import Button, button_at
from kiosk.bodyplans import KIOSK_CHOICES
from kiosk.config import KioskConfig
from kiosk.doodle.model import Segment
from kiosk.errors import MotionDoodlesError, NotInterpretable
from kiosk.gallery import Gallery, GalleryAnimation
from kiosk.lockdown import CornerGesture, event_requests_quit
from kiosk.reasons import Reason
from kiosk.service import Notifier
from kiosk.sketch.geometry import forget_contacts
from kiosk.sketch.model import PART_NAMES, Character
from kiosk.sketch.progress import SketchProgress
from kiosk.sketch.species import SpeciesGuess
from kiosk.strokes import Stroke

__all__ = ["KioskApp", "Phase"]

_T = TypeVar("_T")

log = logging.getLogger(__name__)

#: The most strokes kept per visit for the animal, and for the doodle (twelve links and
#: plenty of ears, whiskers and stripes); a stroke past it is not kept.
MAX_VISIT_STROKES = 40
#: What the visitor is told then, and when the drawing is too busy to read (in time, or at
#: all: the recogniser's reason), and for input that cannot be read at all.
TOO_MANY_STROKES = Reason.of("plenty_of_strokes")
TOO_SLOW = Reason.of("too_busy")
GENERIC = Reason.of("generic")

#: Seconds the pen may be up before a stroke the segmenter still holds is taken as done.
STROKE_SETTLE = 0.15
#: Seconds between re-reading an unfinished doodle to colour it.
PARTIAL_INTERVAL = 0.1
#: Readings in a row (every PARTIAL_INTERVAL) that must agree on a segment before it plays live.
LIVE_AGREE = 2
#: Seconds a device notice stays on screen.
NOTICE_SECONDS = 4.0
#: Seconds over which the play screen's view eases in from the motion screen's.
VIEW_EASE_SECONDS = 0.6
#: The view of an animation that fits the stage as drawn.
IDENTITY_VIEW: StageView = (1.0, (0.0, 0.0))


def _no_progress() -> SketchProgress:
    return SketchProgress(labels=(), links=0, missing=PART_NAMES, hint=None)


def _open_gallery(config: KioskConfig) -> Gallery | None:
    """The configured gallery; ``None`` (logged) when its folder cannot be used."""
    try:
        return Gallery.from_settings(config.gallery)
    except OSError as error:
        log.error("the gallery cannot be used, running without it: %s", error)
        return None


class KioskApp:
    """The kiosk: visit state, pen routing, idle reset, lockdown, gallery, recovery.

    ``surface_size`` is the drawing surface in pixels (pen samples arrive in
    these coordinates); ``now`` the loop's clock at start. ``notifier`` gets
    READY once the first frame has been shown and watchdog pings from every
    update; ``gallery`` keeps finished animations (``None``: the gallery the
    configuration names, or none when that cannot be opened; pass
    ``use_gallery=False`` for none at all); ``session_dir`` overrides where
    recordings in progress are written.
    ``pipeline`` replaces the real stages (tests: any :class:`~kiosk.app.pipeline.Stages`);
    ``source`` names the pen device (for the recording and the cursor);
    ``species`` is the play screen's first choice of how the animal moves
    (``guess``, a species or ``mix=NAME:W,...``; see
    :func:`kiosk.bodyplans.for_choice`). ``kiosk_mode`` defaults to
    ``display.fullscreen``; with
    ``finish_after_play`` :attr:`finished` becomes true once an animation
    has played through (replays).

    While the doodle is drawn the motion screen plays it a short way behind
    the pen (:class:`~kiosk.app.live.LivePlayer`; ``live_in_thread`` reads and
    re-animates on a worker thread, off the loop's; replays on a simulated
    clock do it in line so their frames do not depend on the machine), and
    the play screen takes over from where that playback is, without a jump.
    ``background_previews`` decodes the gallery's animations for attract mode
    on a worker thread, ahead of their turn (the live kiosk; in line otherwise,
    so a simulated clock gives the same frames; :mod:`kiosk.app.previews`).
    A finished animation goes to the gallery as what it is made of
    (:class:`~kiosk.gallery.GalleryAnimation`), rendered there from the
    skeleton, not captured off the screen.

    The app owns what serves the screens: its :class:`~kiosk.app.screens.common.Painter`
    (text and ink caches), the :class:`~kiosk.app.keypad.Keypad` and the
    :class:`~kiosk.app.cursor.Cursor`. It sets up no logging: that is the command
    line's job.
    """

    #: Leave the surface as it is when the view draws what it already shows
    #: (:func:`~kiosk.app.state.same_frame`); False draws every frame afresh.
    repeat_unchanged_frames: bool = True

    def __init__(
        self,
        config: KioskConfig,
        surface_size: tuple[int, int],
        *,
        now: float,
        notifier: Notifier | None = None,
        gallery: Gallery | None = None,
        session_dir: Path | None = None,
        pipeline: Stages | None = None,
        texts: Texts | None = None,
        source: str = "",
        kiosk_mode: bool | None = None,
        finish_after_play: bool = False,
        use_gallery: bool = True,
        live_in_thread: bool = True,
        background_reading: bool = False,
        background_previews: bool = False,
        species: str = "guess",
    ) -> None:
        self.config = config
        if gallery is None and use_gallery:
            gallery = _open_gallery(config)
        self.size = surface_size
        self.layout = Layout(surface_size[0], surface_size[1], config.display.ui_scale)
        self.notifier = notifier if notifier is not None else Notifier(None)
        self.gallery = gallery
        self.session_dir = session_dir
        self.pipeline: Stages = pipeline if pipeline is not None else Pipeline()
        self.texts = texts if texts is not None else load_texts(config.display.language)
        self.source = source
        self.kiosk_mode = config.display.fullscreen if kiosk_mode is None else kiosk_mode
        self.finish_after_play = finish_after_play
        self.live_in_thread = live_in_thread
        self.live_player: LivePlayer | None = None
        self.default_species = species
        self.gesture = CornerGesture.from_settings(config.lockdown)
        self.painter = Painter(self.layout)
        if gallery is not None:
            self.painter.previews = PreviewLoader(gallery, threaded=background_previews)
        self.keypad = Keypad(config.lockdown, self.texts)
        self.cursor = Cursor(config.lockdown.hide_cursor, self.kiosk_mode)

        self.now = now
        self.phase = Phase.ATTRACT
        self.phase_since = now
        self.attract_since = now
        self.quit_requested = False
        self.visits = 0
        self.failures = 0
        self.message: str | None = None
        #: A small notice at the foot of the screen (a tablet unplugged ...), and until when.
        self.notice: str | None = None
        self.notice_until = 0.0
        self.message_until = 0.0
        self.rendered_frames = 0
        self.ink_version = 0  # bumped whenever the strokes on screen change
        #: True when the last :meth:`render` left the surface as it was.
        self.last_frame_repeated = False
        self._shown: tuple[pygame.Surface, tuple[int, int], VisitView] | None = None
        self.attract_gallery_ok = True

        # Pen routing.
        self._segmenter: StrokeFeeder = self.pipeline.make_segmenter()
        self._segmenter_pending = False
        self._pen_down = False
        self._target: PenTarget | None = None
        #: The button a :attr:`PenTarget.BUTTON` stroke started on.
        self._target_button: str | None = None
        self._down_at = (0.0, 0.0)
        self._last_pen = (0.0, 0.0)
        self._pen_up_since: float | None = None
        self._pressed: str | None = None
        self._input_seen = False
        self.last_input = now
        self.live: list[tuple[float, float, float, float]] = []  # x, y, pressure, time

        # Reading the drawing: off the loop thread for the live kiosk (a tick never waits
        # for it), in line for tests and headless replays (the same input, the same frames).
        self._reader = SketchReader(self._read) if background_reading else None
        self._reading_version = 0
        self._read_failure: BaseException | None = None
        self._read_skin: Skin | None = None

        self._wipe()

    # --- the visit's state ---------------------------------------------------------------

    def _wipe(self) -> None:
        """Forget everything the visitor drew (screen and memory)."""
        self._reading_version += 1  # a reading still under way is of a drawing gone
        self.strokes: list[Stroke] = []
        self.progress = _no_progress()
        self.character: Character | None = None
        self.skin: Skin | None = None
        self.hint: str | None = None
        self.doodle: list[Stroke] = []
        self.segments: list[Segment] = []
        self.partial_segments: list[Segment] = []
        self._partial_at = 0.0
        self.play_at: float | None = None
        self.animation: Animation | None = None
        self.stage: StageView = IDENTITY_VIEW
        self._drop_live_player()
        self._live_now: float | None = None
        #: When the play screen took over from the live playback (its view eases in).
        self._takeover_at: float | None = None
        self.play_started = 0.0
        self.played_through = False
        self._saved_this_animation = False
        self.species_guess: SpeciesGuess | None = None
        self._guess_of: Character | None = None
        self.species_choice = self.default_species
        self.body: BodyPlan | None = None
        self.live = []
        self._recorder: SessionRecorder | None = None
        self.recording: Path | None = None
        self.ink_version += 1
        self.painter.forget()
        forget_contacts()
        # A stroke half-held by the segmenter is part of the drawing too.
        self._segmenter = self.pipeline.make_segmenter()
        self._segmenter_pending = False

    def _set_phase(self, phase: Phase) -> None:
        if phase is self.phase:
            return
        self.phase = phase
        self.phase_since = self.now
        if phase is Phase.ATTRACT:
            self.attract_since = self.now
        self.notifier.status(phase.value)
        if self._recorder is not None and phase is not Phase.ATTRACT:
            recorder_phase = {
                Phase.DRAW: "character",
                Phase.MOTION: "motion",
                Phase.PLAY: "play",
            }.get(phase)
            if recorder_phase is not None:
                self._guard("recording", self._recorder.phase, recorder_phase, None)

    def _start_visit(self) -> None:
        self._wipe()
        self.visits += 1
        self.message = None
        self._open_recording()
        self._set_phase(Phase.DRAW)  # marks "character" in the new recording

    def _open_recording(self) -> None:
        path: Path | None = None
        if self.session_dir is not None:
            if self.gallery is None or self.gallery.keep_recordings_enabled():
                self.session_dir.mkdir(parents=True, exist_ok=True)
                path = self.session_dir / f"visit-{self.visits:06d}.jsonl"
        elif self.gallery is not None:
            path = self.gallery.new_recording()
        if path is None:
            return
        try:
            self._recorder = self.pipeline.open_session(path, self.source or "unknown", self.size)
            self.recording = path
        except Exception:
            log.exception("cannot open the session recording", extra={"path": str(path)})
            self._recorder = None
            self.recording = None

    def _close_recording(self) -> Path | None:
        recording = self.recording
        if self._recorder is not None:
            try:
                self._recorder.close()
            except Exception:
                log.exception("closing the session recording failed")
        self._recorder = None
        self.recording = None
        return recording

    def _end_visit(self) -> None:
        """The visitor is gone (idle, reset, new animal): nothing unfinished is kept."""
        recording = self._close_recording()
        if recording is not None:
            if self.gallery is not None:
                self.gallery.discard(recording)
            elif self.session_dir is None:
                recording.unlink(missing_ok=True)
        self._wipe()

    def reset(self) -> None:
        """Back to attract, the drawing wiped."""
        self._end_visit()
        self.keypad.close()
        self._set_phase(Phase.ATTRACT)

    # --- guarded entry points -----------------------------------------------------------

    def _guard(self, where: str, function: Callable[..., _T], *args: object) -> _T | None:
        try:
            return function(*args)
        except Exception as error:
            self._fail(where, error)
            return None

    def _fail(self, where: str, error: BaseException) -> None:
        """Log, keep the recording for diagnosis, tell the visitor, go back to attract."""
        self.failures += 1
        phase = self.phase.value
        with contextlib.suppress(Exception):
            log.error(
                "visit failed in %s during %s",
                where,
                phase,
                exc_info=(type(error), error, error.__traceback__),
                extra={"where": where, "phase": phase, "visit": self.visits},
            )
        kept: Path | None = None
        try:
            recording = self._close_recording()
            text = "".join(traceback.format_exception(error)).rstrip()
            if self.gallery is not None:
                kept = self.gallery.keep_diagnostic(recording, f"{where} during {phase}\n{text}")
            else:
                kept = recording
        except Exception:
            log.exception("keeping the recording for diagnosis failed")
        self.last_diagnostic = kept
        try:
            self._wipe()
        except Exception:
            self.strokes, self.doodle, self.character = [], [], None
        if self.phase is Phase.ATTRACT:
            self.attract_gallery_ok = False  # the gallery is the likely cause; show the demo
        self._set_phase(Phase.ATTRACT)
        self._target = PenTarget.SWALLOW if self._pen_down else None
        self.keypad.close()
        self.message = self.texts.get("error.sorry")
        self.message_until = self.now + self.config.idle.message_time

    last_diagnostic: Path | None = None

    # --- Application protocol --------------------------------------------------------------

    @property
    def finished(self) -> bool:
        return self.quit_requested

    def handle_sample(self, sample: PenSample) -> None:
        # The boundary: no coordinate past the surface's margin reaches drawing code.
        bounded = bounded_sample(sample, self.size)
        if bounded is not None:
            self._guard("pen input", self._handle_sample, bounded)

    def handle_event(self, event: pygame.event.Event) -> None:
        kind = (
            "quit" if event.type == pygame.QUIT else "key" if event.type == pygame.KEYDOWN else ""
        )
        key = pygame.key.name(event.key) if event.type == pygame.KEYDOWN else None
        if event_requests_quit(kind, key, self.kiosk_mode):
            self.quit_requested = True

    def show_notice(self, notice: Notice) -> None:
        """Show ``notice``, translated, for a few seconds; the visit goes on."""
        self.notice = self.texts.notice(notice)
        self.notice_until = self.now + NOTICE_SECONDS

    def command(self, name: str) -> None:
        self._guard(f"command {name}", self._command, name)

    def update(self, now: float, dt: float) -> None:
        self.now = now
        if self.rendered_frames and not self.notifier.ready_sent:
            self.notifier.ready()  # the frame rendered before this tick is on the screen
        self.notifier.watchdog()
        self._guard("update", self._update, now)

    def render(self, surface: pygame.Surface) -> None:
        """Draw the frame, or leave ``surface`` as it is when it already shows this view.

        A screen waiting for the pen looks the same frame after frame; drawing
        it again (a full-screen fill, the ink layer, the texts) is most of a
        headless replay's time. :attr:`last_frame_repeated` says which it was.
        """
        self.last_frame_repeated = False
        try:
            view = self.view()
            shown = self._shown
            if (
                self.repeat_unchanged_frames
                and shown is not None
                and shown[0] is surface
                and shown[1] == surface.get_size()
                and same_frame(shown[2], view)
            ):
                self.last_frame_repeated = True
            else:
                self._shown = None
                screens.render(surface, view, self.painter)
                self._shown = (surface, surface.get_size(), view)
        except Exception as error:
            self._shown = None
            self._fail("render", error)
            try:
                screens.render_fallback(surface, self.texts.get("error.sorry"), self.painter)
            except Exception:
                surface.fill((250, 248, 240))
        self.rendered_frames += 1
        self.cursor.follow(self.source)

    def view(self) -> VisitView:
        """A frozen snapshot of what the screens show now."""
        return VisitView(
            phase=self.phase,
            now=self.now,
            attract_since=self.attract_since,
            config=self.config,
            layout=self.layout,
            texts=self.texts,
            buttons=tuple(self.buttons()),
            pressed=self.pressed_button(),
            strokes=tuple(self.strokes),
            progress=self.progress,
            character=self.character,
            skin=self.skin,
            hint=self.hint,
            doodle=tuple(self.doodle),
            segments=tuple(self.segments),
            partial_segments=tuple(self.partial_segments),
            live=tuple(self.live),
            playing_soon=self.play_at is not None,
            animation=self.animation,
            pose=self.current_pose(),
            stage=self._shown_stage(),
            ink_version=self.ink_version,
            notice=self.notice,
            message=self.message,
            countdown=self.countdown_left(),
            keypad=self.keypad.view(),
            gallery=self.gallery,
            show_gallery=self.attract_gallery_ok,
            species_text=self._species_text(),
        )

    def _species_text(self) -> str | None:
        """``I think it's a cat. Moving as: a horse`` (play screen), else ``None``."""
        if self.phase is not Phase.PLAY or self.species_guess is None or self.body is None:
            return None
        guess = self.texts.get(f"species.{self.species_guess.form}")
        moving = self.texts.get(f"species.{self.body.form}")
        if len(self.body.mix) > 1:
            moving = " + ".join(
                f"{round(100 * w)}% {self.texts.get(f'species.{n}')}"
                for n, w in self.body.mix.items()
            )
        return self.texts.get("play.species", guess=guess, moving=moving)

    # --- commands -----------------------------------------------------------------------

    def _command(self, name: str) -> None:
        if name == "reset":
            self.reset()
        elif name == "quit":
            self.quit_requested = True
        elif name == "motion":
            self._flush_stroke()
            if self.phase is Phase.ATTRACT:
                return
            if self.character is None:
                self._recognize(force=True)
            if self.character is not None:
                self._go_to_motion()
        elif name == "play":
            self._flush_stroke()
            if self.phase is Phase.MOTION and self.segments:
                self._start_play()
        else:
            log.warning("unknown command %r", name)

    # --- pen routing --------------------------------------------------------------------

    def _handle_sample(self, sample: PenSample) -> None:
        self._input_seen = True
        if sample.source and sample.source != self.source:
            self.source = sample.source
        x, y = sample.x, sample.y
        if sample.tip_down and not self._pen_down:
            self._pen_down = True
            self._pen_up_since = None
            self._on_pen_down(x, y)
        elif not sample.tip_down and self._pen_down:
            self._pen_down = False
            self._pen_up_since = self.now
            end = (x, y) if sample.in_range else self._last_pen
            self._on_pen_up(*end)
        if sample.tip_down:
            self._last_pen = (x, y)
        if self._recorder is not None:
            self._recorder.sample(sample)
        if self._target is PenTarget.CANVAS or self._segmenter_pending:
            if sample.tip_down and self._target is PenTarget.CANVAS:
                self.live.append((x, y, sample.pressure, sample.time))
            stroke = self._segmenter.feed(sample)
            self._segmenter_pending = True
            if stroke is not None:
                self._segmenter_pending = False
                self._on_stroke(stroke)
        elif sample.tip_down and self._target is PenTarget.BUTTON:
            name = self._target_button
            self._pressed = name if name and self._button_named(name, x, y) else None

    def buttons(self) -> list[Button]:
        """The buttons of the current screen (what the screens draw and the pen can hit)."""
        if self.keypad.is_open:
            return self.layout.keypad_buttons()
        if self.phase is Phase.DRAW:
            return self.layout.draw_buttons(bool(self.strokes))
        if self.phase is Phase.DECORATE:
            return self.layout.decorate_buttons()
        if self.phase is Phase.MOTION:
            return self.layout.motion_buttons(bool(self.segments), bool(self.doodle or self.live))
        if self.phase is Phase.PLAY:
            return self.layout.play_buttons() + self.layout.species_buttons(
                KIOSK_CHOICES, self._selected_choice()
            )
        return []

    def _selected_choice(self) -> str:
        return "mix" if self.species_choice.startswith("mix") else self.species_choice

    def _button_named(self, name: str, x: float, y: float) -> bool:
        return any(b.name == name and b.contains(x, y) for b in self.buttons())

    def pressed_button(self) -> str | None:
        return self._pressed if self._pen_down else None

    def countdown_left(self) -> float | None:
        """Seconds until the idle reset while the countdown shows, else ``None``."""
        if self.phase is Phase.ATTRACT or self.keypad.is_open:
            return None
        idle = self.config.idle
        limit = idle.play_warning_after if self.phase is Phase.PLAY else idle.warning_after
        quiet = self.now - self.last_input
        if quiet < limit:
            return None
        return max(0.0, limit + idle.countdown - quiet)

    def _on_pen_down(self, x: float, y: float) -> None:
        self._down_at = (x, y)
        self._pressed = None
        if self._segmenter_pending and self._target is PenTarget.CANVAS_UP:
            self._target = PenTarget.CANVAS
            return  # the tip chattered: the segmenter decides whether this is the same stroke
        if self._segmenter_pending:
            self._flush_stroke()
        self._target_button = None
        if self.keypad.is_open:
            self._target = PenTarget.SWALLOW
            button = button_at(self.layout.keypad_buttons(), x, y)
            if button is not None and self.keypad.press(button.name.split(":", 1)[1], self.now):
                self.quit_requested = True
            return
        if self.countdown_left() is not None:
            self._target = PenTarget.SWALLOW  # "still here": the touch only cancels the countdown
            return
        if self.message is not None:
            self.message = None
        if self.gesture.in_corner(x, y):
            self._target = PenTarget.CORNER
            return
        button = button_at(self.buttons(), x, y)
        if button is not None:
            self._target = PenTarget.BUTTON
            self._target_button = button.name
            self._pressed = button.name
            return
        if self.phase is Phase.PLAY:
            self._target = PenTarget.SWALLOW
            return
        if self.phase is Phase.ATTRACT:
            self._start_visit()
        if self._full():
            # Past the cap the pen leaves no ink: the sentence says why at once, and the
            # screen stays as it is (a visit of hundreds of strokes costs no more to show).
            self.hint = self.texts.reason(TOO_MANY_STROKES)
            self._target = PenTarget.SWALLOW
            return
        if self.phase is Phase.MOTION:
            self.play_at = None  # the visitor goes on drawing: play waits
        self._target = PenTarget.CANVAS
        self.live = []

    def _full(self) -> bool:
        """True when the drawing (or the doodle) holds :data:`MAX_VISIT_STROKES` strokes."""
        if self.phase in (Phase.DRAW, Phase.DECORATE):
            return len(self.strokes) >= MAX_VISIT_STROKES
        return self.phase is Phase.MOTION and len(self.doodle) >= MAX_VISIT_STROKES

    def _on_pen_up(self, x: float, y: float) -> None:
        target = self._target
        if target is PenTarget.CORNER:
            self._target = None
            moved = np.hypot(x - self._down_at[0], y - self._down_at[1])
            if moved < self.gesture.corner_size and self.gesture.tap(x, y, self.now):
                self.keypad.open(self.now)
        elif target is PenTarget.BUTTON:
            self._target = None
            self._pressed = None
            name = self._target_button
            self._target_button = None
            if name is not None and self._button_named(name, x, y):
                self._press(name)
        elif target is PenTarget.SWALLOW:
            self._target = None
        elif target is PenTarget.CANVAS:
            self._target = PenTarget.CANVAS_UP  # the segmenter gets samples until it settles

    def _flush_stroke(self) -> None:
        if not self._segmenter_pending:
            return
        self._segmenter_pending = False
        stroke = self._segmenter.flush()
        if stroke is not None:
            self._on_stroke(stroke)
        self.live = []

    def _on_stroke(self, stroke: Stroke) -> None:
        self.live = []
        if self._full():
            # Reading grows with the strokes: past the cap a stroke is not kept, and the
            # visitor is told why rather than the kiosk slowing down (a stroke whose
            # pen-down came before the cap; later ones leave no ink, see _on_pen_down).
            self.hint = self.texts.reason(TOO_MANY_STROKES)
            self.ink_version += 1
            return
        if self.phase in (Phase.DRAW, Phase.DECORATE):
            self.strokes.append(stroke)
            self.ink_version += 1
            self._after_strokes_changed()
        elif self.phase is Phase.MOTION:
            self.doodle.append(stroke)
            self.ink_version += 1
            self._interpret_doodle()

    # --- buttons ------------------------------------------------------------------------

    def _press(self, name: str) -> None:
        if name == "undo" and self.strokes:
            self.strokes.pop()
            self.ink_version += 1
            self._after_strokes_changed()
        elif name == "start_over":
            self.strokes = []
            self.ink_version += 1
            self._after_strokes_changed()
        elif name in ("clear_motion", "change_motion") or (
            name == "make_it_move" and self.character is not None
        ):
            self._go_to_motion()
        elif name == "new_animal":
            self._end_visit()
            self._start_visit()
        elif name == "play" and self.segments:
            self._start_play()
        elif name == "play_again" and self.animation is not None:
            self.play_started = self.now
            self.played_through = False
            self._drop_live_player()
            self._takeover_at = None
        elif name.startswith("species_") and self.phase is Phase.PLAY:
            # Replays at once, moving as the chosen animal.
            self.species_choice = name.removeprefix("species_")
            self._drop_live_player()
            self._start_play()

    # --- drawing the animal -------------------------------------------------------------

    def _after_strokes_changed(self) -> None:
        self._reading_version += 1
        if self._reader is not None:
            self._reader.submit(self._reading_version, self.strokes)  # taken up in _update
            return
        self._show_progress(self.pipeline.progress(self.strokes, self.config.sketch))
        self._recognize(force=False)

    def _read(
        self, strokes: Sequence[Stroke]
    ) -> tuple[SketchProgress, BaseException | None, Skin | None]:
        """The worker's job: the live reading, the recognition and the animal's skin."""
        progress = self.pipeline.progress(strokes, self.config.sketch)
        if progress.character is None and len(strokes) >= len(PART_NAMES):
            try:
                character = self.pipeline.recognize(
                    strokes, self.config.sketch, self.config.doodle.jump_line_factor
                )
            except MotionDoodlesError as failure:
                return progress, failure, None
            progress = dataclasses.replace(progress, character=character)
        skin = None if progress.character is None else self.pipeline.skin(progress.character)
        return progress, None, skin

    def _take_reading(self) -> None:
        """Apply the worker's reading of the current strokes, once it is there."""
        assert self._reader is not None
        reading = self._reader.poll()
        if reading is None or reading.version != self._reading_version:
            return
        if self.phase not in (Phase.DRAW, Phase.DECORATE):
            return
        if reading.timed_out or reading.progress is None:
            failure = reading.failure
            if isinstance(failure, BaseException) and not isinstance(failure, Exception):
                raise failure
            if failure is not None and not isinstance(failure, MotionDoodlesError):
                raise failure  # a bug in a stage: the visit's guard recovers
            self.hint = self.texts.reason(TOO_SLOW)
            return
        self._show_progress(reading.progress)
        self._read_failure = reading.failure
        self._read_skin = reading.extra if isinstance(reading.extra, Skin) else None
        self._recognize(force=False)

    def _show_progress(self, progress: SketchProgress) -> None:
        self.progress = progress
        self.hint = None if progress.hint is None else self.texts.reason(progress.hint)

    def _recognize(self, force: bool) -> None:
        if len(self.strokes) < len(PART_NAMES) and not force:
            self.character = None
            self.skin = None
            if self.phase is Phase.DECORATE:
                self._set_phase(Phase.DRAW)
            return
        if not self.strokes:
            return
        failure, self._read_failure = self._read_failure, None
        try:
            character = self.progress.character
            if character is None and failure is not None and not force:
                raise failure  # the worker already tried: its reason, not a second try
            if character is None:
                character = self.pipeline.recognize(
                    self.strokes, self.config.sketch, self.config.doodle.jump_line_factor
                )
        except MotionDoodlesError as reason:
            # Unusable input (no strokes, NaN) has no reason of its own for a visitor.
            why = reason.reason if isinstance(reason, NotInterpretable) else GENERIC
            self.hint = self.texts.reason(why)
            if self.phase is Phase.DECORATE and self.character is not None:
                return  # keep the animal recognised before this stroke
            self.character = None
            self._set_phase(Phase.DRAW)
            return
        skin, self._read_skin = self._read_skin, None
        if character is not self.progress.character:
            skin = None  # the worker bound the animal it recognised, not this one
        self.character = character
        self.skin = skin if skin is not None else self.pipeline.skin(character)
        self.hint = None
        if self.phase is Phase.DRAW:
            self._set_phase(Phase.DECORATE)

    # --- the motion ---------------------------------------------------------------------

    def _go_to_motion(self) -> None:
        self.doodle = []
        self.segments = []
        self.partial_segments = []
        self.play_at = None
        self.animation = None
        self.stage = IDENTITY_VIEW
        self.hint = None
        self.ink_version += 1
        self._drop_live_player()
        if self.character is not None:
            animation = self.config.animation
            # Moving as the play screen will (its first choice, the guess unless the visitor
            # chose), so the live frames are the play screen's and the takeover is seamless.
            self.live_player = LivePlayer(
                self.character,
                self._read_live,
                fps=animation.fps,
                speed=animation.speed,
                threaded=self.live_in_thread,
                body=self._body_plan(),
                agree=LIVE_AGREE,
            )
        self._set_phase(Phase.MOTION)

    def _interpret_doodle(self) -> None:
        assert self.character is not None
        self.partial_segments = []
        try:
            self.segments = self.pipeline.interpret(self.doodle, self.character, self.config.doodle)
        except NotInterpretable as reason:
            self.segments = []
            self.hint = self.texts.reason(reason.reason)
            return
        if self.segments:
            self.hint = None
            # A stroke the segmenter ends once the next has begun (a short lift) does not
            # start the countdown to play: the visitor is drawing.
            self.play_at = None if self._pen_down else self.now + self.config.animation.play_delay
        else:
            self.hint = self.texts.get("motion.nothing")
        if self.live_player is not None:
            self.live_player.submit(self.doodle)

    def _interpret_live(self) -> None:
        """Hand the doodle so far, the stroke being drawn included, to the live player."""
        if self.character is None or self.live_player is None:
            return
        # The segmenter's stroke in progress, not the raw samples: exactly the samples the
        # finished stroke will hold (pressure thresholds, duplicates, clock), so what is
        # read live is what the play screen reads.
        stroke = self._segmenter.current_stroke()
        if stroke is None or len(stroke) < 3:
            return
        self.live_player.submit([*self.doodle, stroke])

    def _read_live(self, strokes: list[Stroke]) -> Reading:
        """The live colouring's reading of ``strokes`` (on the live player's thread)."""
        character = self.character
        if character is None:
            return Reading()
        reading = self.pipeline.interpret_partial(strokes, character, self.config.doodle, self.size)
        return Reading(tuple(reading.segments), reading.last_may_grow)

    def _advance_live(self, now: float) -> None:
        """One tick of the live playback; its reading colours the stroke being drawn."""
        player = self.live_player
        dt = 0.0 if self._live_now is None else now - self._live_now
        self._live_now = now
        if player is None:
            return
        player.advance(dt)
        self.partial_segments = list(player.reading.segments)

    def _drop_live_player(self) -> None:
        player = getattr(self, "live_player", None)
        if player is not None:
            player.close()
        self.live_player = None

    # --- playing ------------------------------------------------------------------------

    def _body_plan(self) -> BodyPlan:
        """The body plan of the visitor's species choice (the drawing's guess by default)."""
        assert self.character is not None
        if self.species_guess is None or self._guess_of is not self.character:
            self.species_guess = self.pipeline.species(self.character)
            self._guess_of = self.character
        return self.pipeline.body_plan(self.species_choice, self.species_guess)

    def _start_play(self) -> None:
        assert self.character is not None
        animation = self.config.animation
        self.play_at = None
        self.body = self._body_plan()
        self.animation = self.pipeline.animate(
            self.character, self.segments, animation.fps, animation.speed, body=self.body
        )
        self.stage = self._stage_view(self.animation)
        self.play_started = self.now
        self._takeover_at = None
        player = self.live_player
        if player is not None and player.playing:
            # Go on from where the live playback is, easing away any difference.
            self.play_started = self.now - player.take_over(self.animation)
            self._takeover_at = self.now
        else:
            self._drop_live_player()
        self.played_through = False
        self._saved_this_animation = False
        self._set_phase(Phase.PLAY)

    def _shown_stage(self) -> StageView:
        """The stage view, eased in from the motion screen's (as drawn) after a takeover."""
        if self._takeover_at is None or self.phase is not Phase.PLAY:
            return self.stage
        x = min(max((self.now - self._takeover_at) / VIEW_EASE_SECONDS, 0.0), 1.0)
        w = x * x * (3.0 - 2.0 * x)
        scale, (dx, dy) = self.stage
        return (1.0 + (scale - 1.0) * w, (dx * w, dy * w))

    def _stage_view(self, animation: Animation) -> StageView:
        """How to show ``animation`` so the animal stays on the stage (identity if it does)."""
        if self.character is None or self.skin is None or not animation.frames:
            return IDENTITY_VIEW
        canvas = self.layout.canvas
        stage = (canvas.left, canvas.top, canvas.width, canvas.height)
        return stage_view(self.character, self.skin, animation, stage)

    def current_pose(self) -> Pose | None:
        """The pose on screen now: the live playback's while doodling, else the animation's.

        The animation's is the last one once it has played ``loops`` times;
        during the first play-through after the live playback, eased from it.
        """
        player = self.live_player
        if self.phase is Phase.MOTION:
            return player.pose() if player is not None and player.playing else None
        animation = self.animation
        if animation is None or not animation.frames:
            return None
        elapsed = self.now - self.play_started
        duration = max(animation.duration, len(animation.frames) / animation.fps)
        if player is not None and 0.0 <= elapsed < duration:
            return player.pose_in(animation, elapsed)
        loops = self.config.animation.loops
        if elapsed >= duration * loops:
            return animation.frames[-1]
        index = int((elapsed % duration) * animation.fps)
        return animation.frames[min(max(index, 0), len(animation.frames) - 1)]

    def _play_tick(self) -> None:
        animation = self.animation
        if animation is None:
            return
        duration = max(animation.duration, len(animation.frames) / animation.fps)
        elapsed = self.now - self.play_started
        if elapsed >= duration and not self._saved_this_animation:
            self._saved_this_animation = True
            self._save_to_gallery()
        if elapsed >= duration * self.config.animation.loops:
            self.played_through = True
            if self.finish_after_play:
                self.quit_requested = True

    def _save_to_gallery(self) -> None:
        """Hand the finished animation to the gallery, which renders it from the skeleton."""
        if self.gallery is None or not self.gallery.keeps_animations or self.character is None:
            return
        copy: Path | None = None
        if self.recording is not None and self.recording.exists():
            copy = self.recording.with_name(self.recording.stem + "-kept.jsonl")
            shutil.copyfile(self.recording, copy)
        if self.segments:
            speed = self.config.animation.speed
            kept = GalleryAnimation(self.character, self.segments, speed, body=self.body)
            self.gallery.save_async(kept, copy)
        elif copy is not None:
            copy.unlink(missing_ok=True)

    # --- the tick -----------------------------------------------------------------------

    def _update(self, now: float) -> None:
        if self._reader is not None:
            self._take_reading()
        if self._input_seen:
            self._input_seen = False
            self.last_input = now
        if (
            self._segmenter_pending
            and not self._pen_down
            and self._pen_up_since is not None
            and now - self._pen_up_since >= STROKE_SETTLE
        ):
            self._flush_stroke()
        self.keypad.expire(now)
        if self.message is not None and now >= self.message_until:
            self.message = None
        if self.notice is not None and now >= self.notice_until:
            self.notice = None
        left = self.countdown_left()
        if left is not None and left <= 0.0:
            log.info("idle: back to attract", extra={"phase": self.phase.value})
            self.reset()
            return
        if self.phase is Phase.MOTION:
            if (
                self._pen_down
                and self._target is PenTarget.CANVAS
                and now - self._partial_at >= PARTIAL_INTERVAL
            ):
                self._partial_at = now
                self._interpret_live()
            self._advance_live(now)
            if self.play_at is not None and not self._pen_down and now >= self.play_at:
                self._flush_stroke()  # a stroke still pending restarts the countdown
                if self.play_at is not None and now >= self.play_at and self.segments:
                    self._start_play()
        elif self.phase is Phase.PLAY:
            self._play_tick()
