"""``motion-doodles animate CAT DOODLE [--fps 60] [--speed 1.0] [--json]``: the animation's poses.

Reads both drawings (any format the contract (``docs/contract.md``) lists), recognises the cat,
interprets the doodle and animates it. With ``--json`` prints the contract's
object (``fps``, ``duration``, ``ground_y``, ``bones`` and every frame's
``t``, ``segment``, 26 ``joints`` and four ``contacts``); otherwise one line
per segment and a summary. ``--config FILE`` lays that file's ``[doodle]``
table over the defaults. The animal moves as the species the drawing looks
like (:mod:`kiosk.bodyplans`), or as ``--species NAME`` (a species or a form:
``cat``, ``kitten``, ``dog``, ``dachshund``, ``horse``), or as a blend,
``--mix cat:0.3,horse:0.7``; the JSON then adds ``species`` (the name, or
the mix's weights) and ``metres_per_pixel``. Several doodles, a folder of
them, or a folder of visit recordings animate each one on all cores
(:mod:`kiosk.cli.batch`), with ``--json`` one object per line in input
order. Exit codes as the contract says.
"""

from __future__ import annotations

import argparse
import gc
import math
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import msgspec
import numpy as np

from kiosk.animation.body import BodyPlan
from kiosk.animation.model import Animation
from kiosk.errors import UnusableInput
from kiosk.sketch.model import Character

# pygame prints a banner on stdout when first imported, which would corrupt ``--json``;
# this module is imported before any command that imports pygame.
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")


def positive(text: str) -> float:
    """argparse type: a finite number above zero."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be above zero: {text!r}")
    return value


#: ``--fps`` and ``--speed`` accepted: the configuration's ``animation.fps`` and
#: ``animation.speed`` ranges. Outside them the frames are too many to hold
#: (``--speed 1e-300`` or ``--fps 1e300`` asked for more than memory) or none.
FPS_RANGE = (1.0, 240.0)
SPEED_RANGE = (0.1, 10.0)


def within(low: float, high: float) -> Callable[[str], float]:
    """argparse type: a number from ``low`` to ``high``."""

    def parse(text: str) -> float:
        value = positive(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be from {low:g} to {high:g}: {text!r}")
        return value

    return parse


def add_inputs(parser: argparse.ArgumentParser, fps: float) -> None:
    """The arguments ``animate`` and ``render`` share."""
    parser.add_argument("cat", metavar="CAT", help="the character drawing")
    parser.add_argument(
        "doodles",
        metavar="DOODLE",
        nargs="*",
        help="the motion doodle (several, or a folder, for a batch; none: CAT is a visit "
        "recording or a folder of them)",
    )
    parser.add_argument(
        "--fps",
        type=within(*FPS_RANGE),
        default=fps,
        help=f"frames per second, {FPS_RANGE[0]:g} to {FPS_RANGE[1]:g} (default {fps:g})",
    )
    parser.add_argument(
        "--speed",
        type=within(*SPEED_RANGE),
        default=1.0,
        help=f"playback speed, {SPEED_RANGE[0]:g} to {SPEED_RANGE[1]:g} (default 1.0)",
    )
    parser.add_argument(
        "--config", metavar="FILE", help="a TOML configuration whose [doodle] table is used"
    )
    add_species(parser)


def add_species(parser: argparse.ArgumentParser) -> None:
    """``--species NAME`` and ``--mix NAME:W,...`` (``animate``, ``render`` and ``replay``)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--species",
        metavar="NAME",
        help="move as this species or form (cat, kitten, dog, dachshund, horse) "
        "instead of the one the drawing looks like",
    )
    group.add_argument(
        "--mix",
        metavar="NAME:W,...",
        help="blend body plans by weight, e.g. cat:0.3,horse:0.7",
    )


def check_species(args: argparse.Namespace) -> None:
    """Raise :class:`UnusableInput` for an unknown ``--species`` or a malformed ``--mix``."""
    from kiosk.bodyplans import body_for, parse_mix

    if getattr(args, "species", None) is not None:
        body_for(args.species)
    if getattr(args, "mix", None) is not None:
        parse_mix(args.mix)


