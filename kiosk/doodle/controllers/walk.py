"""The walk controller: up-and-down arcs between the ground band and the jump line.

The arcs land in the air (their low points stay above the ground band); a
flat line drawn in that band walks too.
"""

from __future__ import annotations

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.controllers.base import is_walk_arc
from kiosk.doodle.controllers.gaits import gait_segment
from kiosk.doodle.model import Segment
from kiosk.doodle.pieces import AnalysedDoodle

__all__ = ["CONTROLLER", "WalkController"]


class WalkController:
    name = "walk"

    def recognises(self, doodle: AnalysedDoodle, start: int, context: DoodleContext) -> bool:
        return is_walk_arc(doodle.pieces[start], context)

    def consume(
        self, doodle: AnalysedDoodle, start: int, context: DoodleContext
    ) -> tuple[Segment, int]:
        return gait_segment(
            self.name,
            doodle,
            start,
            context,
            lambda i: is_walk_arc(doodle.pieces[i], context),
            with_footholds=False,
        )


CONTROLLER = WalkController()
