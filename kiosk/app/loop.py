"""The fixed-rate main loop that runs an :class:`~kiosk.app.application.Application`.

After Glenn Fiedler's "Fix Your Timestep!": real time from a clock
(``time.perf_counter`` by default, never ``Clock.tick``'s whole milliseconds)
fills an accumulator; the accumulator is spent in fixed ticks of
``1 / tick_rate`` seconds (default 120 Hz). Each tick drains the input queue
into :meth:`Application.handle_sample` and calls :meth:`Application.update`
once with the simulated time and the fixed dt, so the application's
behaviour never depends on the frame rate. Frames show the latest state at
the display rate: paced by vsync when the display has it, otherwise by
``frame_rate``. After a stall at most ``max_catch_up_ticks`` ticks run; the
rest of the backlog is dropped (and counted) instead of spiralling.

One iteration goes through named phases, as in AnimatedDrawings' loop
template: :meth:`FixedRateLoop.prepare` (once), then
``start_iteration`` -> ``handle_input`` -> ``tick`` -> ``render`` ->
``finish_iteration`` until a stop, then ``cleanup``.

Input: device reader threads put :class:`~drivers.sample.PenSample` into a
:class:`~drivers.queue.SampleQueue`; pygame mouse and finger events are
turned into samples by :class:`~drivers.mouse.PointerInput` and put into the
same queue; every other pygame event goes to
:meth:`Application.handle_event`.

Headless replay passes a :class:`SimulatedClock`: time then advances only
when the loop waits, so the run is as fast as the machine allows and every
tick and frame happens at the same simulated instant on every run (frames
byte-identical).

The loop stops on ``exit_after`` seconds of loop time, a request
(:meth:`FixedRateLoop.request_stop`, also what SIGTERM and SIGINT do under
:func:`stop_on_signals`), a window close, or ``app.finished``.

This module does not know what the application draws, and must not open
devices (that is :mod:`kiosk.app.inputs`).
"""

from __future__ import annotations

import contextlib
import logging
import math
import shutil
import signal
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from types import FrameType

import pygame

from drivers.mouse import POINTER_EVENT_TYPES, PointerInput, SurfaceMapping
from drivers.queue import SampleQueue
from drivers.sample import PenSample
from kiosk.app.application import Application
from kiosk.app.stats import LoopStats
from kiosk.errors import UnusableInput

__all__ = [
    "Display",
    "FixedRateLoop",
    "FrameWriter",
    "LoopHooks",
    "LoopResult",
    "SimulatedClock",
    "WindowDisplay",
    "WindowPlan",
    "plan_window",
    "stop_on_signals",
]

log = logging.getLogger(__name__)

#: Tolerance when comparing accumulated time with dt: sums of float seconds
#: are never exact, and a tick must not slip to the next iteration for 1e-15 s.
_TIME_EPSILON = 1e-9


class SimulatedClock:
    """A clock that moves only when told to: ``clock()`` reads it, ``sleep(s)`` advances it.

    Kept in whole nanoseconds so that the same sequence of sleeps gives the
    same readings bit for bit on every run; every sleep advances at least 1 ns.
    """

    def __init__(self, start: float = 0.0) -> None:
        self._nanoseconds = round(start * 1e9)

    def __call__(self) -> float:
        return self._nanoseconds / 1e9

    def sleep(self, seconds: float) -> None:
        self._nanoseconds += max(1, round(seconds * 1e9))


@dataclass
class LoopHooks:
    """Calls the loop makes to the outside world, all optional.

    ``on_first_frame()`` after the first frame was presented (systemd
    ``READY=1``); ``on_iteration(now)`` at the end of every iteration with the
    loop clock (systemd ``WATCHDOG=1``); ``before_tick(now)`` before each tick
    drains the queue, with that tick's simulated time (a replay feeding
    samples on the simulated clock).
    """

    on_first_frame: Callable[[], None] | None = None
    on_iteration: Callable[[float], None] | None = None
    before_tick: Callable[[float], object] | None = None


