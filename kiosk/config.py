"""The kiosk's configuration: typed sections, layered files, validation at start.

Layers, later ones winning: the defaults in the section dataclasses (which
``config/default.toml`` documents, key for key), then the system file
(``/etc/motion-doodles/config.toml`` when it exists), then ``--config FILE``,
then command-line flags. Everything is validated before the kiosk starts; a
problem raises :class:`~kiosk.settings.ConfigError` naming the key (exit 2).

Sections owned by pure modules (``sketch``, ``doodle``) are defined there; the others here.
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from kiosk.doodle.model import DoodleSettings
from kiosk.settings import ConfigError, section_from_table, section_to_table
from kiosk.sketch.model import RecognitionSettings

__all__ = [
    "SYSTEM_CONFIG",
    "AnimationSettings",
    "DisplaySettings",
    "GallerySettings",
    "IdleSettings",
    "InputSettings",
    "KioskConfig",
    "LockdownSettings",
    "LoopSettings",
    "TabletSettings",
    "default_toml",
    "load_config",
]

#: Where the system-wide configuration file lives (optional).
SYSTEM_CONFIG = Path("/etc/motion-doodles/config.toml")


def _doc(doc: str, **more: Any) -> dict[str, Any]:
    return {"doc": doc, **more}


@dataclass(frozen=True)
class DisplaySettings:
    """The screen: size of the drawing surface, fullscreen, language of the texts."""

    width: int = field(
        default=1920, metadata=_doc("Drawing surface width, pixels.", range=(320, 7680))
    )
    height: int = field(
        default=1080, metadata=_doc("Drawing surface height, pixels.", range=(240, 4320))
    )
    fullscreen: bool = field(default=True, metadata=_doc("Fullscreen (kiosk) or a window."))
    language: str = field(
        default="en", metadata=_doc("Language of on-screen texts.", choices=("en", "de", "fr"))
    )
    stroke_width: float = field(
        default=6.0, metadata=_doc("Pen stroke width at full pressure, pixels.", range=(1.0, 40.0))
    )
    ui_scale: float = field(
        default=1.0,
        metadata=_doc("Size of buttons and texts relative to the screen height.", range=(0.5, 3.0)),
    )


@dataclass(frozen=True)
class LoopSettings:
    """The fixed-rate main loop."""

    tick_rate: float = field(
        default=120.0, metadata=_doc("Simulation ticks per second.", range=(30.0, 1000.0))
    )
    max_catch_up_ticks: int = field(
        default=8,
        metadata=_doc("At most this many ticks run to catch up after a stall.", range=(1, 100)),
    )
    frame_rate_cap: float = field(
        default=0.0,
        metadata=_doc(
            "Cap on rendered frames per second; 0 follows the display.", range=(0.0, 1000.0)
        ),
    )
    queue_size: int = field(
        default=4096, metadata=_doc("Capacity of the pen-sample queue.", range=(16, 1_000_000))
    )


@dataclass(frozen=True)
class InputSettings:
    """Which pen device is used and how its readings become samples."""

    source: str = field(
        default="auto",
        metadata=_doc("auto, mouse, hid, evdev:PATH, serial:PORT or replay:FILE."),
    )
    preference: tuple[str, ...] = field(
        default=("profiled-hid", "evdev", "generic-hid", "serial", "mouse"),
        metadata=_doc("Order in which auto picks a device kind."),
    )
    hid_backend: str = field(
        default="hidraw",
        metadata=_doc(
            "Linux HID access: hidraw keeps the kernel driver bound; libusb detaches it.",
            choices=("hidraw", "libusb"),
        ),
    )
    serial_ports: tuple[str, ...] = field(
        default=(), metadata=_doc("Serial ports to probe for ISDV4 / Protocol IV digitizers.")
    )
    hotplug_interval: float = field(
        default=0.5, metadata=_doc("Seconds between device re-scans.", range=(0.1, 10.0))
    )
    hotplug_upgrade_interval: float = field(
        default=3.0,
        metadata=_doc(
            "Seconds between looks for a better-ranked tablet while one is in use (0: never).",
            range=(0.0, 60.0),
        ),
    )
    tip_threshold: float = field(
        default=0.02,
        metadata=_doc("Normalised pressure over which the tip is down.", range=(0.0, 1.0)),
    )
    pressure_gamma: float = field(
        default=1.0, metadata=_doc("Pressure curve exponent (1 is linear).", range=(0.1, 10.0))
    )


@dataclass(frozen=True)
class TabletSettings:
    """How the tablet's surface maps onto the screen."""

    area: tuple[float, ...] = field(
        default=(0.0, 0.0, 1.0, 1.0),
        metadata=_doc("Active tablet area as fractions: left, top, right, bottom."),
    )
    rotation: int = field(
        default=0,
        metadata=_doc(
            "Tablet rotation in degrees (180 for left-handed).", choices=(0, 90, 180, 270)
        ),
    )
    keep_aspect: bool = field(default=True, metadata=_doc("Keep the aspect ratio when mapping."))


