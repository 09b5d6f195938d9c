"""The walk controller: up-and-down arcs between the ground band and the jump line.

The arcs land in the air (their low points stay above the ground band); a
flat line drawn in that band walks too, and so does the last arc of a walk that comes
down onto the ground for a jump's take-off.
"""

from __future__ import annotations

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.controllers.base import comes_down_for_takeoff, is_walk_arc
from kiosk.doodle.controllers.gaits import GaitController
from kiosk.doodle.pieces import AnalysedDoodle

__all__ = ["CONTROLLER", "WalkController"]


class WalkController(GaitController):
    name = "walk"
    with_footholds = False

    def takes(self, doodle: AnalysedDoodle, index: int, context: DoodleContext) -> bool:
        return is_walk_arc(doodle.pieces[index], context) or comes_down_for_takeoff(
            doodle, index, context
        )


CONTROLLER = WalkController()
