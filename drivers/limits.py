"""Bounds on what a file may make the program do: how much it reads, which numbers it takes.

Every reader of a drawing or recording file (InkML, session recordings,
hid-recorder and evemu recordings) reads through :func:`read_regular_bytes`:
regular files only (a FIFO, a terminal or a link to ``/dev/zero`` is refused
before a byte is read, so nothing blocks or reads without end) and at most
:data:`MAX_FILE_BYTES`. The numbers below are what the device formats can
hold; a value outside them is refused where it is read, with the line that
holds it, rather than overflowing later in numpy, pygame or a writer.

This module must not import pygame or touch any device.
"""

from __future__ import annotations

import math
import os
import stat
from pathlib import Path

from drivers.raw import AxisRanges

__all__ = [
    "INT32_MAX",
    "INT32_MIN",
    "MAX_FILE_BYTES",
    "MAX_TIMESTAMP",
    "FileRefused",
    "check_device_value",
    "check_ranges",
    "check_timestamp",
    "read_regular_bytes",
]

#: The largest drawing or recording file read, in bytes (an hour of a 200 Hz pen is ~45 MB).
MAX_FILE_BYTES = 64 * 1024 * 1024
#: evdev values and HID logical values are 32-bit signed integers.
INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1
#: The largest timestamp taken, in seconds: epoch seconds until the year 2286, and
#: small enough that microseconds stay exact in a float and fit an int64.
MAX_TIMESTAMP = 1e10


class FileRefused(ValueError):
    """A path that is not a regular file of a readable size (the message names it)."""


def read_regular_bytes(path: str | Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them, or ``FileRefused``.

    The file is opened without blocking (a FIFO with no writer would block an
    ordinary open) and checked to be a regular file before it is read; a link
    is followed, so a link to a regular file reads and one to a device does not.
    ``FileNotFoundError``, ``IsADirectoryError`` and other ``OSError`` pass
    through for the caller to word.
    """
    path = Path(path)
    descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    try:
        info = os.fstat(descriptor)
        if stat.S_ISDIR(info.st_mode):
            raise IsADirectoryError(21, "Is a directory", str(path))
        if not stat.S_ISREG(info.st_mode):
            raise FileRefused(f"{path}: not a regular file (a device, pipe or socket)")
        if info.st_size > limit:
            raise FileRefused(
                f"{path}: {info.st_size / 2**20:.0f} MiB is larger than the "
                f"{limit / 2**20:.0f} MiB a drawing file may have"
            )
        if hasattr(os, "set_blocking"):
            os.set_blocking(descriptor, True)
        chunks = []
        left = limit + 1
        while left > 0:
            chunk = os.read(descriptor, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
        data = b"".join(chunks)
    finally:
        os.close(descriptor)
    if len(data) > limit:  # the file grew while it was read
        raise FileRefused(f"{path}: larger than the {limit / 2**20:.0f} MiB a file may have")
    return data


def check_timestamp(seconds: float) -> float:
    """``seconds`` if it is a usable timestamp, else ``ValueError`` saying why."""
    if not math.isfinite(seconds):
        raise ValueError("the time is not a number")
    if abs(seconds) > MAX_TIMESTAMP:
        raise ValueError(f"the time {seconds:g} s is out of range (at most {MAX_TIMESTAMP:g} s)")
    return seconds


def check_device_value(value: int, what: str = "value") -> int:
    """``value`` if it fits a 32-bit signed integer (as device values do), else ``ValueError``."""
    if not INT32_MIN <= value <= INT32_MAX:
        shown = str(value) if abs(value) < 10**30 else f"of {value.bit_length()} bits"
        raise ValueError(f"the {what} {shown} does not fit a 32-bit device value")
    return value


def check_ranges(ranges: AxisRanges) -> AxisRanges:
    """``ranges`` if every axis is a 32-bit range running upwards, else ``ValueError``.

    An inverted or empty X or Y range cannot be mapped onto the surface, and
    a recording that declares one could not be written out and read back.
    """
    for name, low, high in (("X", ranges.x_min, ranges.x_max), ("Y", ranges.y_min, ranges.y_max)):
        check_device_value(low, f"{name} minimum")
        check_device_value(high, f"{name} maximum")
        if high <= low:
            raise ValueError(f"the {name} axis range {low}..{high} is empty or inverted")
    check_device_value(ranges.pressure_max, "pressure maximum")
    if ranges.pressure_max < 0:
        raise ValueError(f"the pressure maximum {ranges.pressure_max} is negative")
    for name, size in (("width", ranges.width_mm), ("height", ranges.height_mm)):
        if size is not None and not (math.isfinite(size) and 0 < size < 1e7):
            raise ValueError(f"the tablet {name} {size} mm is out of range")
    return ranges