@dataclass(frozen=True)
class AnimationSettings:
    """Playing the animation."""

    fps: float = field(
        default=60.0, metadata=_doc("Animation frames per second.", range=(1.0, 240.0))
    )
    speed: float = field(default=1.0, metadata=_doc("Playback speed.", range=(0.1, 10.0)))
    loops: int = field(
        default=2, metadata=_doc("Times the animation plays on the play screen.", range=(1, 100))
    )
    play_delay: float = field(
        default=0.8,
        metadata=_doc(
            "Seconds the pen must stay lifted after a motion doodle before it plays.",
            range=(0.1, 10.0),
        ),
    )


@dataclass(frozen=True)
class IdleSettings:
    """Returning to attract mode when a visitor walks away."""

    warning_after: float = field(
        default=45.0,
        metadata=_doc("Seconds without input before the countdown shows.", range=(1.0, 3600.0)),
    )
    countdown: float = field(
        default=10.0,
        metadata=_doc("Seconds of countdown before returning to attract.", range=(1.0, 600.0)),
    )
    play_warning_after: float = field(
        default=30.0,
        metadata=_doc(
            "Seconds without input on the play screen before the countdown shows.",
            range=(1.0, 3600.0),
        ),
    )
    message_time: float = field(
        default=4.0,
        metadata=_doc(
            "Seconds a 'something went wrong' message shows before attract.", range=(0.5, 60.0)
        ),
    )


@dataclass(frozen=True)
class GallerySettings:
    """Finished animations kept on this machine (nothing leaves it)."""

    enabled: bool = field(default=True, metadata=_doc("Keep finished animations for attract mode."))
    keep_visitor_drawings: bool = field(
        default=True, metadata=_doc("false keeps no visitor drawing at all (privacy).")
    )
    directory: str = field(
        default="",
        metadata=_doc(
            "Where the gallery lives; empty means $STATE_DIRECTORY or the user data dir."
        ),
    )
    keep_last: int = field(
        default=20, metadata=_doc("How many animations to keep.", range=(0, 10000))
    )
    keep_diagnostics: int = field(
        default=20,
        metadata=_doc(
            "How many session recordings of failed visits to keep for diagnosis.",
            range=(0, 10000),
        ),
    )
    gif_width: int = field(
        default=480, metadata=_doc("Width of the saved GIF, pixels.", range=(64, 1920))
    )
    gif_fps: float = field(
        default=15.0, metadata=_doc("Frames per second of the saved GIF.", range=(1.0, 50.0))
    )
    attract_seconds: float = field(
        default=5.0,
        metadata=_doc("Seconds each gallery animation shows in attract mode.", range=(1.0, 120.0)),
    )


