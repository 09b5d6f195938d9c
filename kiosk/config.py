"""The kiosk's configuration: typed sections, layered files, validation at start.

Layers, later ones winning: the defaults in the section dataclasses (which
``config/default.toml`` documents, key for key), then the system file
(``/etc/motion-doodles/config.toml`` when it exists), then ``--config FILE``,
then command-line flags. Everything is validated before the kiosk starts; a
problem raises :class:`~kiosk.settings.ConfigError` naming the key (exit 2).

Sections owned by pure modules (``doodle``) are defined there; the others here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from kiosk.doodle.model import DoodleSettings

__all__ = [
    "AnimationSettings",
    "DisplaySettings",
    "GallerySettings",
    "IdleSettings",
    "InputSettings",
    "KioskConfig",
    "LockdownSettings",
    "LoopSettings",
    "TabletSettings",
]


def _doc(doc: str, **more: Any) -> dict[str, Any]:
    return {"doc": doc, **more}


@dataclass(frozen=True)
class DisplaySettings:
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


@dataclass(frozen=True)
class LoopSettings:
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
    tip_threshold: float = field(
        default=0.02,
        metadata=_doc("Normalised pressure over which the tip is down.", range=(0.0, 1.0)),
    )
    pressure_gamma: float = field(
        default=1.0, metadata=_doc("Pressure curve exponent (1 is linear).", range=(0.1, 10.0))
    )


@dataclass(frozen=True)
class TabletSettings:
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
    fps: float = field(
        default=60.0, metadata=_doc("Animation frames per second.", range=(1.0, 240.0))
    )
    speed: float = field(default=1.0, metadata=_doc("Playback speed.", range=(0.1, 10.0)))
    loops: int = field(
        default=2, metadata=_doc("Times the animation plays on the play screen.", range=(1, 100))
    )


@dataclass(frozen=True)
class IdleSettings:
    warning_after: float = field(
        default=45.0,
        metadata=_doc("Seconds without input before the countdown shows.", range=(1.0, 3600.0)),
    )
    countdown: float = field(
        default=10.0,
        metadata=_doc("Seconds of countdown before returning to attract.", range=(1.0, 600.0)),
    )


@dataclass(frozen=True)
class GallerySettings:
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


@dataclass(frozen=True)
class LockdownSettings:
    pin: str = field(
        default="", metadata=_doc("PIN to quit after the hidden gesture; empty disables quitting.")
    )
    hide_cursor: bool = field(default=True, metadata=_doc("Hide the cursor while a pen is used."))


@dataclass(frozen=True)
class KioskConfig:
    """The whole configuration: one attribute per ``[section]``."""

    display: DisplaySettings = field(default_factory=DisplaySettings)
    loop: LoopSettings = field(default_factory=LoopSettings)
    input: InputSettings = field(default_factory=InputSettings)
    tablet: TabletSettings = field(default_factory=TabletSettings)
    doodle: DoodleSettings = field(default_factory=DoodleSettings)
    animation: AnimationSettings = field(default_factory=AnimationSettings)
    idle: IdleSettings = field(default_factory=IdleSettings)
    gallery: GallerySettings = field(default_factory=GallerySettings)
    lockdown: LockdownSettings = field(default_factory=LockdownSettings)
