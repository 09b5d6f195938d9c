"""Putting the kiosk together for ``run`` and ``replay``: pygame, display, queue, loop.

:func:`start_pygame` (headless means SDL's dummy driver, set before pygame
starts) and :func:`run_application`, which opens the display, builds the
application through :func:`kiosk.app.factory.make_application`, starts the
input and runs the :class:`~kiosk.app.loop.FixedRateLoop` until it stops.
The configuration comes from :func:`kiosk.config.load_config` and the
service manager's notifier is :class:`kiosk.service.Notifier`; there is no
second loader or notifier here.

The command-line modules stay thin shells over this.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pygame

from drivers.mouse import PointerInput
from drivers.queue import SampleQueue
from kiosk.app.application import Application
from kiosk.app.factory import make_application
from kiosk.app.inputs import InputPlan
from kiosk.app.loop import (
    FixedRateLoop,
    FrameWriter,
    LoopHooks,
    LoopResult,
    SimulatedClock,
    WindowDisplay,
    stop_on_signals,
)
from kiosk.config import KioskConfig
from kiosk.errors import UnusableInput
from kiosk.service import Notifier

__all__ = ["RunOptions", "run_application", "start_pygame"]

log = logging.getLogger(__name__)


def start_pygame(headless: bool) -> None:
    """Start pygame's display and fonts; ``headless`` selects SDL's dummy driver first."""
    if headless:
        os.environ["SDL_VIDEODRIVER"] = "dummy"
        os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
    try:
        pygame.display.init()
        pygame.font.init()
    except pygame.error as error:
        hint = "" if headless else " (try --headless or --windowed)"
        raise UnusableInput(f"cannot open the display: {error}{hint}") from error


@dataclass
class RunOptions:
    """How to run: the display, the clock, frames saved, when to stop."""

    headless: bool = False
    windowed: bool = False
    frames_out: Path | None = None
    exit_after: float | None = None
    #: Headless replay: a simulated clock, as fast as possible and deterministic.
    simulated: bool = False
    stats: bool = False


def run_application(
    config: KioskConfig,
    options: RunOptions,
    plan: InputPlan | None,
    *,
    wrap: Callable[[Application], Application] | None = None,
    before_tick: Callable[[float, SampleQueue], object] | None = None,
    notifier: Notifier | None = None,
    application: Callable[[KioskConfig, tuple[int, int], float], Application] | None = None,
) -> LoopResult:
    """Run the kiosk loop until it stops; the :class:`~kiosk.app.loop.LoopResult`.

    ``plan`` is the pen input (None: none at all, as in replay); ``wrap``
    wraps the application (the replay director); ``before_tick(now, queue)``
    runs before each tick (a replay feeding the simulated clock).
    """
    surface_size = (config.display.width, config.display.height)
    start_pygame(options.headless)
    display = WindowDisplay(
        surface_size,
        fullscreen=config.display.fullscreen and not options.windowed,
        headless=options.headless,
    )
    queue = SampleQueue(config.loop.queue_size)
    start_time = 0.0
    if application is not None:
        app: Application = application(config, surface_size, start_time)
    else:
        app = make_application(
            config,
            surface_size,
            start_time,
            notifier=notifier,
            background_reading=not options.simulated,
            background_previews=not options.simulated,
        )
    if wrap is not None:
        app = wrap(app)

    if options.simulated:
        simulated = SimulatedClock()
        clock: Callable[[], float] = simulated
        sleep: Callable[[float], None] = simulated.sleep
    else:
        clock, sleep = time.perf_counter, time.sleep
    frame_rate = config.loop.frame_rate_cap or (
        config.animation.fps if options.headless else _refresh_rate()
    )

    hooks = LoopHooks()
    if notifier is not None:
        watched = notifier
        hooks.on_first_frame = watched.ready

        def ping_watchdog(_now: float) -> None:
            # The watchdog wants a real clock even when the loop runs on a simulated one.
            watched.watchdog(time.monotonic())

        hooks.on_iteration = ping_watchdog
    if before_tick is not None:
        hooks.before_tick = lambda now: before_tick(now, queue)

    pointer = None
    pointer_enabled = _never
    pointer_sink = None
    if plan is not None and plan.pointer:
        pointer = PointerInput(surface_size, display.pointer_window)
        pointer_enabled = plan.pointer_enabled
        pointer_sink = plan.pointer_sink

    frames_out = FrameWriter(options.frames_out) if options.frames_out is not None else None
    loop = FixedRateLoop(
        app,
        queue,
        display,
        tick_rate=config.loop.tick_rate,
        max_catch_up_ticks=config.loop.max_catch_up_ticks,
        frame_rate=frame_rate,
        clock=clock,
        sleep=sleep,
        pointer=pointer,
        pointer_enabled=pointer_enabled,
        pointer_sink=pointer_sink,
        hooks=hooks,
        frames_out=frames_out,
        start_time=start_time,
        quit_stops=not app.kiosk_mode,
    )
    if plan is not None:
        # Hot-plug notices come from reader threads; the loop's thread shows them.
        previous = hooks.on_iteration

        def on_iteration(now: float) -> None:
            for notice in plan.drain_notices():
                app.show_notice(notice)
            if previous is not None:
                previous(now)

        hooks.on_iteration = on_iteration
    if plan is not None:
        log.info("input: %s", plan.description)
        plan.start(queue)
    try:
        with stop_on_signals(loop):
            result = loop.run(exit_after=options.exit_after)
    finally:
        if plan is not None:
            plan.stop()
        display.close()
    log.info("loop stopped: %s", result.reason)
    return result


def _never() -> bool:
    return False


def _refresh_rate() -> float:
    try:
        rate = float(pygame.display.get_current_refresh_rate())
    except (pygame.error, AttributeError):
        rate = 0.0
    return rate if rate > 0 else 60.0