@dataclass(frozen=True)
class LockdownSettings:
    """Kiosk lockdown: the hidden gesture and PIN that quit."""

    pin: str = field(
        default="", metadata=_doc("PIN to quit after the hidden gesture; empty disables quitting.")
    )
    hide_cursor: bool = field(default=True, metadata=_doc("Hide the cursor while a pen is used."))
    gesture_taps: int = field(
        default=3,
        metadata=_doc("Taps in the top-left corner that open the PIN keypad.", range=(2, 10)),
    )
    gesture_window: float = field(
        default=2.0,
        metadata=_doc("Seconds within which the corner taps must come.", range=(0.5, 10.0)),
    )
    corner_size: int = field(
        default=90,
        metadata=_doc(
            "Side of the top-left corner square for the gesture, pixels.", range=(20, 400)
        ),
    )
    keypad_timeout: float = field(
        default=20.0,
        metadata=_doc("Seconds the PIN keypad stays open without a press.", range=(3.0, 300.0)),
    )


@dataclass(frozen=True)
class KioskConfig:
    """The whole configuration: one attribute per ``[section]``."""

    display: DisplaySettings = field(default_factory=DisplaySettings)
    loop: LoopSettings = field(default_factory=LoopSettings)
    input: InputSettings = field(default_factory=InputSettings)
    tablet: TabletSettings = field(default_factory=TabletSettings)
    sketch: RecognitionSettings = field(default_factory=RecognitionSettings)
    doodle: DoodleSettings = field(default_factory=DoodleSettings)
    animation: AnimationSettings = field(default_factory=AnimationSettings)
    idle: IdleSettings = field(default_factory=IdleSettings)
    gallery: GallerySettings = field(default_factory=GallerySettings)
    lockdown: LockdownSettings = field(default_factory=LockdownSettings)


def _merge(layers: list[tuple[str, Mapping[str, Any]]]) -> dict[str, dict[str, Any]]:
    """The layers' tables merged key by key, later layers winning; checks the sections."""
    sections = {f.name for f in dataclasses.fields(KioskConfig)}
    merged: dict[str, dict[str, Any]] = {name: {} for name in sections}
    for where, layer in layers:
        for name, table in layer.items():
            if name not in sections:
                raise ConfigError(f"config: {where}: unknown section [{name}]")
            if not isinstance(table, Mapping):
                raise ConfigError(f"config: {where}: [{name}] must be a table")
            merged[name].update(table)
    return merged


def _nest_overrides(overrides: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """``{"display.width": 800}`` or ``{"display": {"width": 800}}`` as nested tables."""
    nested: dict[str, dict[str, Any]] = {}
    for key, value in overrides.items():
        if isinstance(value, Mapping):
            nested.setdefault(key, {}).update(value)
            continue
        section, dot, name = key.partition(".")
        if not dot or not name:
            raise ConfigError(f"config: override {key!r} must be written section.key")
        nested.setdefault(section, {})[name] = value
    return nested


def _read_toml(path: Path) -> dict[str, Any]:
    try:
        with path.open("rb") as handle:
            return tomllib.load(handle)
    except FileNotFoundError:
        raise ConfigError(f"config: {path}: no such file") from None
    except OSError as error:
        raise ConfigError(f"config: {path}: cannot read ({error.strerror})") from None
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"config: {path}: not valid TOML ({error})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"config: {path}: not UTF-8 text") from None


_SOURCE = re.compile(r"^(auto|mouse|hid|evdev:.+|serial:.+|replay:.+)$")
_PREFERENCES = ("profiled-hid", "evdev", "generic-hid", "serial", "mouse")


def _check_consistency(config: KioskConfig) -> None:
    """Rules that span one field's own range: the area's order, the PIN's digits..."""
    area = config.tablet.area
    if len(area) != 4:
        raise ConfigError("config: tablet.area must be four numbers: left, top, right, bottom")
    left, top, right, bottom = area
    if not all(0.0 <= v <= 1.0 and math.isfinite(v) for v in area):
        raise ConfigError("config: tablet.area values must be fractions between 0 and 1")
    if not (left < right and top < bottom):
        raise ConfigError("config: tablet.area must have left < right and top < bottom")
    if config.lockdown.pin and not config.lockdown.pin.isdigit():
        raise ConfigError("config: lockdown.pin must be digits only (or empty)")
    if len(config.lockdown.pin) > 12:
        raise ConfigError("config: lockdown.pin must be at most 12 digits")
    if not _SOURCE.match(config.input.source):
        raise ConfigError(
            f"config: input.source = {config.input.source!r} is not one of auto, mouse, hid, "
            "evdev:PATH, serial:PORT, replay:FILE"
        )
    for i, kind in enumerate(config.input.preference):
        if kind not in _PREFERENCES:
            raise ConfigError(
                f"config: input.preference[{i}] = {kind!r} is not one of "
                + ", ".join(repr(p) for p in _PREFERENCES)
            )


def load_config(
    path: Path | None = None,
    overrides: Mapping[str, Any] | None = None,
    system_path: Path = SYSTEM_CONFIG,
) -> KioskConfig:
    """The validated configuration: defaults < system file < ``path`` < ``overrides``.

    The system file is read when it exists; ``path`` (``--config``) must
    exist. ``overrides`` come from command-line flags, as ``{"display.width":
    800}`` or ``{"display": {"width": 800}}``. Any problem raises
    :class:`~kiosk.settings.ConfigError` naming the file and the key, so the
    kiosk never starts half-configured.
    """
    layers: list[tuple[str, Mapping[str, Any]]] = []
    if system_path.is_file():
        layers.append((str(system_path), _read_toml(system_path)))
    if path is not None:
        layers.append((str(path), _read_toml(Path(path))))
    if overrides:
        layers.append(("command line", _nest_overrides(overrides)))
    merged = _merge(layers)
    defaults = KioskConfig()
    sections: dict[str, Any] = {}
    for f in dataclasses.fields(KioskConfig):
        section_type: type = type(getattr(defaults, f.name))
        sections[f.name] = section_from_table(section_type, merged[f.name], f.name)
    config = KioskConfig(**sections)
    _check_consistency(config)
    return config


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)


