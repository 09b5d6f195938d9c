"""Captured input replayed through the real loop as a fake pen device.

Reading: :func:`load_parts` turns a file into pen samples: a session
recording (``.jsonl``) keeps its recorded samples (hover included), split
into its character and motion phases when it has both; every other drawing
file (InkML, device recordings) becomes strokes via
:func:`kiosk.files.drawing.read_drawing`, and :func:`samples_from_strokes`
turns those into pen-down, moves and pen-up.

Playing: a :class:`ReplayFeed` holds one or two *parts* (the character, then
the motion doodle) and puts their samples into the loop's
:class:`~drivers.queue.SampleQueue` at their recorded pace divided by
``speed``, either from its own thread on the real clock (:meth:`ReplayFeed.start`,
a :class:`~drivers.source.PenSource`) or, for headless runs, from the loop's
``before_tick`` hook on the simulated clock (:meth:`ReplayFeed.feed_until`),
which makes the run deterministic. A part starts only when the director
releases it.

Directing: :class:`ReplayDirector` wraps the application. Once every sample
of the character part has been handled and the pen has rested for
``pause`` seconds it sends ``command("motion")`` and, ``pause`` simulated
seconds later, releases the doodle;
after the doodle ``command("play")``; then it waits until the application
reports ``finished`` or ``play_timeout`` seconds pass (the estimated length
of the animation plus a margin). With one file it sends ``play`` after it.

This module plays input; it draws nothing itself.
"""

from __future__ import annotations

import itertools
import logging
import math
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

import pygame

from drivers.notice import Notice
from drivers.sample import PenSample
from drivers.source import SampleSink
from kiosk.app.application import Application
from kiosk.errors import UnusableInput
from kiosk.files.drawing import read_drawing
from kiosk.files.session import read_session
from kiosk.strokes import Stroke

__all__ = [
    "ReplayDirector",
    "ReplayFeed",
    "load_parts",
    "load_samples",
    "paced",
    "samples_from_strokes",
]

log = logging.getLogger(__name__)

#: Seconds between strokes when a file's strokes overlap in time (no T channel).
_STROKE_GAP = 0.3
#: Seconds of hover lead-in before the first stroke, so a replay starts calmly.
_LEAD_IN = 0.2
#: The longest pause replayed, in seconds (a longer one in the file is shortened to it).
MAX_GAP = 10.0
#: A first time beyond this many seconds is taken as 0 (the clock is broken, not late).
MAX_TIME = 1e10


def samples_from_strokes(strokes: Sequence[Stroke], *, source: str = "replay") -> list[PenSample]:
    """Pen samples for ``strokes``: each stroke is pen-down, moves, pen-up at its last point.

    Times start at 0 (the first stroke's first point, after a short hover
    lead-in) and never run backwards: a stroke that starts before the
    previous one ended is moved to start ``_STROKE_GAP`` seconds after it.
    """
    samples: list[PenSample] = []
    if not strokes:
        return samples
    origin = float(strokes[0].times[0]) - _LEAD_IN
    shift = -origin
    previous_end = 0.0
    first = strokes[0]
    samples.append(
        PenSample(
            time=0.0,
            x=float(first.points[0, 0]),
            y=float(first.points[0, 1]),
            tip_down=False,
            source=source,
        )
    )
    for stroke in strokes:
        if len(stroke) == 0:
            continue
        times = stroke.times.astype(float) + shift
        if times[0] < previous_end + 1e-3:
            extra = previous_end + _STROKE_GAP - times[0]
            shift += extra
            times = times + extra
        for (x, y), t, pressure in zip(
            stroke.points.tolist(), times.tolist(), stroke.pressure.tolist(), strict=True
        ):
            samples.append(
                PenSample(
                    time=t,
                    x=x,
                    y=y,
                    pressure=max(float(pressure), 0.05),
                    tip_down=True,
                    source=source,
                )
            )
        last_x, last_y = stroke.points[-1].tolist()
        previous_end = float(times[-1]) + 0.005
        samples.append(
            PenSample(time=previous_end, x=last_x, y=last_y, tip_down=False, source=source)
        )
    return paced(samples)


def load_samples(path: Path, *, source: str | None = None) -> list[PenSample]:
    """The pen samples of a drawing file, times from 0; ``UnusableInput`` if it has none."""
    parts = load_parts(path, source=source)
    if len(parts) == 1:
        return parts[0]
    # A session with several phases read as one drawing: lay them end to end.
    joined: list[PenSample] = []
    for part in parts:
        offset = joined[-1].time + _STROKE_GAP if joined else 0.0
        joined.extend(replace(sample, time=sample.time + offset) for sample in part)
    return joined


