"""``motion-doodles run``: the kiosk. See ``docs/contract.md``.

``run [--config FILE] [--input SOURCE] [--windowed] [--headless]
[--frames-out DIR] [--exit-after SECONDS]``, plus ``--stats`` (print the
loop's latency and frame figures when it stops). A thin shell over
:mod:`kiosk.app.runner`.
"""

from __future__ import annotations

import argparse
import logging
import os
from pathlib import Path
from typing import Any

from kiosk.errors import UnusableInput
from kiosk.logs import configure_logging


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds: {text!r}")
    return value


def register(sub: Any) -> None:
    parser = sub.add_parser("run", help="run the kiosk (mouse input when no tablet is present)")
    parser.add_argument("--config", type=Path, metavar="FILE", help="configuration file (TOML)")
    parser.add_argument(
        "--input",
        metavar="SOURCE",
        help="auto (default), mouse, hid, evdev:PATH, serial:PORT or replay:FILE",
    )
    parser.add_argument("--windowed", action="store_true", help="a window instead of fullscreen")
    parser.add_argument(
        "--headless", action="store_true", help="no screen (SDL's dummy video driver)"
    )
    parser.add_argument(
        "--frames-out", type=Path, metavar="DIR", help="save every frame as a numbered PNG"
    )
    parser.add_argument(
        "--exit-after", type=_seconds, metavar="SECONDS", help="stop cleanly after this long"
    )
    parser.add_argument("--stats", action="store_true", help="print latency and frame figures")
    parser.set_defaults(handler=run)


def journal_logging() -> bool:
    """Under systemd with stderr on the journal: one structured line per record; whether so."""
    if not os.environ.get("JOURNAL_STREAM"):
        return False
    configure_logging(logging.getLogger().level or logging.INFO)
    return True


def run(args: argparse.Namespace) -> int:
    # Imported here: the kiosk (pygame, the whole core) is not needed by the other commands.
    from kiosk.app.inputs import open_input, parse_source
    from kiosk.app.runner import RunOptions, run_application
    from kiosk.config import load_config
    from kiosk.service import Notifier

    journal_logging()
    overrides: dict[str, Any] = {}
    if args.windowed:
        overrides["display.fullscreen"] = False
    if args.input is not None:
        parse_source(args.input)  # a bad --input is exit 2 before anything opens
        overrides["input.source"] = args.input
    config = load_config(args.config, overrides)
    surface_size = (config.display.width, config.display.height)
    source = args.input or config.input.source
    options = RunOptions(
        headless=args.headless,
        windowed=args.windowed,
        frames_out=args.frames_out,
        exit_after=args.exit_after,
    )
    if args.frames_out is not None and args.frames_out.exists() and not args.frames_out.is_dir():
        raise UnusableInput(f"--frames-out {args.frames_out}: not a directory")
    plan = open_input(source, config, surface_size)
    result = run_application(config, options, plan, notifier=Notifier.from_environment())
    if args.stats:
        print(result.stats.format())
        print(f"stopped: {result.reason}")
    return 0