def default_toml() -> str:
    """``config/default.toml``: every section and key with its default and its documentation."""
    lines = [
        "# Motion Doodles: every configuration option, with its default.",
        "#",
        "# Layers, later ones winning: these defaults, /etc/motion-doodles/config.toml,",
        "# the file given with --config, then command-line flags. Put only what you change",
        "# in your own file. An unknown key, a wrong type or a value out of range stops",
        "# the kiosk at start with exit code 2 and a message naming the key.",
        "#",
        "# Generated from the settings dataclasses (kiosk.config.default_toml); a test",
        "# checks that it matches them.",
    ]
    defaults = KioskConfig()
    for f in dataclasses.fields(KioskConfig):
        section = getattr(defaults, f.name)
        doc = (type(section).__doc__ or "").strip().splitlines()
        lines.append("")
        lines.append(f"[{f.name}]")
        if doc and not doc[0].startswith(type(section).__name__ + "("):
            lines.append(f"# {doc[0]}")
        table = section_to_table(section)
        for sf in dataclasses.fields(section):
            meta = sf.metadata
            comment = str(meta.get("doc", ""))
            if "range" in meta:
                low, high = meta["range"]
                comment += f" Range {low} to {high}."
            if "choices" in meta:
                comment += " One of " + ", ".join(_toml_value(c) for c in meta["choices"]) + "."
            lines.append(f"# {comment}".rstrip())
            lines.append(f"{sf.name} = {_toml_value(table[sf.name])}")
    return "\n".join(lines) + "\n"


#: The generated file, shipped as package data (``drivers.datafiles.package_data``).
DEFAULTS_FILE = "default.toml"


def main(argv: list[str] | None = None) -> int:
    """``python -m kiosk.config [--write-defaults]``: print or rewrite ``config/default.toml``."""
    import argparse
    import sys

    from drivers.datafiles import package_data

    parser = argparse.ArgumentParser(prog="python -m kiosk.config", description=main.__doc__)
    parser.add_argument(
        "--write-defaults",
        action="store_true",
        help="rewrite config/default.toml from the settings schema (else print it)",
    )
    args = parser.parse_args(argv)
    text = default_toml()
    if args.write_defaults:
        path = package_data("kiosk", DEFAULTS_FILE)
        path.write_text(text, encoding="utf-8")
        print(f"wrote {path}")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