@dataclass(frozen=True)
class LoopResult:
    """Why and when the loop stopped."""

    reason: str
    ticks: int
    frames: int
    simulated_time: float
    stats: LoopStats


class Display:
    """Where frames go. This base class is off-screen: a surface and nothing to present.

    ``surface`` is the logical drawing surface the application renders onto
    (the configured size, whatever the window is); ``vsync`` says whether
    :meth:`present` waits for the display (then the loop does not pace frames).
    """

    vsync: bool = False
    #: The window size mouse and finger events arrive in when they must be mapped onto
    #: the surface (:class:`~drivers.mouse.SurfaceMapping`); None when they arrive in
    #: surface coordinates already (no window, a window of the surface's size, SDL scaling).
    pointer_window: tuple[int, int] | None = None

    def __init__(self, surface: pygame.Surface) -> None:
        self.surface = surface

    @property
    def size(self) -> tuple[int, int]:
        return self.surface.get_size()

    def present(self) -> None:
        """Show :attr:`surface` (after the application rendered onto it)."""

    def handle_event(self, event: pygame.event.Event) -> bool:
        """React to a window event; True if the frame must be redrawn."""
        return False

    def close(self) -> None:
        """Release the window. Idempotent."""


#: Share of the desktop a window may take (the rest is for its title bar and the panels).
WINDOW_SHARE = 0.9
#: The bars beside a surface shown letterboxed.
LETTERBOX = (0, 0, 0)


@dataclass(frozen=True)
class WindowPlan:
    """How the drawing surface is shown on a desktop of a given size.

    ``size`` is the window's size (the desktop's when fullscreen);
    ``sdl_scaled`` says SDL's ``SCALED`` mode shows it (the surface fits, SDL
    scales up by whole numbers on the GPU and maps the mouse); otherwise the
    loop renders to an off-screen surface and :class:`WindowDisplay` scales
    it down into the window, letterboxed, and maps the mouse back itself.
    """

    size: tuple[int, int]
    fullscreen: bool
    sdl_scaled: bool


def plan_window(
    surface_size: tuple[int, int], desktop_size: tuple[int, int] | None, fullscreen: bool
) -> WindowPlan:
    """The window for ``surface_size`` on ``desktop_size`` (None: unknown, take the surface's).

    Fullscreen: SDL's scaling when the surface fits the desktop, else the
    desktop's size scaled down into. Windowed: the surface's size when it fits
    in :data:`WINDOW_SHARE` of the desktop, else the largest window of the
    surface's shape that does.
    """
    width, height = surface_size
    if desktop_size is None or min(desktop_size) <= 0:
        return WindowPlan(surface_size, fullscreen, True)
    desktop_width, desktop_height = desktop_size
    if fullscreen:
        fits = width <= desktop_width and height <= desktop_height
        return WindowPlan(surface_size if fits else desktop_size, True, fits)
    room_width, room_height = desktop_width * WINDOW_SHARE, desktop_height * WINDOW_SHARE
    if width <= room_width and height <= room_height:
        return WindowPlan(surface_size, False, True)
    scale = min(room_width / width, room_height / height)
    size = (max(1, math.floor(width * scale)), max(1, math.floor(height * scale)))
    return WindowPlan(size, False, False)


def desktop_size() -> tuple[int, int] | None:
    """The first desktop's size in pixels, when the video driver knows it."""
    try:
        sizes = pygame.display.get_desktop_sizes()
    except pygame.error:
        return None
    return (int(sizes[0][0]), int(sizes[0][1])) if sizes else None


