"""``motion-doodles convert IN --to inkml|jsonl [-o OUT]``: between the drawing formats.

A thin shell over :mod:`kiosk.files`. From InkML or a session recording the
strokes (or samples) are carried over in drawing-surface pixels (an InkML file
in device units, ``units="dev"``, is first mapped onto the nominal
1920x1080 surface keeping its aspect, as :func:`~kiosk.files.drawing.read_drawing`
does, and so is a device-unit session on its way to InkML), InkML T in
ms from the session's first sample (or as it was, for a converted file). From a
device recording (``.hid``, ``.events``, ``.ev``, ``.evemu``) the contract (``docs/contract.md``)
asks for raw device units: to InkML one trace per pen-down stroke, one point
per report frame while the tip is down, X and Y in device units with the
channel ranges declared, F normalised to 0..1, T in ms from the first event;
to JSON Lines every frame as a sample in device units (header ``"units":
"device"`` with the ranges), times in seconds from the first event.

Without ``-o`` the result goes to stdout.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import IO, Any

from drivers.hid.device import unit_mapping
from drivers.raw import Recording
from kiosk.errors import UnusableInput
from kiosk.files.drawing import DEVICE_SUFFIXES, read_device_recording, session_strokes
from kiosk.files.inkml import pen_down_runs, read_inkml, write_device_inkml, write_inkml
from kiosk.files.session import (
    PRESEGMENTED,
    read_session,
    samples_from_strokes,
    write_session,
)
from kiosk.strokes import Stroke

#: The drawing surface a converted InkML file is said to have been drawn on.
NOMINAL_SURFACE = (1920, 1080)


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "convert",
        help="convert a drawing between InkML and the session recording (JSON Lines)",
        description="Convert a drawing (InkML, session recording or device recording) to "
        "InkML or to a session recording. Device recordings keep raw device units.",
    )
    parser.add_argument("input", metavar="IN", help=".inkml, .jsonl, .hid, .events, .ev, .evemu")
    parser.add_argument("--to", required=True, choices=["inkml", "jsonl"], help="output format")
    parser.add_argument("-o", "--output", metavar="OUT", help="output file (default: stdout)")
    parser.add_argument(
        "--encoding",
        choices=["explicit", "difference"],
        default="explicit",
        help="InkML value encoding to write (default explicit)",
    )
    parser.add_argument("--phase", help="from a session: only this phase (character, motion, ...)")
    parser.set_defaults(handler=run)


def _device_session(recording: Recording, out: str | Path | IO[str]) -> None:
    ranges = recording.ranges
    origin = recording.frames[0].time if recording.frames else 0.0
    to_sample = unit_mapping(ranges, source="")
    samples = [replace(to_sample(frame), time=frame.time - origin) for frame in recording.frames]
    device = {
        "name": recording.name,
        "vendor_id": f"{recording.vendor_id:04x}",
        "product_id": f"{recording.product_id:04x}",
    }
    header = {
        "converted_from": "device",
        "units": "device",
        "ranges": {
            "x_min": ranges.x_min,
            "x_max": ranges.x_max,
            "y_min": ranges.y_min,
            "y_max": ranges.y_max,
            "pressure_max": ranges.pressure_max,
            "width_mm": ranges.width_mm,
            "height_mm": ranges.height_mm,
        },
    }
    write_session(out, samples, device, (ranges.x_max, ranges.y_max), header=header)


def run(args: argparse.Namespace) -> int:
    source = Path(args.input)
    suffix = source.suffix.lower()
    out: str | Path | IO[str] = Path(args.output) if args.output else sys.stdout
    if suffix in DEVICE_SUFFIXES:
        recording = read_device_recording(source)
        if not pen_down_runs(recording):
            raise UnusableInput(f"{source}: no strokes (the pen never touched)")
        if args.to == "inkml":
            write_device_inkml(recording, out, encoding=args.encoding)
        else:
            _device_session(recording, out)
        return 0
    strokes: list[Stroke]
    if suffix == ".inkml":
        # A device-unit InkML (as written from a device recording) is mapped
        # onto the surface the output declares, so its points are pixels there.
        strokes = read_inkml(source, surface=NOMINAL_SURFACE)
        if args.to == "inkml":
            write_inkml(strokes, out, encoding=args.encoding, time_origin=0.0)
        else:
            device = {"name": "InkML file", "file": source.name}
            header = {"converted_from": "inkml", "segmenter": PRESEGMENTED}
            write_session(
                out, samples_from_strokes(strokes), device, NOMINAL_SURFACE, header=header
            )
        return 0
    if suffix == ".jsonl":
        session = read_session(source)
        if args.to == "jsonl":
            samples = session.samples_in(args.phase)
            extra = {
                k: v
                for k, v in session.header.items()
                if k not in ("format", "version", "device", "surface", "created")
            }
            phases = [p for p in session.phases if args.phase is None or p[1] == args.phase]
            write_session(
                out, samples, session.device, session.surface, phases=phases, header=extra
            )
            return 0
        # A session in device units (converted from a device recording) is
        # mapped onto the surface first, as read_drawing reads it.
        strokes = session_strokes(session, args.phase)
        if not strokes:
            raise UnusableInput(f"{source}: no strokes (the pen never touched)")
        # Times count from the session's first sample, except in a file that was
        # converted (whose times already count from the start of the drawing).
        converted = session.header.get("converted_from") in ("inkml", "device")
        origin = 0.0 if converted or not session.samples else session.samples[0].time
        write_inkml(strokes, out, encoding=args.encoding, time_origin=origin)
        return 0
    raise UnusableInput(
        f"{source}: unknown kind of drawing {suffix or '(no suffix)'!r}; "
        "expected .inkml, .jsonl, .hid, .events, .ev or .evemu"
    )
