"""The kiosk's configuration: one schema of typed sections, layered files, validation at start.

Every option is declared once, as a field of a frozen msgspec Struct with its
type, range and description (:mod:`drivers.schema`). Sections owned by pure
modules (``sketch``, ``doodle``) and by the drivers (``input``, ``tablet``) are
defined there; the others here. ``config/default.toml`` is generated from
the schema (``python -m kiosk.config --write-defaults``).

Layers, later ones winning: the schema's defaults, then the system file
(:func:`system_config`: ``/etc/motion-doodles/config.toml``, or the copy
systemd hands the service), then ``--config FILE``, then command-line flags.
Everything is validated before the kiosk starts: types and ranges, meaning
(fractions in order, no empty or duplicated lists, a PIN the keypad can type),
and what the settings name on disk (a serial port that is a file, a replay file
that is missing, a gallery folder that cannot be written). A problem raises
:class:`~kiosk.settings.ConfigError` naming the key (exit 2).
"""

from __future__ import annotations

import os
import re
import stat
import tempfile
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal

import msgspec
from msgspec import Meta

from drivers.schema import SchemaError, Section, convert, field_docs, toml_value
from drivers.settings import InputSettings, TabletSettings
from kiosk.doodle.model import DoodleSettings
from kiosk.settings import ConfigError, config_error
from kiosk.sketch.model import RecognitionSettings

__all__ = [
    "SECTIONS",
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
    "read_toml",
    "system_config",
]

#: Where the system-wide configuration file lives (optional).
SYSTEM_CONFIG = Path("/etc/motion-doodles/config.toml")


def _num(low: float, high: float, description: str) -> Meta:
    return Meta(ge=low, le=high, description=description)


class DisplaySettings(Section, frozen=True, kw_only=True):
    """The screen: size of the drawing surface, fullscreen, language of the texts."""

    width: Annotated[int, _num(320, 7680, "Drawing surface width, pixels.")] = 1920
    height: Annotated[int, _num(240, 4320, "Drawing surface height, pixels.")] = 1080
    fullscreen: Annotated[bool, Meta(description="Fullscreen (kiosk) or a window.")] = True
    language: Annotated[
        Literal["en", "de", "fr"], Meta(description="Language of on-screen texts.")
    ] = "en"
    stroke_width: Annotated[
        float, _num(1.0, 40.0, "Pen stroke width at full pressure, pixels.")
    ] = 6.0
    ui_scale: Annotated[
        float, _num(0.5, 3.0, "Size of buttons and texts relative to the screen height.")
    ] = 1.0


class LoopSettings(Section, frozen=True, kw_only=True):
    """The fixed-rate main loop."""

    tick_rate: Annotated[float, _num(30.0, 1000.0, "Simulation ticks per second.")] = 120.0
    max_catch_up_ticks: Annotated[
        int, _num(1, 100, "At most this many ticks run to catch up after a stall.")
    ] = 8
    frame_rate_cap: Annotated[
        float, _num(0.0, 1000.0, "Cap on rendered frames per second; 0 follows the display.")
    ] = 0.0
    queue_size: Annotated[int, _num(16, 1_000_000, "Capacity of the pen-sample queue.")] = 4096


class AnimationSettings(Section, frozen=True, kw_only=True):
    """Playing the animation."""

    fps: Annotated[float, _num(1.0, 240.0, "Animation frames per second.")] = 60.0
    speed: Annotated[float, _num(0.1, 10.0, "Playback speed.")] = 1.0
    loops: Annotated[int, _num(1, 100, "Times the animation plays on the play screen.")] = 2
    play_delay: Annotated[
        float,
        _num(0.1, 10.0, "Seconds the pen must stay lifted after a motion doodle before it plays."),
    ] = 0.8


class IdleSettings(Section, frozen=True, kw_only=True):
    """Returning to attract mode when a visitor walks away."""

    warning_after: Annotated[
        float, _num(1.0, 3600.0, "Seconds without input before the countdown shows.")
    ] = 45.0
    countdown: Annotated[
        float, _num(1.0, 600.0, "Seconds of countdown before returning to attract.")
    ] = 10.0
    play_warning_after: Annotated[
        float,
        _num(1.0, 3600.0, "Seconds without input on the play screen before the countdown shows."),
    ] = 30.0
    message_time: Annotated[
        float, _num(0.5, 60.0, "Seconds a 'something went wrong' message shows before attract.")
    ] = 4.0


