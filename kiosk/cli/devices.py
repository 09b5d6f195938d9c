"""``motion-doodles devices [--config FILE] [--serial-port PORT] [--preference KINDS] [--json]``.

Lists the pen devices found (kind, name, path, detail) in the configured
order of preference, and which one the kiosk would use. ``input.source``
decides the last part: ``auto`` takes the first candidate, ``mouse`` the
mouse, ``hid`` the first HID tablet, ``evdev:PATH`` / ``serial:PORT`` that
device, ``replay:FILE`` the recording. Serial ports are probed only when the
configuration or ``--serial-port`` names them (probing writes to the port).

With ``--json`` stdout is one object::

    {"source": "auto",
     "devices": [{"kind": "evdev", "name": "...", "path": "...", "detail": "..."}, ...],
     "selected": {"kind": ..., "name": ..., "path": ..., "detail": ...} or null,
     "searched": ["HID tablets (hidraw backend)", "evdev tablets", "serial: ..."]}

``searched`` (also printed as a ``Searched:`` line) says where was looked and
why a kind was not, so "only the mouse" on a kiosk can be told apart from
"hidapi is missing" or "no serial port configured".
"""

from __future__ import annotations

import argparse
import importlib.util
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from drivers.mapping import mapping_factory
from drivers.selection import discover
from drivers.source import DeviceCandidate
from kiosk.config import KioskConfig, load_config
from kiosk.errors import UnusableInput


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "devices", help="list the pen devices found and which one would be used"
    )
    parser.add_argument("--config", type=Path, metavar="FILE", help="configuration file (TOML)")
    parser.add_argument(
        "--serial-port",
        action="append",
        default=[],
        metavar="PORT",
        help="also probe this serial port for an ISDV4 / Protocol IV tablet (repeatable)",
    )
    parser.add_argument(
        "--preference",
        metavar="KINDS",
        help="comma-separated order of device kinds (default from the configuration)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=run)


def _describe(candidate: DeviceCandidate) -> dict[str, str]:
    return {
        "kind": candidate.kind,
        "name": candidate.name,
        "path": candidate.path,
        "detail": candidate.detail,
    }


def selected_device(
    source: str, candidates: list[DeviceCandidate]
) -> tuple[dict[str, str] | None, str]:
    """What ``input.source`` would use among ``candidates``, and a sentence saying so."""
    kind, _, target = source.partition(":")
    if source == "auto":
        chosen = candidates[0] if candidates else None
    elif source == "mouse":
        chosen = next((c for c in candidates if c.kind == "mouse"), None)
    elif source == "hid":
        chosen = next((c for c in candidates if c.kind.endswith("-hid")), None)
        if chosen is None:
            return None, "input.source = hid, but no HID tablet was found"
    elif kind in ("evdev", "serial"):
        chosen = next((c for c in candidates if c.kind == kind and c.path == target), None)
        if chosen is None:
            return (
                {"kind": kind, "name": target, "path": target, "detail": "configured, not found"},
                f"would use {source} (configured; not found now)",
            )
    elif kind == "replay":
        return (
            {"kind": "replay", "name": Path(target).name, "path": target, "detail": "recording"},
            f"would replay {target}",
        )
    else:
        raise UnusableInput(f"input.source {source!r} is not understood")
    if chosen is None:
        return None, "no usable input found"
    return _describe(chosen), f"would use {chosen.name} ({chosen.kind}, {chosen.path})"


def _installed(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def _hid_reasons() -> list[str]:
    """Why a plugged-in tablet was not taken by the HID layer (from the last discovery)."""
    try:
        from drivers.hid.device import LAST_REASONS
    except ImportError:
        return []
    return list(LAST_REASONS)


def searched(preference: Sequence[str], ports: Sequence[str], hid_backend: str) -> list[str]:
    """Where discovery looked for each kind of tablet, or why it did not."""
    notes = []
    if {"profiled-hid", "generic-hid"} & set(preference):
        if _installed("hid"):
            notes.append(f"HID tablets ({hid_backend} backend)")
        else:
            notes.append("HID tablets: not searched (the hidapi package is not installed)")
    else:
        notes.append("HID tablets: not in the preference")
    if "evdev" in preference:
        if _installed("evdev"):
            notes.append("evdev tablets")
        else:
            notes.append("evdev tablets: not searched (python-evdev is not installed)")
    else:
        notes.append("evdev tablets: not in the preference")
    if "serial" not in preference:
        notes.append("serial: not in the preference")
    elif ports:
        notes.append(f"serial ports {', '.join(ports)}")
    else:
        notes.append("serial: no port configured (input.serial_ports or --serial-port PORT)")
    return notes


def _table(candidates: list[DeviceCandidate]) -> str:
    rows = [("KIND", "NAME", "PATH", "DETAIL")] + [
        (c.kind, c.name, c.path, c.detail) for c in candidates
    ]
    widths = [max(len(row[i]) for row in rows) for i in range(3)]
    return "\n".join(
        "  ".join(cell.ljust(width) for cell, width in zip(row[:3], widths, strict=True))
        + "  "
        + row[3]
        for row in rows
    )


def run(args: argparse.Namespace) -> int:
    config: KioskConfig = load_config(args.config)
    preference = config.input.preference
    if args.preference:
        preference = tuple(kind.strip() for kind in args.preference.split(",") if kind.strip())
    ports = tuple(dict.fromkeys([*config.input.serial_ports, *args.serial_port]))
    source = config.input.source
    if source.startswith("serial:") and source[7:] not in ports:
        ports += (source[7:],)
    mapping = mapping_factory(
        (config.display.width, config.display.height),
        area=config.tablet.area,
        rotation=config.tablet.rotation,
        keep_aspect=config.tablet.keep_aspect,
        pressure_gamma=config.input.pressure_gamma,
        tip_threshold=config.input.tip_threshold,
    )
    try:
        candidates = discover(
            preference, ports, mapping=mapping, hid_backend=config.input.hid_backend
        )
    except ValueError as error:
        raise UnusableInput(f"--preference: {error}") from None
    selected, sentence = selected_device(source, candidates)
    looked = searched(preference, ports, config.input.hid_backend)
    looked += [f"not used: {reason}" for reason in _hid_reasons()]
    if args.json:
        print(
            json.dumps(
                {
                    "source": source,
                    "devices": [_describe(c) for c in candidates],
                    "selected": selected,
                    "searched": looked,
                }
            )
        )
    else:
        print(_table(candidates))
        print()
        print("Searched: " + "; ".join(looked) + ".")
        print(sentence[0].upper() + sentence[1:] + ".")
    return 0
