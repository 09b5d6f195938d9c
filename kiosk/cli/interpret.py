"""``motion-doodles interpret CAT DOODLE [--json]``: the segments a motion doodle is read into.

Reads both drawings (any format the contract (``docs/contract.md``) lists), recognises the
character in CAT, and prints the queue of segments (contract:
``{"segments": [...]}`` with ``--json``; one line per segment otherwise).
``--config FILE`` lays that file's ``[doodle]`` table over the defaults;
``--surface WxH`` refuses a doodle drawn entirely off a surface that size.
Exit codes as the contract says: 2 for unusable files or arguments, 3 when
the cat or the doodle cannot be interpreted.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from kiosk import motions
from kiosk.doodle.model import DoodleSettings, Segment


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "interpret",
        help=f"read a motion doodle into segments ({', '.join(motions.names())})",
        description="Read a motion doodle drawn for a character into its queue of segments.",
    )
    parser.add_argument("cat", metavar="CAT", help="the character drawing")
    parser.add_argument("doodle", metavar="DOODLE", help="the motion doodle drawing")
    parser.add_argument("--json", action="store_true", help="print the contract's JSON object")
    parser.add_argument(
        "--config", metavar="FILE", help="a TOML configuration whose [doodle] table is used"
    )
    parser.add_argument(
        "--surface",
        metavar="WxH",
        type=_surface,
        help="drawing surface size in pixels; a doodle entirely off it is refused",
    )
    parser.set_defaults(handler=run)


def _surface(text: str) -> tuple[float, float]:
    try:
        width, height = (float(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not WIDTHxHEIGHT: {text!r}") from None
    if not (width > 0 and height > 0):
        raise argparse.ArgumentTypeError(f"not a positive size: {text!r}")
    return width, height


def doodle_settings(config: str | None) -> DoodleSettings:
    """The ``[doodle]`` settings of ``config`` laid over the defaults (``UnusableInput`` if bad)."""
    if config is None:
        return DoodleSettings()
    from kiosk.config import read_toml
    from kiosk.settings import section_from_table

    table = read_toml(Path(config))
    return section_from_table(DoodleSettings, table.get("doodle", {}), "doodle")


def segment_json(segment: Segment) -> dict[str, Any]:
    """The contract's segment object, plus ``direction`` (+1 toward +x, -1 toward -x)."""
    return {**segment.to_json(), "direction": float(segment.direction)}


def _describe(segment: Segment) -> str:
    text = (
        f"{segment.type:<7} {segment.t_start:6.2f} - {segment.t_end:6.2f} s   "
        f"x {segment.x_start:7.1f} -> {segment.x_end:7.1f}"
    )
    if segment.type == "jump" and segment.apex_height is not None:
        text += f"   apex {segment.apex_height:.1f} px at x {segment.apex_x:.1f}"
    if motions.footholds(segment.type):
        text += "   footholds " + " ".join(f"{x:.1f}" for x in segment.footholds)
    return text


def run(args: argparse.Namespace) -> int:
    # Imported here: the readers and the recogniser are heavy and not needed for --help.
    from kiosk.doodle.interpret import interpret
    from kiosk.files.drawing import read_drawing
    from kiosk.sketch.recognize import recognize

    settings = doodle_settings(args.config)
    character = recognize(read_drawing(args.cat), jump_line_factor=settings.jump_line_factor)
    segments = interpret(read_drawing(args.doodle), character, settings, surface=args.surface)
    if args.json:
        print(json.dumps({"segments": [segment_json(s) for s in segments]}))
    else:
        for segment in segments:
            print(_describe(segment))
    return 0