class GallerySettings(Section, frozen=True, kw_only=True):
    """Finished animations kept on this machine (nothing leaves it)."""

    enabled: Annotated[bool, Meta(description="Keep finished animations for attract mode.")] = True
    keep_visitor_drawings: Annotated[
        bool,
        Meta(
            description=(
                "false keeps no visitor drawing at all (privacy): no gallery entry and, unless"
                " keep_failed_visits says otherwise, no recording of a failed visit."
            )
        ),
    ] = True
    keep_failed_visits: Annotated[
        bool | Literal["auto"],
        Meta(
            description=(
                "Keep the session recordings of failed visits under diagnostics/;"
                ' "auto" follows keep_visitor_drawings.'
            )
        ),
    ] = "auto"
    directory: Annotated[
        str,
        Meta(
            description=(
                "Where the gallery lives (a writable folder); empty means $STATE_DIRECTORY"
                " or the user data dir."
            )
        ),
    ] = ""
    keep_last: Annotated[int, _num(0, 10000, "How many animations to keep.")] = 20
    keep_diagnostics: Annotated[
        int, _num(0, 10000, "How many session recordings of failed visits to keep for diagnosis.")
    ] = 20
    gif_width: Annotated[int, _num(64, 1920, "Width of the saved GIF, pixels.")] = 480
    gif_fps: Annotated[float, _num(1.0, 50.0, "Frames per second of the saved GIF.")] = 15.0
    attract_seconds: Annotated[
        float, _num(1.0, 120.0, "Seconds each gallery animation shows in attract mode.")
    ] = 5.0

    @property
    def failed_visits_kept(self) -> bool:
        """Whether recordings of failed visits go to ``diagnostics/`` ("auto" resolved)."""
        if self.keep_failed_visits == "auto":
            return self.keep_visitor_drawings
        return bool(self.keep_failed_visits)


_PIN = re.compile(r"[0-9]{4,12}")


class LockdownSettings(Section, frozen=True, kw_only=True):
    """Kiosk lockdown: the hidden gesture and PIN that quit."""

    pin: Annotated[
        str,
        Meta(
            description=(
                "PIN to quit after the hidden gesture: 4 to 12 digits 0-9; empty disables"
                " quitting. Keep this file unreadable to others (mode 0600)."
            )
        ),
    ] = ""
    hide_cursor: Annotated[bool, Meta(description="Hide the cursor while a pen is used.")] = True
    gesture_taps: Annotated[
        int, _num(2, 10, "Taps in the top-left corner that open the PIN keypad.")
    ] = 3
    gesture_window: Annotated[
        float, _num(0.5, 10.0, "Seconds within which the corner taps must come.")
    ] = 2.0
    corner_size: Annotated[
        int, _num(20, 400, "Side of the top-left corner square for the gesture, pixels.")
    ] = 90
    keypad_timeout: Annotated[
        float, _num(3.0, 300.0, "Seconds the PIN keypad stays open without a press.")
    ] = 20.0
    max_attempts: Annotated[
        int, _num(1, 20, "Wrong PINs in a row after which the keypad locks.")
    ] = 5
    lockout_seconds: Annotated[
        float, _num(5.0, 86400.0, "Seconds the keypad stays locked after too many wrong PINs.")
    ] = 300.0

    def __post_init__(self) -> None:
        if self.pin and not _PIN.fullmatch(self.pin):
            # The PIN itself is not repeated: the message goes to the journal.
            raise ValueError("pin: must be 4 to 12 ASCII digits 0-9 (the keypad's), or empty")


class KioskConfig(Section, frozen=True, kw_only=True):
    """The whole configuration: one attribute per ``[section]``."""

    display: DisplaySettings = msgspec.field(default_factory=DisplaySettings)
    loop: LoopSettings = msgspec.field(default_factory=LoopSettings)
    input: InputSettings = msgspec.field(default_factory=InputSettings)
    tablet: TabletSettings = msgspec.field(default_factory=TabletSettings)
    sketch: RecognitionSettings = msgspec.field(default_factory=RecognitionSettings)
    doodle: DoodleSettings = msgspec.field(default_factory=DoodleSettings)
    animation: AnimationSettings = msgspec.field(default_factory=AnimationSettings)
    idle: IdleSettings = msgspec.field(default_factory=IdleSettings)
    gallery: GallerySettings = msgspec.field(default_factory=GallerySettings)
    lockdown: LockdownSettings = msgspec.field(default_factory=LockdownSettings)


