"""``motion-doodles recognize CAT... [--json]``: see ``docs/contract.md``.

Reads each drawing file (any format :func:`kiosk.files.drawing.read_drawing`
reads), recognises it and prints one JSON object per input (JSON Lines for
several) with ``--json``, or a short summary for people without it. The JSON
adds ``species`` (cat, dog, horse, ...), ``species_form`` (``kitten`` is a
form of ``cat``) and ``species_scores`` (0..1, summing to 1), from
:mod:`kiosk.sketch.species` and the body plans of :mod:`kiosk.bodyplans`.

Exit codes: 0 when every input was recognised; 3 when one is a drawing with
no consistent reading (its sentence on stderr and, with ``--json``,
``{"error", "code"}`` on its stdout line); 2 when one cannot be used at all
(missing file, broken XML, no strokes, NaN), which wins over 3. With a single
input the error is raised and the dispatcher reports it.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.sketch.model import PART_NAMES, Character
from kiosk.sketch.recognize import recognize


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "recognize",
        help="read drawings of a quadruped into a labelled 26-joint skeleton",
        description="Recognise each drawing: which stroke is which part, the 26 joints, "
        "the ground line and the jump line.",
    )
    parser.add_argument("drawings", nargs="+", metavar="CAT", help="drawing file(s)")
    parser.add_argument("--json", action="store_true", help="one JSON object per input")
    parser.add_argument(
        "--jump-line-factor",
        type=float,
        default=1.0,
        help="jump line height above the ground line, in standing heights (default 1.0)",
    )
    parser.set_defaults(handler=run)


def summary(name: str, character: Character) -> str:
    """A few lines for people: facing, parts, annotations, ground and jump line."""
    parts = ", ".join(f"{part} {character.parts[part]}" for part in PART_NAMES)
    lines = [
        f"{name}: a quadruped facing {character.facing}, ground line at y = "
        f"{character.ground_y:.1f}, jump line at y = {character.jump_line_y:.1f}",
        f"  parts (stroke index): {parts}",
    ]
    if character.annotations:
        bound = ", ".join(f"{i} on the {p}" for i, p in sorted(character.annotations.items()))
        lines.append(f"  annotations: {bound}")
    return "\n".join(lines)


def _recognise_file(path: str, jump_line_factor: float) -> Character:
    # Imported here so that the command still registers while the readers are built.
    from kiosk.files.drawing import read_drawing

    strokes = read_drawing(path)
    try:
        return recognize(strokes, jump_line_factor=jump_line_factor)
    except UnusableInput as error:
        raise UnusableInput(f"{path}: {error.message}") from None


def run(args: argparse.Namespace) -> int:
    if not args.jump_line_factor > 0:
        raise UnusableInput("--jump-line-factor must be a positive number")
    if len(args.drawings) == 1:
        character = _recognise_file(args.drawings[0], args.jump_line_factor)
        _print(args, args.drawings[0], character)
        return 0
    status = 0
    for path in args.drawings:
        try:
            character = _recognise_file(path, args.jump_line_factor)
        except NotInterpretable as error:
            if args.json:
                print(json.dumps({"error": error.message, "code": error.code}), flush=True)
            print(f"{path}: {error.message}", file=sys.stderr)
            status = status or 3
            continue
        except UnusableInput as error:
            print(f"motion-doodles recognize: {error.message}", file=sys.stderr)
            if args.json:
                print(json.dumps({"error": error.message, "code": "unusable_input"}), flush=True)
            status = 2
            continue
        _print(args, path, character)
    return status


def species_json(character: Character) -> dict[str, Any]:
    """The species fields of ``recognize --json``: the guess, its form and every score."""
    from kiosk.bodyplans import guess

    found = guess(character)
    return {
        "species": found.species,
        "species_form": found.form,
        "species_scores": {name: round(score, 6) for name, score in found.scores.items()},
    }


def _print(args: argparse.Namespace, path: str, character: Character) -> None:
    if args.json:
        print(json.dumps(character.to_json() | species_json(character)), flush=True)
    else:
        found = species_json(character)
        print(summary(path, character), flush=True)
        print(f"  looks like: a {found['species_form']} ({found['species']})", flush=True)
