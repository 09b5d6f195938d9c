"""The gallop controller: like trot, with ground touches far apart.

Consecutive touches at least ``gallop_spacing`` torso lengths apart; the
segment's ``footholds`` are the x of each ground touch it covers.
"""

from __future__ import annotations

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.controllers.base import (
    comes_down_for_takeoff,
    is_ground_arc,
    resolved_stride,
)
from kiosk.doodle.controllers.gaits import GaitController
from kiosk.doodle.pieces import AnalysedDoodle

__all__ = ["CONTROLLER", "GallopController"]


class GallopController(GaitController):
    name = "gallop"

    def takes(self, doodle: AnalysedDoodle, index: int, context: DoodleContext) -> bool:
        return (
            is_ground_arc(doodle.pieces[index], context)
            and not comes_down_for_takeoff(doodle, index, context)
            and resolved_stride(doodle, index, context) >= context.gallop_stride
        )


CONTROLLER = GallopController()
