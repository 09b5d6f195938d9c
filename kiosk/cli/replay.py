"""``motion-doodles replay``: captured input through the kiosk's loop (``docs/contract.md``).

``replay CAT [DOODLE] [--speed X] [--headless] [--frames-out DIR]
[--stats]``, plus ``--config FILE`` and ``--species NAME`` or ``--mix
NAME:W,...`` (how the animal moves on the play screen; see ``animate``).
CAT is drawn in the character phase; with DOODLE that is drawn in the
motion phase and then the animation plays.
``--headless`` runs on a simulated clock as fast as possible, and the same
input gives byte-identical frames every time. A thin shell over
:mod:`kiosk.app.replay` and :mod:`kiosk.app.runner`.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

from kiosk.app.application import Application
from kiosk.app.factory import make_application
from kiosk.app.replay import ReplayDirector, ReplayFeed, load_parts, load_samples
from kiosk.app.runner import RunOptions, run_application
from kiosk.cli.animate import add_species
from kiosk.config import KioskConfig, load_config

_CLOCK_NOTE = {
    True: " (simulated clock: latency and frame intervals are this machine's processing time)"
}
#: Seconds the director waits after the last sample of a part before the next phase.
_PAUSE = 0.5
#: Seconds added to the estimated animation length before giving up on ``finished``.
_MARGIN = 5.0


#: The replay speeds accepted: slower than a hundredth would stretch a short visit over
#: hours (``--speed 1e-300`` never ended), faster than a hundred times leaves no frames.
SPEEDS = (0.01, 100.0)


def _speed(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    low, high = SPEEDS
    if not low <= value <= high:
        raise argparse.ArgumentTypeError(f"must be a number from {low:g} to {high:g}: {text!r}")
    return value


def _replayed_application(
    species: str, headless: bool = False
) -> Callable[[KioskConfig, tuple[int, int], float], Application]:
    def make(config: KioskConfig, surface_size: tuple[int, int], now: float) -> Application:
        # No gallery: a replay must neither add to the kiosk's gallery nor show what earlier
        # runs left there, or the same input would not give the same frames. Headless runs
        # on a simulated clock, so the live playback reads in line, not on a thread.
        return make_application(
            config,
            surface_size,
            now,
            finish_after_play=True,
            source="replay",
            use_gallery=False,
            species=species,
            live_in_thread=not headless,
        )

    return make


def register(sub: Any) -> None:
    parser = sub.add_parser("replay", help="replay captured input through the kiosk")
    parser.add_argument("cat", type=Path, metavar="CAT", help="the character drawing")
    parser.add_argument("doodle", type=Path, nargs="?", metavar="DOODLE", help="the motion doodle")
    parser.add_argument(
        "--speed", type=_speed, default=1.0, metavar="X", help="replay speed (default 1)"
    )
    parser.add_argument(
        "--headless", action="store_true", help="no screen; as fast as possible, deterministic"
    )
    parser.add_argument(
        "--frames-out", type=Path, metavar="DIR", help="save every frame as a numbered PNG"
    )
    parser.add_argument("--stats", action="store_true", help="print latency and frame figures")
    parser.add_argument("--config", type=Path, metavar="FILE", help="configuration file (TOML)")
    add_species(parser)
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from kiosk.bodyplans import choice_of

    species = choice_of(args.species, args.mix)  # exit 2 for a bad name or mix, before anything
    config = load_config(args.config, {"display.fullscreen": False})
    if args.doodle is not None:
        parts = [load_samples(args.cat), load_samples(args.doodle)]
    else:
        parts = load_parts(args.cat)  # a whole-visit session gives both phases
    feed = ReplayFeed(parts, speed=args.speed, name="replay")
    animation_length = 0.0
    if len(parts) > 1:
        animation_length = feed.part_duration(1) / config.animation.speed * config.animation.loops
    play_timeout = animation_length + _MARGIN
    headless = bool(args.headless)

    def direct(app: Application) -> Application:
        import time

        return ReplayDirector(
            app,
            feed,
            pause=_PAUSE,
            play_timeout=play_timeout,
            clock=None if headless else time.monotonic,
        )

    total = sum(feed.part_duration(i) + 2 * _PAUSE for i in range(len(parts))) + play_timeout
    options = RunOptions(
        headless=headless,
        windowed=True,
        frames_out=args.frames_out,
        exit_after=total + 10.0,
        simulated=headless,
    )
    if headless:
        feed.release(0, 0.0)
        result = run_application(
            config,
            options,
            None,
            wrap=direct,
            before_tick=lambda now, queue: feed.feed_until(now, queue.put),
            application=_replayed_application(species, headless=True),
        )
    else:
        from kiosk.app.inputs import InputPlan

        plan = InputPlan(description="replay", sources=[feed], pointer=False)
        result = run_application(
            config, options, plan, wrap=direct, application=_replayed_application(species)
        )
    if args.stats:
        print(result.stats.format())
        print(f"stopped: {result.reason}" + _CLOCK_NOTE.get(getattr(args, "headless", False), ""))
    return 0
