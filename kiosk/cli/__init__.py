"""The ``motion-doodles`` command: a thin argparse shell over the library.

Each sub-command lives in its own module here with ``register(subparsers)``,
which adds its parser and sets ``handler`` to a function ``(args) -> int``.
This module only dispatches and turns errors into the exit codes of
``docs/contract.md``: 2 for unusable input (one line on stderr), 3 for a
drawing that cannot be interpreted (one sentence; with ``--json`` also
``{"error", "code"}`` on stdout). Running out of memory or stack on a hostile
input is exit 2 too (the readers bound what a file may ask for; this is the
net under them). No traceback ever reaches the shell: anything unexpected is
one line and exit code 1.
"""

from __future__ import annotations

import argparse
import atexit
import gc
import importlib
import json
import logging
import sys
from collections.abc import Sequence
from typing import NoReturn

from kiosk import __version__
from kiosk.errors import NotInterpretable, UnusableInput

__all__ = ["main"]

#: Sub-command modules, in the order ``--help`` lists them.
COMMANDS: tuple[str, ...] = (
    "recognize",
    "interpret",
    "animate",
    "render",
    "convert",
    "run",
    "replay",
    "devices",
    "tablets",
    "record",
)


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage problem as one line and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: {message}\n")


def _named_command(argv: Sequence[str]) -> str | None:
    """The sub-command ``argv`` names (its first word that is not an option), if known."""
    words = iter(argv)
    for word in words:
        if word == "--log-level":
            next(words, None)
        elif not word.startswith("-"):
            return word if word in COMMANDS else None
    return None


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The whole command line; with ``argv`` naming a command, only that command's module.

    Importing just the command that runs keeps ``recognize`` from paying for
    ``run`` (pygame) or ``render`` (Pillow); ``--help`` and mistakes load all.
    """
    named = _named_command(argv) if argv is not None else None
    parser = _Parser(
        prog="motion-doodles",
        description="Draw a quadruped in twelve strokes, doodle its motion, watch it move.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument(
        "--log-level",
        default="WARNING",
        choices=["DEBUG", "INFO", "WARNING", "ERROR"],
        help="how much to log on stderr (default WARNING)",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS if named is None else (named,):
        importlib.import_module(f"kiosk.cli.{name}").register(sub)
    return parser


_EXIT_COLLECTION_SKIPPED = False


def skip_collection_at_exit() -> None:
    """Let the interpreter skip its last full garbage collection when the command ends.

    At exit CPython walks every object still alive (some 45,000 after one
    drawing's command: the modules and numpy's and scipy's tables) for cycles
    whose memory the operating system takes back a moment later, which costs a
    one-drawing command nearly a tenth of its time. Freezing the heap once the
    command is done (:func:`gc.freeze`, from ``atexit``) leaves the collector
    nothing to walk; the output is flushed all the same. Registered once.
    """
    global _EXIT_COLLECTION_SKIPPED
    if not _EXIT_COLLECTION_SKIPPED:
        atexit.register(gc.freeze)
        _EXIT_COLLECTION_SKIPPED = True


def main(argv: Sequence[str] | None = None) -> int:
    skip_collection_at_exit()
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        parser = build_parser(argv)
    except ImportError as error:  # a broken install: one line, not a traceback
        missing = error.name or str(error)
        print(
            f"motion-doodles: cannot load {missing} ({error}); reinstall the package "
            "with its dependencies (see the README)",
            file=sys.stderr,
        )
        return 1
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=getattr(logging, args.log_level),
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
        stream=sys.stderr,
    )
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(handler(args) or 0)
    except NotInterpretable as error:
        if getattr(args, "json", False):
            print(json.dumps({"error": error.message, "code": error.code}))
        print(error.message, file=sys.stderr)
        return 3
    except UnusableInput as error:
        print(f"motion-doodles {args.command}: {error.message}", file=sys.stderr)
        return 2
    except MemoryError:
        # Readers bound what a file can ask for; this is the net under anything they miss.
        print(f"motion-doodles {args.command}: the input is too large to handle", file=sys.stderr)
        return 2
    except RecursionError:
        print(f"motion-doodles {args.command}: the input is nested too deeply", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
    except Exception as error:  # the last line of defence: never a traceback
        logging.getLogger("kiosk.cli").debug("unexpected error", exc_info=True)
        print(
            f"motion-doodles {args.command}: internal error: {type(error).__name__}: {error}",
            file=sys.stderr,
        )
        return 1