class WindowDisplay(Display):
    """A pygame window showing the logical surface, always all of it.

    When the surface fits the desktop, the window uses pygame's ``SCALED``
    mode: SDL scales the surface to the window (aspect kept, letterboxed) on
    the GPU, maps mouse and finger coordinates back onto the surface, and
    paces ``flip`` by vsync. On a desktop smaller than the surface (a
    1920x1080 surface on a 1280x720 laptop) ``SCALED`` would only keep it at
    whole multiples and run off the screen, so the application renders to an
    off-screen surface of the configured size and :meth:`present` scales it
    down into the window (see :func:`plan_window`), letterboxed; mouse and
    finger events are mapped back through :attr:`mapping`
    (:attr:`pointer_window`). ``headless`` (SDL's dummy driver) opens a plain
    window of exactly the surface size and no vsync. ``desktop`` overrides the
    desktop size found. Call ``pygame.init()`` first.
    """

    def __init__(
        self,
        surface_size: tuple[int, int],
        *,
        fullscreen: bool = False,
        headless: bool = False,
        title: str = "Motion Doodles",
        desktop: tuple[int, int] | None = None,
    ) -> None:
        pygame.display.set_caption(title)
        self.mapping: SurfaceMapping | None = None
        self._window: pygame.Surface | None = None
        self._scaled: pygame.Surface | None = None
        if headless:
            self.plan = WindowPlan(surface_size, False, True)
            window = pygame.display.set_mode(surface_size)
            self.vsync = False
            super().__init__(window)
        else:
            self.plan = plan_window(surface_size, desktop or desktop_size(), fullscreen)
            flags = pygame.FULLSCREEN if fullscreen else pygame.RESIZABLE
            if self.plan.sdl_scaled:
                flags |= pygame.SCALED
            window = self._open_window(self.plan.size, flags)
            if self.plan.sdl_scaled:
                super().__init__(window)
            else:
                log.info(
                    "the %dx%d surface is shown scaled into a %dx%d window",
                    *surface_size,
                    *window.get_size(),
                )
                self._window = window
                super().__init__(pygame.Surface(surface_size).convert())
                self._fit(window)
        self._open = True

    def _open_window(self, size: tuple[int, int], flags: int) -> pygame.Surface:
        try:
            window = pygame.display.set_mode(size, flags, vsync=1)
            self.vsync = bool(pygame.display.is_vsync())
        except pygame.error as error:
            log.info("no vsync (%s); frames are paced by the loop", error)
            window = pygame.display.set_mode(size, flags)
            self.vsync = False
        return window

    def _fit(self, window: pygame.Surface) -> None:
        """Map the surface into ``window`` as it is now (opened, resized)."""
        self._window = window
        self.mapping = SurfaceMapping.fit(self.surface.get_size(), window.get_size())
        self.pointer_window = window.get_size()
        self._scaled = None
        window.fill(LETTERBOX)

    def present(self) -> None:
        window, mapping = self._window, self.mapping
        if window is not None and mapping is not None:
            rect = mapping.rect
            if rect.size == self.surface.get_size():
                window.blit(self.surface, rect.topleft)
            else:
                if self._scaled is None or self._scaled.get_size() != rect.size:
                    self._scaled = pygame.Surface(rect.size, 0, self.surface)
                pygame.transform.smoothscale(self.surface, rect.size, self._scaled)
                window.blit(self._scaled, rect.topleft)
        pygame.display.flip()

    def handle_event(self, event: pygame.event.Event) -> bool:
        changed = event.type in (
            pygame.VIDEOEXPOSE,
            pygame.VIDEORESIZE,
            pygame.WINDOWSIZECHANGED,
            pygame.WINDOWEXPOSED,
        )
        if changed and self._window is not None:
            window = pygame.display.get_surface()
            if window is not None:
                self._fit(window)
        return changed

    def close(self) -> None:
        if self._open:
            self._open = False
            pygame.display.quit()