#: The section names, in order.
SECTIONS: tuple[str, ...] = KioskConfig.__struct_fields__


def _merge(layers: list[tuple[str, Mapping[str, Any]]]) -> dict[str, dict[str, Any]]:
    """The layers' tables merged key by key, later layers winning; checks the sections."""
    merged: dict[str, dict[str, Any]] = {}
    for where, layer in layers:
        for name, table in layer.items():
            if name not in SECTIONS:
                raise ConfigError(f"config: {where}: unknown section [{name}]")
            if not isinstance(table, Mapping):
                raise ConfigError(f"config: {where}: [{name}] must be a table")
            merged.setdefault(name, {}).update(table)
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


#: A configuration file larger than this is refused unread.
MAX_FILE_BYTES = 1 << 20


def read_toml(path: Path, what: str = "config") -> dict[str, Any]:
    """A TOML file's table, or a one-line :class:`ConfigError` naming the file.

    Only regular files up to :data:`MAX_FILE_BYTES` are read (a FIFO or a
    device given by mistake does not block); nesting too deep for the parser
    is refused like any other malformed file.
    """
    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; regular files ignore it.
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
        with os.fdopen(descriptor, "rb") as handle:
            info = os.fstat(handle.fileno())
            if not stat.S_ISREG(info.st_mode):
                raise ConfigError(f"{what}: {path}: not a regular file")
            if info.st_size > MAX_FILE_BYTES:
                raise ConfigError(f"{what}: {path}: larger than {MAX_FILE_BYTES} bytes")
            return tomllib.loads(handle.read(MAX_FILE_BYTES + 1).decode("utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"{what}: {path}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{what}: {path}: a directory, not a file") from None
    except OSError as error:
        raise ConfigError(f"{what}: {path}: cannot read ({error.strerror})") from None
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{what}: {path}: not valid TOML ({error})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{what}: {path}: not UTF-8 text") from None
    except RecursionError:
        raise ConfigError(f"{what}: {path}: not valid TOML (nested too deeply)") from None


def _where(layers: list[tuple[str, Mapping[str, Any]]], key: str) -> str:
    """The last layer that set ``key`` (``section.name...``), for the error message."""
    section, _, rest = key.partition(".")
    name = re.split(r"[.\[]", rest, maxsplit=1)[0]
    for where, layer in reversed(layers):
        table = layer.get(section)
        if isinstance(table, Mapping) and (not name or name in table):
            return where
    return ""


def _writable_directory(path: Path) -> str | None:
    """Why ``path`` cannot hold the gallery, or None: a folder there (or creatable) we can write."""
    probe = path
    while not probe.exists():
        if probe.parent == probe:
            return "no existing parent folder"
        probe = probe.parent
    if not probe.is_dir():
        return f"{probe} is not a folder" if probe != path else "is a file, not a folder"
    try:
        with tempfile.TemporaryFile(dir=probe):
            pass
    except OSError as error:
        where = "" if probe == path else f" (in {probe})"
        return f"is not writable{where}: {error.strerror or error}"
    return None


def _is_port(node: Path) -> bool:
    return stat.S_ISCHR(node.stat().st_mode)


def _check_paths(config: KioskConfig) -> None:
    """What the configuration names on disk: it must be usable, checked once at start."""
    inputs = config.input
    for i, port in enumerate(inputs.serial_ports):
        node = Path(port)
        if node.exists() and not _is_port(node):
            kind = "a folder" if node.is_dir() else "a regular file"
            raise ConfigError(f"config: input.serial_ports[{i}] = {port!r} is {kind}, not a port")
    kind, _, argument = inputs.source.partition(":")
    if kind == "replay":
        replay = Path(argument).expanduser()
        if not replay.is_file():
            why = "no such file" if not replay.exists() else "not a regular file"
            raise ConfigError(f"config: input.source = {inputs.source!r}: {why}")
    elif kind == "serial" and Path(argument).exists() and not _is_port(Path(argument)):
        raise ConfigError(f"config: input.source = {inputs.source!r} is not a serial port")
    gallery = config.gallery
    keeps_anything = gallery.keep_visitor_drawings or gallery.failed_visits_kept
    if gallery.directory and gallery.enabled and keeps_anything:
        unusable = _writable_directory(Path(gallery.directory).expanduser())
        if unusable is not None:
            raise ConfigError(f"config: gallery.directory = {gallery.directory!r} {unusable}")


def load_config(
    path: Path | None = None,
    overrides: Mapping[str, Any] | None = None,
    system_path: Path | None = None,
    *,
    check_paths: bool = True,
) -> KioskConfig:
    """The validated configuration: defaults < system file < ``path`` < ``overrides``.

    The system file (default :func:`system_config`) is read when it exists;
    ``path`` (``--config``) must exist. ``overrides`` come from command-line
    flags, as ``{"display.width": 800}`` or ``{"display": {"width": 800}}``.
    Types, ranges and meaning are checked by the schema; with
    ``check_paths`` the ports, files and folders the configuration names are
    checked too. Any problem raises :class:`~kiosk.settings.ConfigError`
    naming the file and the key, so the kiosk never starts half-configured.
    """
    system_path = system_config() if system_path is None else system_path
    layers: list[tuple[str, Mapping[str, Any]]] = []
    if system_path.is_file():
        layers.append((str(system_path), read_toml(system_path)))
    if path is not None:
        layers.append((str(path), read_toml(Path(path))))
    if overrides:
        layers.append(("command line", _nest_overrides(overrides)))
    merged = _merge(layers)
    try:
        config = convert(merged, KioskConfig)
    except SchemaError as error:
        raise config_error(error, _where(layers, error.key)) from None
    if check_paths:
        _check_paths(config)
    return config


def system_config(environ: Mapping[str, str] | None = None) -> Path:
    """The system layer: the service's credential copy when systemd hands one, else /etc's.

    The unit loads ``/etc/motion-doodles/config.toml`` (mode 0600, root's) with
    ``LoadCredential=config.toml:...``; the kiosk reads it from
    ``$CREDENTIALS_DIRECTORY``, so the file itself stays unreadable to others.
    """
    env = os.environ if environ is None else environ
    credentials = env.get("CREDENTIALS_DIRECTORY", "")
    if credentials:
        handed = Path(credentials) / "config.toml"
        if handed.is_file():
            return handed
    return SYSTEM_CONFIG


_HEADER = """\
# Motion Doodles: every configuration option, with its default.
#
# Layers, later ones winning: these defaults, /etc/motion-doodles/config.toml,
# the file given with --config, then command-line flags. Put only what you change
# in your own file. An unknown key, a wrong type, a value out of range or without
# meaning (an empty list, a folder that cannot be written) stops the kiosk at start
# with exit code 2 and a message naming the key.
#
# Generated from the settings schema (the msgspec Structs of kiosk.config,
# drivers.settings, kiosk.sketch.model and kiosk.doodle.model) by
# `python -m kiosk.config --write-defaults`; a test checks that it matches them."""


def default_toml() -> str:
    """``config/default.toml``: every section and key with its default and documentation."""
    lines = _HEADER.splitlines()
    for name in SECTIONS:
        cls = _section_type(name)
        doc = (cls.__doc__ or "").strip().splitlines()
        lines.append("")
        lines.append(f"[{name}]")
        if doc:
            lines.append(f"# {doc[0]}")
        for field in field_docs(cls):
            comment = " ".join(part for part in (field.description, field.bounds) if part)
            lines.append(f"# {comment}".rstrip())
            lines.append(f"{field.name} = {toml_value(field.default)}")
    return "\n".join(lines) + "\n"


def _section_type(name: str) -> type[msgspec.Struct]:
    section = getattr(KioskConfig(), name)
    assert isinstance(section, msgspec.Struct)
    return type(section)


#: The generated file, shipped as package data (``drivers.datafiles.package_data``).
DEFAULTS_FILE = "default.toml"


def main(argv: list[str] | None = None) -> int:
    """``python -m kiosk.config [--write-defaults]``: print or rewrite the defaults file."""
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
        print(f"wrote {path.resolve()}")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