def body_of(args: argparse.Namespace, character: Character) -> BodyPlan:
    """The body plan the command line asks for (the drawing's guess by default)."""
    from kiosk.bodyplans import choose

    return choose(character, species=getattr(args, "species", None), mix=getattr(args, "mix", None))


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "animate",
        help="animate the cat along its motion doodle (poses per frame)",
        description="Recognise the cat, read the doodle, and print the animation's poses.",
    )
    add_inputs(parser, 60.0)
    parser.add_argument("--json", action="store_true", help="print the contract's JSON object")
    parser.set_defaults(handler=run)


def load(args: argparse.Namespace) -> tuple[Character, Animation]:
    """The recognised cat and its animation for the command line ``args``."""
    character, animation, _ = load_with_body(args)
    return character, animation


def load_with_body(args: argparse.Namespace) -> tuple[Character, Animation, BodyPlan]:
    """The recognised cat, its animation and the body plan it moved with."""
    # Imported here: the readers and the recogniser are heavy and not needed for --help.
    from kiosk.animation import animate
    from kiosk.cli.interpret import doodle_settings
    from kiosk.doodle.interpret import interpret
    from kiosk.files.drawing import read_drawing
    from kiosk.sketch.recognize import recognize

    check_species(args)
    settings = doodle_settings(args.config)
    cat = read_drawing(args.cat, getattr(args, "cat_phase", None))
    doodle = read_drawing(args.doodle, getattr(args, "doodle_phase", None))
    character = recognize(cat, jump_line_factor=settings.jump_line_factor)
    segments = interpret(doodle, character, settings)
    if not segments:
        raise UnusableInput(f"{args.doodle}: the doodle gave no motion to play")
    body = body_of(args, character)
    animation = animate(character, segments, fps=args.fps, speed=args.speed, body=body)
    return character, animation, body


def _plain(value: Any) -> Any:
    """msgspec's hook for what it cannot encode itself: numpy scalars and arrays."""
    if isinstance(value, np.generic | np.ndarray):
        return value.tolist()
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


#: The animation's JSON writer: the same values as ``json.dumps``, about ten times faster
#: (a few thousand floats per second of animation), written without spaces.
_ENCODER = msgspec.json.Encoder(enc_hook=_plain)


def to_json_line(data: dict[str, Any]) -> str:
    """``data`` as one line of JSON (an animation has thousands of numbers)."""
    return _ENCODER.encode(data).decode("utf-8")


@contextmanager
def collector_paused() -> Iterator[None]:
    """Hold off Python's cyclic garbage collector for a burst of short-lived containers.

    An animation's JSON is thousands of small lists and dicts without cycles,
    freed by their reference counts as soon as the text is written. Built with
    the collector on, they set off a full collection of everything the command
    imported (about 30 ms on the kiosk's machine, more than the animation
    itself takes). The collector's previous state is restored.
    """
    was_on = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_on:
            gc.enable()


def animate_one(args: argparse.Namespace) -> str:
    """The output for the one animation ``args`` names: its JSON, or a summary."""
    from kiosk.bodyplans import mix_json

    character, animation, body = load_with_body(args)
    metres_per_pixel = body.standing_height_m / max(character.standing_height, 1e-6)
    if args.json:
        with collector_paused():
            out = animation.to_json(list(character.bones))
            out["species"] = mix_json(body)
            out["species_form"] = body.form
            out["metres_per_pixel"] = metres_per_pixel
            return to_json_line(out)
    counts: dict[int, int] = {}
    for pose in animation.frames:
        counts[pose.segment] = counts.get(pose.segment, 0) + 1
    lines = [
        f"{len(animation.frames)} frames at {animation.fps:g} fps, "
        f"{animation.duration:.2f} s, ground at y {animation.ground_y:.1f}, "
        f"moving as {body.label} ({1000.0 * metres_per_pixel:.3f} mm per pixel)"
    ]
    lines += [f"segment {index}: {count} frames" for index, count in sorted(counts.items())]
    if getattr(args, "batch", False):
        lines = [f"{args.doodle}:", *(f"  {line}" for line in lines)]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """One animation, or a batch (one JSON object per line with ``--json``) on all cores."""
    from kiosk.cli.batch import jobs_for, run_jobs

    check_species(args)  # once, before any drawing is read
    jobs = jobs_for(args.cat, args.doodles)
    args.batch = len(jobs) > 1
    return run_jobs(animate_one, args, jobs, "animate", label="animating")
