"""``motion-doodles record``: capture a live pen device's raw input to a file.

``record --device DEVICE -o FILE [--seconds N] [--backend hidraw|libusb]``.
A HID device (``/dev/hidrawN``, a hidapi path, or ``vid:pid[:interface]`` in
hex) is written in hid-recorder format (``.hid``); an evdev node
(``/dev/input/eventN``) in evemu format, by ``drivers.evemu``. Each line is
flushed as it is written, so a recording cut short still reads. This module
only parses arguments and reports; the capture lives in ``drivers``.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path
from typing import Any

from kiosk.errors import UnusableInput


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "record",
        help="capture a pen device's raw reports (.hid) or events (evemu) to a file",
    )
    parser.add_argument(
        "--device",
        required=True,
        help="/dev/hidrawN, VID:PID[:INTERFACE] (hex), or /dev/input/eventN",
    )
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        help="file to write: .hid for a HID device, .events/.ev/.evemu for an evdev node",
    )
    parser.add_argument(
        "--seconds", type=float, default=None, help="stop after this long (default: Ctrl-C)"
    )
    parser.add_argument(
        "--backend",
        choices=("hidraw", "libusb"),
        default="hidraw",
        help="hidapi backend for HID devices (default hidraw: the kernel driver stays bound)",
    )
    parser.set_defaults(handler=run)


#: The suffixes ``convert``, ``replay`` and every drawing reader know each format by.
HID_SUFFIXES = (".hid",)
EVEMU_SUFFIXES = (".events", ".ev", ".evemu")


def _check_suffix(device: str, output: str) -> None:
    """Refuse a file name the readers would not recognise as this device's format."""
    suffix = Path(output).suffix.lower()
    if device.startswith("/dev/input/event"):
        if suffix not in EVEMU_SUFFIXES:
            raise UnusableInput(
                f"-o {output}: an evdev node is recorded in evemu format; "
                "name the file .events, .ev or .evemu"
            )
    elif suffix not in HID_SUFFIXES:
        raise UnusableInput(
            f"-o {output}: a HID device is recorded in hid-recorder format; name the file .hid"
        )


def run(args: argparse.Namespace) -> int:
    if args.seconds is not None and not args.seconds > 0:
        raise UnusableInput("--seconds must be positive")
    _check_suffix(args.device, args.output)
    if args.device.startswith("/dev/input/event"):
        return _record_evdev(args)
    from drivers.hidrecorder import record_hid

    output_path = Path(args.output)
    existed = output_path.exists()
    try:
        with output_path.open("w", encoding="utf-8") as output:
            try:
                count = record_hid(args.device, output, seconds=args.seconds, backend=args.backend)
            except KeyboardInterrupt:
                count = -1
    except OSError as error:
        raise UnusableInput(f"cannot write {args.output}: {error.strerror or error}") from error
    except ValueError as error:
        # The device could not be found or opened: leave no empty recording behind.
        if not existed:
            output_path.unlink(missing_ok=True)
        raise UnusableInput(str(error)) from error
    if count >= 0:
        print(f"recorded {count} reports to {args.output}", file=sys.stderr)
    else:
        print(f"recording stopped; {args.output} holds what was read", file=sys.stderr)
    return 0


def _record_evdev(args: argparse.Namespace) -> int:
    """evdev nodes go to evemu format through ``drivers.evemu.record_evemu``."""
    try:
        record_evemu = importlib.import_module("drivers.evemu").record_evemu
    except (ImportError, AttributeError) as error:
        raise UnusableInput(
            "evdev recording (drivers.evemu) is not available in this build"
        ) from error
    try:
        record_evemu(args.device, args.output, seconds=args.seconds)
    except KeyboardInterrupt:
        pass
    except (OSError, ValueError) as error:
        raise UnusableInput(f"cannot record {args.device}: {error}") from error
    return 0
