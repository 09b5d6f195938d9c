"""What a motion doodle is read into: :class:`Segment` values, and :class:`DoodleSettings`.

Pure: numpy only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from kiosk import motions
from kiosk.settings import ConfigError

__all__ = ["DEFAULT_CONTROLLERS", "MOTION_TYPES", "DoodleSettings", "Segment"]

#: The motion types, from the table of motions (:data:`kiosk.motions.MOTIONS`).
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


def _meta(doc: str, low: float, high: float) -> dict[str, Any]:
    return {"doc": doc, "range": (low, high)}


@dataclass(frozen=True)
class DoodleSettings:
    """Thresholds of the doodle parser (section ``[doodle]`` of the configuration)."""

    jump_line_factor: float = field(
        default=1.0,
        metadata=_meta("Jump line height above the ground line, in standing heights H.", 0.1, 5.0),
    )
    ground_tolerance: float = field(
        default=0.08,
        metadata=_meta("A doodle point within this many H of the ground touches it.", 0.0, 1.0),
    )
    gallop_spacing: float = field(
        default=1.2,
        metadata=_meta(
            "Ground touches at least this many torso lengths apart make a gallop.", 0.1, 10.0
        ),
    )
    stand_tolerance: float = field(
        default=0.05,
        metadata=_meta("The pen held within this many H counts as held still.", 0.0, 1.0),
    )
    stand_min_time: float = field(
        default=0.4,
        metadata=_meta("Seconds the pen must be held still to make a stand.", 0.05, 10.0),
    )
    controllers: tuple[str, ...] = field(
        default=DEFAULT_CONTROLLERS,
        metadata={
            "doc": (
                "Controllers that read the doodle, in the order they are asked; names from "
                "the table of motions, kiosk.motions (stand sit jump gallop trot walk)."
            )
        },
    )
    sample_rate: float = field(
        default=200.0,
        metadata=_meta(
            "The doodle is resampled evenly in time at this rate, per second.", 20.0, 1000.0
        ),
    )
    smoothing: float = field(
        default=0.01,
        metadata=_meta(
            "Standard deviation in seconds of the Gaussian that smooths pen jitter away.", 0.0, 0.2
        ),
    )
    arc_min_height: float = field(
        default=0.12,
        metadata=_meta(
            "A dip or rise smaller than this many H does not split the doodle into arcs.", 0.01, 2.0
        ),
    )
    min_travel: float = field(
        default=0.1,
        metadata=_meta(
            "A piece moving less than this many H across and up is a fragment and is ignored.",
            0.0,
            2.0,
        ),
    )
    loop_min_area: float = field(
        default=0.02,
        metadata=_meta("A loop must enclose at least this many H squared to make a sit.", 0.0, 4.0),
    )
    loop_min_roundness: float = field(
        default=0.15,
        metadata=_meta(
            "A loop's 4 pi area / perimeter squared (1 for a circle) must reach this; "
            "thinner crossings are retraced lines, not loops.",
            0.0,
            1.0,
        ),
    )
    loop_resolution: float = field(
        default=0.04,
        metadata=_meta("Spacing in H of the points searched for self-crossings.", 0.005, 0.5),
    )
    contact_merge_time: float = field(
        default=0.05,
        metadata=_meta(
            "Ground touches less than this many seconds apart are one touch (a wavy contact).",
            0.0,
            1.0,
        ),
    )

    def __post_init__(self) -> None:
        # Checked here so that a configuration naming an unknown controller fails at start
        # (exit 2, naming the key) instead of when the first visitor doodles.
        if self.ground_tolerance >= self.jump_line_factor:
            raise ConfigError(
                "config: doodle.ground_tolerance must be below doodle.jump_line_factor "
                "(the ground band would reach over the jump line)"
            )
        unknown = [name for name in self.controllers if motions.motion(name) is None]
        if unknown:
            known = " ".join(motions.names())
            raise ConfigError(
                f"config: doodle.controllers names unknown controller {unknown[0]!r} "
                f"(known: {known})"
            )