class FrameWriter:
    """Saves each presented frame as ``frame_000001.png``, ``frame_000002.png``... in ``directory``.

    Encoding a 1920x1080 PNG costs tens of milliseconds, so the pixels are
    copied out at once and encoded by worker threads (zlib releases the GIL);
    at most a few frames wait, so memory stays bounded. A frame identical to
    the one before it (a screen waiting for the pen) is not encoded again: its
    file is copied from the previous one when the writer closes. The bytes
    depend only on the pixels, so identical frames give identical files.
    """

    def __init__(self, directory: Path, *, workers: int = 2, compress_level: int = 1) -> None:
        try:
            directory.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise UnusableInput(f"--frames-out {directory}: {error.strerror}") from error
        self.directory = directory
        self.count = 0
        self.encoded = 0
        self._compress_level = compress_level
        self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="frames-out")
        self._pending: list[Future[None]] = []
        self._limit = workers * 2
        self._previous: tuple[bytes, tuple[int, int], Path] | None = None
        self._copies: list[tuple[Path, Path]] = []

    def write(self, surface: pygame.Surface, *, repeated: bool = False) -> Path:
        """Save ``surface`` as the next frame; ``repeated``: it is unchanged since the last one."""
        self.count += 1
        path = self.directory / f"frame_{self.count:06d}.png"
        size = surface.get_size()
        previous = self._previous
        if repeated and previous is not None and previous[1] == size:
            # The application left the surface as it was: no need to read its pixels.
            self._copies.append((previous[2], path))
            return path
        pixels = pygame.image.tobytes(surface, "RGB")
        if previous is not None and previous[1] == size and previous[0] == pixels:
            self._copies.append((previous[2], path))
            return path
        self._previous = (pixels, size, path)
        self.encoded += 1
        self._pending.append(self._pool.submit(self._encode, path, size, pixels))
        while len(self._pending) > self._limit:
            self._pending.pop(0).result()
        return path

    def _encode(self, path: Path, size: tuple[int, int], pixels: bytes) -> None:
        from PIL import Image

        Image.frombytes("RGB", size, pixels).save(path, compress_level=self._compress_level)

    def close(self) -> None:
        """Wait for every frame to be written (re-raises a write error). Idempotent."""
        try:
            for future in self._pending:
                future.result()
            for source, destination in self._copies:
                shutil.copyfile(source, destination)
        finally:
            self._pending.clear()
            self._copies.clear()
            self._pool.shutdown(wait=True)


