"""The pen-input settings: sections ``[input]`` and ``[tablet]`` of the kiosk's configuration.

Declared here, beside the drivers that read them (:mod:`drivers.hotplug`,
:mod:`drivers.mapping`), so the drivers take typed settings without importing
``kiosk``; ``kiosk.config`` puts them into the whole configuration. Each field
carries its type, range and description (:mod:`drivers.schema`); rules of
meaning are checked in ``__post_init__``. Whether a named port or file exists
is checked at start by ``kiosk.config`` (this module touches no file).
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Literal

from msgspec import Meta

from drivers.schema import Section, check_unique
from drivers.selection import DEFAULT_PREFERENCE

__all__ = ["DEVICE_KINDS", "InputSettings", "TabletSettings"]

#: The device kinds ``input.preference`` may name.
DEVICE_KINDS: tuple[str, ...] = DEFAULT_PREFERENCE

_SOURCE = re.compile(r"^(auto|mouse|hid|evdev:.+|serial:.+|replay:.+)$")


class InputSettings(Section, frozen=True, kw_only=True):
    """Which pen device is used and how its readings become samples."""

    source: Annotated[
        str, Meta(description="auto, mouse, hid, evdev:PATH, serial:PORT or replay:FILE.")
    ] = "auto"
    preference: Annotated[
        tuple[str, ...], Meta(description="Order in which auto picks a device kind.")
    ] = DEFAULT_PREFERENCE
    hid_backend: Annotated[
        Literal["hidraw", "libusb"],
        Meta(
            description=(
                "Linux HID access: hidraw keeps the kernel driver bound; libusb detaches it."
            )
        ),
    ] = "hidraw"
    serial_ports: Annotated[
        tuple[str, ...],
        Meta(description="Serial ports to probe for ISDV4 / Protocol IV digitizers."),
    ] = ()
    hotplug_interval: Annotated[
        float, Meta(ge=0.1, le=10.0, description="Seconds between device re-scans.")
    ] = 0.5
    hotplug_upgrade_interval: Annotated[
        float,
        Meta(
            ge=0.0,
            le=60.0,
            description=(
                "Seconds between looks for a better-ranked tablet while one is in use (0: never)."
            ),
        ),
    ] = 3.0
    tip_threshold: Annotated[
        float, Meta(ge=0.0, le=1.0, description="Normalised pressure over which the tip is down.")
    ] = 0.02
    pressure_gamma: Annotated[
        float, Meta(ge=0.1, le=10.0, description="Pressure curve exponent (1 is linear).")
    ] = 1.0

    def __post_init__(self) -> None:
        if not _SOURCE.match(self.source):
            raise ValueError(
                f"source: {self.source!r} is not one of auto, mouse, hid, evdev:PATH, "
                "serial:PORT, replay:FILE"
            )
        check_unique("preference", self.preference, DEVICE_KINDS)
        for i, port in enumerate(self.serial_ports):
            if not port.strip():
                raise ValueError(f"serial_ports[{i}]: must name a port, not be empty")
        if len(set(self.serial_ports)) != len(self.serial_ports):
            raise ValueError("serial_ports: a port is named twice")


class TabletSettings(Section, frozen=True, kw_only=True):
    """How the tablet's surface maps onto the screen."""

    area: Annotated[
        tuple[float, ...],
        Meta(description="Active tablet area as fractions: left, top, right, bottom."),
    ] = (0.0, 0.0, 1.0, 1.0)
    rotation: Annotated[
        Literal[0, 90, 180, 270],
        Meta(description="Tablet rotation in degrees (180 for left-handed)."),
    ] = 0
    keep_aspect: Annotated[bool, Meta(description="Keep the aspect ratio when mapping.")] = True

    def __post_init__(self) -> None:
        area = self.area
        if len(area) != 4:
            raise ValueError("area: must be four numbers: left, top, right, bottom")
        if not all(math.isfinite(v) and 0.0 <= v <= 1.0 for v in area):
            raise ValueError("area: values must be fractions between 0 and 1")
        left, top, right, bottom = area
        if not (left < right and top < bottom):
            raise ValueError("area: must have left < right and top < bottom")