def load_parts(path: Path, *, source: str | None = None) -> list[list[PenSample]]:
    """The file's samples as replay parts, each with times from 0.

    A session recording whose header says its samples are in surface pixels
    keeps every recorded sample (hover too); if it marks ``character`` and
    ``motion`` phases those become two parts, so one session file replays a
    whole visit. Everything else is one part made from its strokes.
    """
    name = source or f"replay:{path.name}"
    if not path.is_file():
        raise UnusableInput(f"{path}: no such file")
    parts: list[list[PenSample]] | None = None
    if path.suffix.lower() == ".jsonl":
        parts = _session_parts(path, name)
    if parts is None:
        parts = [samples_from_strokes(read_drawing(path), source=name)]
    parts = [part for part in parts if part]
    if not parts or not any(sample.tip_down for part in parts for sample in part):
        raise UnusableInput(f"{path}: no strokes to replay")
    return parts


def _session_parts(path: Path, source: str) -> list[list[PenSample]] | None:
    """The recorded samples of a session file by phase, or None to read it as strokes."""
    recorded = read_session(path)
    samples = recorded.samples
    if not samples:
        return None
    if recorded.header.get("units", "surface") != "surface":
        return None  # device units: read_drawing maps them onto the surface
    names = [name for _, name in recorded.phases]
    if "character" in names and "motion" in names:
        parts = [recorded.samples_in("character"), recorded.samples_in("motion")]
    else:
        parts = [list(samples)]
    return [_from_zero(part, source) for part in parts if part]


def _from_zero(samples: Sequence[PenSample], source: str) -> list[PenSample]:
    samples = paced(samples)
    origin = samples[0].time - _LEAD_IN
    return [replace(sample, time=sample.time - origin, source=source) for sample in samples]


def paced(samples: Sequence[PenSample], max_gap: float = MAX_GAP) -> list[PenSample]:
    """``samples`` with times that never run backwards and never pause longer than ``max_gap``.

    A recorded clock can step back (out-of-order timestamps) or jump (a gap
    of hours, a time of 1e300): played as recorded the first would hold
    samples back and the second would never end. A step back becomes no
    step, a jump ``max_gap`` seconds; samples with a non-finite time are
    dropped. Samples already in order with no long pause are returned as they are.
    """
    finite = [sample for sample in samples if math.isfinite(sample.time)]
    steps = [b.time - a.time for a, b in itertools.pairwise(finite)]
    if len(finite) == len(samples) and all(0.0 <= step <= max_gap for step in steps):
        return list(samples)
    if not finite:
        return []
    paced_samples = [finite[0]]
    clock = finite[0].time if abs(finite[0].time) <= MAX_TIME else 0.0
    paced_samples[0] = replace(finite[0], time=clock)
    for sample, step in zip(finite[1:], steps, strict=True):
        clock += min(max(step, 0.0), max_gap)
        paced_samples.append(replace(sample, time=clock))
    return paced_samples


class ReplayFeed:
    """A fake pen device playing ``parts`` (lists of samples with times from 0) one after another.

    Each part starts when :meth:`release` is called for it (part 0 at the
    start); its samples then come at ``release time + sample.time / speed``.
    Emitted samples carry those times as :attr:`PenSample.time`.
    """

    name: str

    def __init__(
        self, parts: Sequence[Sequence[PenSample]], *, speed: float = 1.0, name: str = "replay"
    ) -> None:
        if speed <= 0:
            raise UnusableInput(f"--speed must be positive, not {speed}")
        if not parts:
            raise UnusableInput("nothing to replay")
        self.name = name
        self.parts = [list(part) for part in parts]
        self.speed = speed
        self._lock = threading.Lock()
        self._release_times: list[float | None] = [None] * len(self.parts)
        self._next_index = [0] * len(self.parts)
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._wake = threading.Event()

    # ------------------------------------------------------------ scheduling

    def release(self, part: int, at: float) -> None:
        """Let ``part`` start at clock time ``at``."""
        with self._lock:
            if self._release_times[part] is None:
                self._release_times[part] = at
        self._wake.set()

    def emitted(self, part: int) -> int:
        """How many samples of ``part`` have been put so far."""
        with self._lock:
            return self._next_index[part]

    def part_done(self, part: int) -> bool:
        return self.emitted(part) == len(self.parts[part])

    def part_duration(self, part: int) -> float:
        """Seconds ``part`` takes to play at this speed."""
        samples = self.parts[part]
        return samples[-1].time / self.speed if samples else 0.0

    def feed_until(self, now: float, put: SampleSink) -> int:
        """Put every released sample due at or before clock time ``now``; how many were put."""
        count = 0
        for part in range(len(self.parts)):
            while True:
                with self._lock:
                    released = self._release_times[part]
                    index = self._next_index[part]
                    if released is None or index >= len(self.parts[part]):
                        break
                    sample = self.parts[part][index]
                    due = released + sample.time / self.speed
                    if due > now + 1e-9:
                        break
                    self._next_index[part] = index + 1
                put(replace(sample, time=due, source=self.name))
                count += 1
        return count

    def _next_due(self) -> float | None:
        with self._lock:
            dues = [
                released + self.parts[part][self._next_index[part]].time / self.speed
                for part, released in enumerate(self._release_times)
                if released is not None and self._next_index[part] < len(self.parts[part])
            ]
        return min(dues) if dues else None

    # ------------------------------------------------- PenSource (real time)

    def start(self, put: SampleSink) -> None:
        """Play on the real clock (``time.monotonic``) from a reader thread."""
        if self._thread is not None:
            return
        self.release(0, time.monotonic())
        self._thread = threading.Thread(
            target=self._run, args=(put,), name=f"replay {self.name}", daemon=True
        )
        self._thread.start()

    def _run(self, put: SampleSink) -> None:
        while not self._stop.is_set():
            self.feed_until(time.monotonic(), put)
            due = self._next_due()
            if due is None and all(self.part_done(p) for p in range(len(self.parts))):
                return
            self._wake.clear()
            timeout = 0.05 if due is None else max(0.0, due - time.monotonic())
            self._wake.wait(min(timeout, 0.05))

    def stop(self) -> None:
        self._stop.set()
        self._wake.set()
        if self._thread is not None:
            self._thread.join(timeout=1.0)

    @property
    def alive(self) -> bool:
        return self._thread is not None and self._thread.is_alive()


