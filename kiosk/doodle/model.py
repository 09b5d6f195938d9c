"""What a motion doodle is read into: :class:`Segment` values, and :class:`DoodleSettings`.

Pure: numpy, and msgspec for the settings' declaration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Annotated, Any

import msgspec
import numpy as np
from msgspec import Meta

from kiosk import motions

__all__ = ["DEFAULT_CONTROLLERS", "MOTION_TYPES", "DoodleSettings", "Segment"]

#: The motion types of the contract (``docs/contract.md``), from the table of motions
#: (:data:`kiosk.motions.MOTIONS`).
MOTION_TYPES: tuple[str, ...] = motions.names()

#: The order controllers are asked by default: the table's (the most specific shapes first).
DEFAULT_CONTROLLERS: tuple[str, ...] = motions.names()


@dataclass(frozen=True, eq=False)
class Segment:
    """One recognised piece of the doodle, played by one controller.

    Times are seconds from the doodle's first sample; x in drawing pixels.
    ``apex_height`` (pixels above the ground line) and ``apex_x`` are set for
    ``jump``; ``footholds`` (x of each ground touch) for ``trot`` and
    ``gallop`` (and may be set for others). ``path`` is the ``(N, 2) float``
    part of the doodle the segment consumed and ``path_times`` its ``(N,)``
    times, for controllers that follow the drawn curve. ``direction`` is +1
    for a segment drawn toward +x, -1 toward -x.
    """

    type: str
    t_start: float
    t_end: float
    x_start: float
    x_end: float
    apex_height: float | None = None
    apex_x: float | None = None
    footholds: tuple[float, ...] = ()
    path: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    path_times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    direction: float = 1.0
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start

    def to_json(self) -> dict[str, Any]:
        """The segment object of ``interpret --json``."""
        out: dict[str, Any] = {
            "type": self.type,
            "t_start": float(self.t_start),
            "t_end": float(self.t_end),
            "x_start": float(self.x_start),
            "x_end": float(self.x_end),
        }
        if self.type == "jump" and self.apex_height is not None:
            out["apex_height"] = float(self.apex_height)
            out["apex_x"] = float(self.apex_x if self.apex_x is not None else self.x_start)
        if motions.footholds(self.type):
            out["footholds"] = [float(x) for x in self.footholds]
        return out


def _number(low: float, high: float, description: str) -> Meta:
    return Meta(ge=low, le=high, description=description)


class DoodleSettings(msgspec.Struct, frozen=True, kw_only=True, forbid_unknown_fields=True):
    """Thresholds of the doodle parser (section ``[doodle]`` of the configuration).

    Each field's type carries its range and description (see ``drivers.schema``);
    a TOML table is checked against them by ``kiosk.settings``.
    """

    jump_line_factor: Annotated[
        float,
        _number(0.1, 5.0, "Jump line height above the ground line, in standing heights H."),
    ] = 1.0
    ground_tolerance: Annotated[
        float, _number(0.0, 1.0, "A doodle point within this many H of the ground touches it.")
    ] = 0.08
    gallop_spacing: Annotated[
        float,
        _number(0.1, 10.0, "Ground touches at least this many torso lengths apart make a gallop."),
    ] = 1.2
    stand_tolerance: Annotated[
        float, _number(0.0, 1.0, "The pen held within this many H counts as held still.")
    ] = 0.05
    stand_min_time: Annotated[
        float, _number(0.05, 10.0, "Seconds the pen must be held still to make a stand.")
    ] = 0.4
    controllers: Annotated[
        tuple[str, ...],
        Meta(
            description=(
                "Controllers that read the doodle, in the order they are asked; names from "
                "the table of motions, kiosk.motions (stand sit jump gallop trot walk), "
                "each at most once."
            )
        ),
    ] = DEFAULT_CONTROLLERS
    sample_rate: Annotated[
        float,
        _number(20.0, 1000.0, "The doodle is resampled evenly in time at this rate, per second."),
    ] = 200.0
    smoothing: Annotated[
        float,
        _number(
            0.0, 0.2, "Standard deviation in seconds of the Gaussian that smooths pen jitter away."
        ),
    ] = 0.01
    arc_min_height: Annotated[
        float,
        _number(
            0.01, 2.0, "A dip or rise smaller than this many H does not split the doodle into arcs."
        ),
    ] = 0.12
    min_travel: Annotated[
        float,
        _number(
            0.0,
            2.0,
            "A piece moving less than this many H across and up is a fragment and is ignored.",
        ),
    ] = 0.1
    loop_min_area: Annotated[
        float,
        _number(0.0, 4.0, "A loop must enclose at least this many H squared to make a sit."),
    ] = 0.02
    loop_min_roundness: Annotated[
        float,
        _number(
            0.0,
            1.0,
            "A loop's 4 pi area / perimeter squared (1 for a circle) must reach this; "
            "thinner crossings are retraced lines, not loops.",
        ),
    ] = 0.15
    loop_resolution: Annotated[
        float, _number(0.005, 0.5, "Spacing in H of the points searched for self-crossings.")
    ] = 0.04
    contact_merge_time: Annotated[
        float,
        _number(
            0.0,
            1.0,
            "Ground touches less than this many seconds apart are one touch (a wavy contact).",
        ),
    ] = 0.05

    def __post_init__(self) -> None:
        # Checked here so that a configuration naming an unknown controller fails at start
        # (exit 2, naming the key) instead of when the first visitor doodles. A message
        # starts with the field's name (see drivers.schema).
        if self.ground_tolerance >= self.jump_line_factor:
            raise ValueError(
                "ground_tolerance: must be below jump_line_factor "
                "(the ground band would reach over the jump line)"
            )
        if not self.controllers:
            raise ValueError("controllers: must name at least one controller")
        known = " ".join(motions.names())
        for i, name in enumerate(self.controllers):
            if motions.motion(name) is None:
                raise ValueError(f"controllers[{i}]: unknown controller {name!r} (known: {known})")
            if name in self.controllers[:i]:
                raise ValueError(f"controllers[{i}]: {name!r} is named twice")
