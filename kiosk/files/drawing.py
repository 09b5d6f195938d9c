"""Read any drawing file of ``docs/contract.md`` into strokes, choosing the reader by its name.

``.inkml`` -> :mod:`kiosk.files.inkml`; ``.jsonl`` -> :mod:`kiosk.files.session`
(InkML or a session in device units, as ``convert`` makes from a device
recording, is mapped onto the surface like the recording itself);
``.hid`` (hid-recorder) and ``.events`` / ``.ev`` / ``.evemu`` (evemu) ->
decoded through the driver code (``drivers.hidrecorder`` and
``drivers.evemu``, imported only when such a file is read), device units
mapped onto a 1920x1080 surface keeping the tablet's aspect ratio
(``drivers.mapping``). Every
problem is an :class:`~kiosk.errors.UnusableInput` naming the file.

This module must not import pygame.
"""

from __future__ import annotations

import importlib
import os
import stat
from dataclasses import replace
from pathlib import Path

from drivers.limits import MAX_FILE_BYTES, check_ranges
from drivers.mapping import SurfaceMapping
from drivers.raw import AxisRanges, Recording
from drivers.sample import PenSample
from kiosk.errors import UnusableInput
from kiosk.files.inkml import read_inkml
from kiosk.files.session import Session, read_session
from kiosk.strokes import Stroke, strokes_from_samples

__all__ = [
    "DEVICE_SUFFIXES",
    "DRAWING_SUFFIXES",
    "SURFACE",
    "read_device_recording",
    "read_drawing",
    "recording_samples",
    "session_strokes",
]

#: The drawing surface device recordings are mapped onto, in pixels.
SURFACE = (1920, 1080)
#: Device-recording suffixes and the driver function that decodes each.
DEVICE_SUFFIXES: dict[str, tuple[str, str]] = {
    ".hid": ("drivers.hidrecorder", "read_hid_recording"),
    ".events": ("drivers.evemu", "read_evemu_recording"),
    ".ev": ("drivers.evemu", "read_evemu_recording"),
    ".evemu": ("drivers.evemu", "read_evemu_recording"),
}
DRAWING_SUFFIXES = (".inkml", ".jsonl", *DEVICE_SUFFIXES)


def _check_readable(path: Path) -> None:
    """``UnusableInput`` unless ``path`` is a readable regular file of a drawing's size.

    Never blocks: a FIFO or a device (a link to ``/dev/zero``) is refused by
    its kind before anything is read from it.
    """
    try:
        info = path.stat()
    except FileNotFoundError:
        raise UnusableInput(f"{path}: no such file") from None
    except OSError as error:
        raise UnusableInput(f"{path}: cannot read it ({error.strerror or error})") from None
    if stat.S_ISDIR(info.st_mode):
        raise UnusableInput(f"{path}: is a folder, not a drawing")
    if not stat.S_ISREG(info.st_mode):
        raise UnusableInput(f"{path}: not a regular file (a device, pipe or socket)")
    if info.st_size > MAX_FILE_BYTES:
        raise UnusableInput(
            f"{path}: larger than the {MAX_FILE_BYTES // 2**20} MiB a drawing file may have"
        )
    if not os.access(path, os.R_OK):
        raise UnusableInput(f"{path}: cannot read it (permission denied)")


def read_device_recording(path: str | Path) -> Recording:
    """Decode a ``.hid`` or evemu recording with the driver code, or ``UnusableInput``."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in DEVICE_SUFFIXES:
        raise UnusableInput(f"{path}: not a device recording (.hid, .events, .ev, .evemu)")
    _check_readable(path)
    module_name, function_name = DEVICE_SUFFIXES[suffix]
    try:
        reader = getattr(importlib.import_module(module_name), function_name)
    except (ImportError, AttributeError):
        raise UnusableInput(f"{path}: device recordings need the drivers package") from None
    try:
        recording = reader(path)
    except UnusableInput:
        raise
    except (ValueError, OSError, KeyError, IndexError) as error:
        raise UnusableInput(f"{path}: cannot decode the recording ({error})") from None
    if not isinstance(recording, Recording):
        raise UnusableInput(f"{path}: the driver returned no recording")
    return recording


def recording_samples(recording: Recording, surface: tuple[int, int] = SURFACE) -> list[PenSample]:
    """The recording's frames as samples on ``surface``, through ``drivers.mapping``.

    The whole tablet is fitted in keeping its aspect ratio (letterboxed,
    centred), with the default pressure curve, as a live tablet would be.
    """
    try:
        mapping = SurfaceMapping(recording.ranges, surface, keep_aspect=True)
    except ValueError as error:
        raise UnusableInput(f"{recording.name or 'recording'}: {error}") from None
    return [mapping.to_sample(frame, recording.name) for frame in recording.frames]


def session_strokes(session: Session, phase: str | None = None) -> list[Stroke]:
    """A session's strokes on the surface; a device-unit session (converted) is mapped first."""
    if session.header.get("units", "surface") != "device":
        return session.strokes(phase)
    declared = session.header.get("ranges")
    try:
        if not isinstance(declared, dict):
            raise TypeError("no ranges")
        ranges = AxisRanges(
            int(declared["x_min"]),
            int(declared["x_max"]),
            int(declared["y_min"]),
            int(declared["y_max"]),
            int(declared["pressure_max"]),
            declared.get("width_mm"),
            declared.get("height_mm"),
        )
        check_ranges(ranges)
        mapping = SurfaceMapping(ranges, SURFACE, keep_aspect=True)
    except (KeyError, TypeError, ValueError, OverflowError):
        raise UnusableInput(
            f"{session.name}: a device-unit session needs valid ranges in its header"
        ) from None
    segmenter = session.segmenter()
    strokes = []
    for sample in session.samples_in(phase):
        x, y = mapping.map(sample.x, sample.y)
        stroke = segmenter.feed(replace(sample, x=x, y=y))
        if stroke is not None:
            strokes.append(stroke)
    last = segmenter.flush()
    if last is not None:
        strokes.append(last)
    return strokes


def read_drawing(path: str | Path, phase: str | None = None) -> list[Stroke]:
    """The strokes of ``path`` in file order (at least one), or ``UnusableInput``.

    ``phase`` picks one phase of a session recording (``"character"``,
    ``"motion"``); other formats have no phases and ignore it.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in DRAWING_SUFFIXES:
        raise UnusableInput(
            f"{path}: unknown kind of drawing {suffix or '(no suffix)'!r}; "
            "expected .inkml, .jsonl, .hid, .events, .ev or .evemu"
        )
    _check_readable(path)
    if suffix == ".inkml":
        strokes = read_inkml(path, surface=SURFACE)
    elif suffix == ".jsonl":
        strokes = session_strokes(read_session(path), phase)
    else:
        strokes = strokes_from_samples(recording_samples(read_device_recording(path)))
    if not strokes:
        raise UnusableInput(f"{path}: no strokes (the pen never touched)")
    return strokes