class ReplayDirector:
    """Wraps ``app`` and moves it through the replay's phases (see the module docstring).

    ``clock`` is the clock the feed's release times are on: the loop's
    simulated time for a headless feed (pass None), ``time.monotonic`` for a
    feed playing from its thread.
    """

    def __init__(
        self,
        app: Application,
        feed: ReplayFeed,
        *,
        pause: float = 0.5,
        play_timeout: float = 30.0,
        clock: Callable[[], float] | None = None,
    ) -> None:
        self.app = app
        self.feed = feed
        self.pause = pause
        self.play_timeout = play_timeout
        self.clock = clock
        self.part = 0
        self.commands: list[str] = []
        self._handled = [0] * len(feed.parts)
        self._last_sample_at: float | None = None
        self._play_started: float | None = None
        self._timed_out = False
        self._now = 0.0
        self._release_at: float | None = None

    def handle_sample(self, sample: PenSample) -> None:
        if self.part < len(self._handled):
            self._handled[self.part] += 1
        self._last_sample_at = self._now
        self.app.handle_sample(sample)

    def handle_event(self, event: pygame.event.Event) -> None:
        self.app.handle_event(event)

    def command(self, name: str) -> None:
        self.app.command(name)

    def show_notice(self, notice: Notice) -> None:
        self.app.show_notice(notice)

    @property
    def kiosk_mode(self) -> bool:
        return self.app.kiosk_mode

    def update(self, now: float, dt: float) -> None:
        self._now = now
        self.app.update(now, dt)
        if self._play_started is not None:
            if now - self._play_started >= self.play_timeout:
                self._timed_out = True
            return
        if self._release_at is not None:
            # The next part starts ``pause`` simulated seconds after the phase
            # change, so a screen that takes long to build (a stall: simulated
            # time stands still) is ready before the pen moves again, as a
            # visitor would wait for it.
            if now >= self._release_at:
                self._release_at = None
                self.feed.release(self.part, self.clock() if self.clock else now + dt)
            return
        part = self.part
        handled_all = self.feed.part_done(part) and self._handled[part] >= len(
            self.feed.parts[part]
        )
        rested = self._last_sample_at is None or now - self._last_sample_at >= self.pause
        if not (handled_all and rested):
            return
        if part + 1 < len(self.feed.parts):
            self._send("motion")
            self.part += 1
            self._release_at = now + self.pause
        else:
            self._send("play")
            self.part += 1
            self._play_started = now

    def _send(self, name: str) -> None:
        log.info("replay: %s", name)
        self.commands.append(name)
        self.app.command(name)

    def render(self, surface: pygame.Surface) -> None:
        self.app.render(surface)

    @property
    def last_frame_repeated(self) -> bool:
        """The application's: True when its last render left the surface unchanged."""
        return bool(getattr(self.app, "last_frame_repeated", False))

    @property
    def timed_out(self) -> bool:
        return self._timed_out

    @property
    def finished(self) -> bool:
        return self._timed_out or (self._play_started is not None and self.app.finished)