class FixedRateLoop:
    """Runs ``app`` on fixed ticks with input from ``queue``, showing frames on ``display``.

    ``frame_rate`` paces frames when the display has no vsync (None: a frame
    after every iteration that ticked). ``clock``/``sleep`` are injectable; pass
    a :class:`SimulatedClock` and its ``sleep`` for deterministic headless runs.
    ``pointer`` turns mouse and finger events into samples while
    ``pointer_enabled()`` is true (off while a tablet is in use, whose driver
    also moves the system cursor), into ``pointer_sink`` (the queue by
    default; the hot-plug watcher while the mouse is its fallback).
    ``quit_stops`` False leaves a ``pygame.QUIT`` to the application alone
    (kiosk mode). ``pump_events`` False skips pygame's event queue entirely (tests without
    a display). ``start_time`` is the simulated
    time of the first tick.
    """

    def __init__(
        self,
        app: Application,
        queue: SampleQueue,
        display: Display,
        *,
        tick_rate: float = 120.0,
        max_catch_up_ticks: int = 8,
        frame_rate: float | None = 60.0,
        clock: Callable[[], float] = time.perf_counter,
        sleep: Callable[[float], None] = time.sleep,
        pointer: PointerInput | None = None,
        pointer_enabled: Callable[[], bool] = lambda: True,
        pointer_sink: Callable[[PenSample], None] | None = None,
        hooks: LoopHooks | None = None,
        frames_out: FrameWriter | None = None,
        stats: LoopStats | None = None,
        stats_clock: Callable[[], float] = time.perf_counter,
        pump_events: bool = True,
        start_time: float = 0.0,
        quit_stops: bool = True,
    ) -> None:
        if tick_rate <= 0:
            raise ValueError(f"tick_rate must be positive, not {tick_rate}")
        if max_catch_up_ticks < 1:
            raise ValueError(f"max_catch_up_ticks must be at least 1, not {max_catch_up_ticks}")
        self.app = app
        self.queue = queue
        self.display = display
        self.tick_rate = tick_rate
        self.dt = 1.0 / tick_rate
        self.max_catch_up_ticks = max_catch_up_ticks
        self.frame_period = None if (display.vsync or not frame_rate) else 1.0 / frame_rate
        self.clock = clock
        self.sleep = sleep
        self.pointer = pointer
        self.pointer_enabled = pointer_enabled
        self.pointer_sink = pointer_sink or queue.put
        self.hooks = hooks or LoopHooks()
        self.frames_out = frames_out
        self.stats = stats or LoopStats()
        self.stats_clock = stats_clock
        self.pump_events = pump_events
        self.start_time = start_time
        self.quit_stops = quit_stops

        self.tick_count = 0
        self.frame_count = 0
        self.iteration_count = 0
        self._stop_reason: str | None = None
        self._accumulator = 0.0
        self._previous = 0.0
        self._started = 0.0
        self._next_frame_at = 0.0
        self._ticks_since_frame = 0
        self._force_frame = True
        self._pending_arrivals: list[float] = []
        self._queue_dropped_at_start = 0

    # ----------------------------------------------------------------- control

    @property
    def simulated_time(self) -> float:
        """The simulated time of the next tick (``start_time + ticks * dt``)."""
        return self.start_time + self.tick_count * self.dt

    def request_stop(self, reason: str = "requested") -> None:
        """Stop after the current iteration. Safe from signal handlers and other threads."""
        if self._stop_reason is None:
            self._stop_reason = reason

    @property
    def stopping(self) -> bool:
        return self._stop_reason is not None

    def run(self, exit_after: float | None = None) -> LoopResult:
        """Loop until a stop; ``exit_after`` seconds of loop time stops it cleanly."""
        self.prepare()
        try:
            while not self.stopping:
                self.start_iteration()
                self.handle_input()
                ticked = self.tick()
                self.render(ticked)
                self.finish_iteration(exit_after)
        finally:
            self.cleanup()
        return LoopResult(
            reason=self._stop_reason or "requested",
            ticks=self.tick_count,
            frames=self.frame_count,
            simulated_time=self.simulated_time,
            stats=self.stats,
        )

    # ------------------------------------------------------------------ phases

    def prepare(self) -> None:
        """Once before the first iteration: start the clock, empty the accumulator."""
        self._started = self._previous = self.clock()
        self._next_frame_at = self._started
        self._accumulator = 0.0
        self._queue_dropped_at_start = self.queue.dropped

    def start_iteration(self) -> None:
        """Add the real time since the last iteration to the accumulator."""
        now = self.clock()
        self._accumulator += max(0.0, now - self._previous)
        self._previous = now
        self.iteration_count += 1

    def handle_input(self) -> None:
        """pygame events: pointer events become samples in the queue, the rest go to the app."""
        if not self.pump_events:
            return
        for event in pygame.event.get():
            if event.type in POINTER_EVENT_TYPES:
                if self.pointer is not None and self.pointer_enabled():
                    sample = self.pointer.convert(event)
                    if sample is not None:
                        self.pointer_sink(sample)
                continue
            # In kiosk mode a window-manager close (Alt+F4) must not end the visit:
            # the application decides (hidden gesture and PIN); signals still stop.
            if event.type == pygame.QUIT and self.quit_stops:
                self.request_stop("window closed")
            if self.display.handle_event(event):
                self._force_frame = True
                window = self.display.pointer_window
                if self.pointer is not None and window is not None:
                    self.pointer.set_window_size(window)
            self.app.handle_event(event)

    def tick(self) -> int:
        """Run the fixed ticks the accumulator holds (at most ``max_catch_up_ticks``)."""
        ran = 0
        while self._accumulator + _TIME_EPSILON >= self.dt:
            if ran == self.max_catch_up_ticks:
                self._drop_backlog()
                break
            now = self.simulated_time
            if self.hooks.before_tick is not None:
                self.hooks.before_tick(now)
            cpu_start = time.thread_time()
            samples = self.queue.drain()
            for sample in samples:
                self.app.handle_sample(sample)
            self.app.update(now, self.dt)
            self.stats.record_tick(time.thread_time() - cpu_start)
            self._pending_arrivals.extend(sample.arrival for sample in samples)
            self.tick_count += 1
            self._accumulator -= self.dt
            ran += 1
        self._ticks_since_frame += ran
        return ran

    def _drop_backlog(self) -> None:
        """A stall left more time than the catch-up cap: keep only the fraction of a tick."""
        whole_ticks = math.floor((self._accumulator + _TIME_EPSILON) / self.dt)
        dropped = whole_ticks * self.dt
        self._accumulator = max(0.0, self._accumulator - dropped)
        self.stats.record_dropped(whole_ticks, dropped)
        log.debug("loop stalled: dropped %d ticks (%.1f ms)", whole_ticks, dropped * 1e3)

    def render(self, ticked: int) -> bool:
        """Draw and present a frame if one is due and something changed; True if presented."""
        if self._ticks_since_frame == 0 and not self._force_frame:
            return False
        now = self.clock()
        if self.frame_period is not None:
            if now + _TIME_EPSILON < self._next_frame_at:
                return False
            self._next_frame_at += self.frame_period
            if self._next_frame_at <= now:
                # Behind by more than a frame: pace from now rather than bursting frames.
                self._next_frame_at = now + self.frame_period
        cpu_start = time.thread_time()
        self.app.render(self.display.surface)
        self.display.present()
        presented_at = self.stats_clock()
        self.stats.record_frame(
            presented_at, time.thread_time() - cpu_start, self._pending_arrivals
        )
        self._pending_arrivals.clear()
        self._ticks_since_frame = 0
        self._force_frame = False
        self.frame_count += 1
        if self.frames_out is not None:
            repeated = bool(getattr(self.app, "last_frame_repeated", False))
            self.frames_out.write(self.display.surface, repeated=repeated)
        if self.frame_count == 1 and self.hooks.on_first_frame is not None:
            self.hooks.on_first_frame()
        return True

    def finish_iteration(self, exit_after: float | None) -> None:
        """Hooks, stop conditions, then wait for the next tick or frame."""
        now = self.clock()
        if self.hooks.on_iteration is not None:
            self.hooks.on_iteration(now)
        if self.app.finished:
            self.request_stop("application finished")
        if exit_after is not None and now - self._started + _TIME_EPSILON >= exit_after:
            self.request_stop("exit-after")
        if self.stopping:
            return
        wake_at = self._previous + (self.dt - self._accumulator)
        if self.frame_period is not None and self._ticks_since_frame:
            wake_at = min(wake_at, self._next_frame_at)
        if exit_after is not None:
            wake_at = min(wake_at, self._started + exit_after)
        delay = wake_at - self.clock()
        if delay > 0:
            self.sleep(delay)
        elif isinstance(self.clock, SimulatedClock):
            self.sleep(0.0)  # the simulated clock must move or the loop would spin

    def cleanup(self) -> None:
        """After the last iteration: record totals, flush saved frames."""
        self.stats.elapsed = self.clock() - self._started
        self.stats.samples_dropped = self.queue.dropped - self._queue_dropped_at_start
        if self.frames_out is not None:
            self.frames_out.close()


@contextlib.contextmanager
def stop_on_signals(loop: FixedRateLoop) -> Iterator[None]:
    """While inside, SIGTERM and SIGINT ask ``loop`` to stop instead of killing the process.

    Only the main thread may set signal handlers; elsewhere this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: FrameType | None) -> None:
        loop.request_stop(signal.Signals(signum).name)

    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGTERM, signal.SIGINT)}
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
