"""The jump controller: an arc from the ground that rises above the jump line and comes down.

The segment's ``apex_height`` (pixels above the ground line) and ``apex_x``
are those of the arc's top; ``footholds`` the take-off and landing touches
that lie on the ground; ``extra`` holds ``time_up`` and ``time_down`` (seconds
from take-off to the top and from the top to landing), ``takeoff_x``,
``landing_x`` and the arc record.
"""

from __future__ import annotations

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.controllers.base import arc_record, segment_from_pieces
from kiosk.doodle.model import Segment
from kiosk.doodle.pieces import AnalysedDoodle

__all__ = ["CONTROLLER", "JumpController"]


class JumpController:
    name = "jump"

    def recognises(self, doodle: AnalysedDoodle, start: int, context: DoodleContext) -> bool:
        piece = doodle.pieces[start]
        line = context.jump_height
        return (
            piece.kind == "arc"
            and not piece.fragment
            and piece.apex_height > line
            and piece.start_height < line
            and piece.end_height < line
        )

    def consume(
        self, doodle: AnalysedDoodle, start: int, context: DoodleContext
    ) -> tuple[Segment, int]:
        piece = doodle.pieces[start]
        touches = doodle.contacts_between(piece.start, piece.end)
        footholds = tuple(
            c.x for c in touches if c.start <= piece.start <= c.end or c.start <= piece.end <= c.end
        )
        record = arc_record(doodle, piece)
        segment = segment_from_pieces(
            self.name,
            doodle,
            [piece],
            context,
            apex_height=piece.apex_height,
            apex_x=doodle.x(piece.apex),
            footholds=footholds,
            extra={
                "time_up": record["t_apex"] - record["t_start"],
                "time_down": record["t_end"] - record["t_apex"],
                "takeoff_x": record["x_start"],
                "landing_x": record["x_end"],
                "arcs": [record],
            },
        )
        return segment, start + 1


CONTROLLER = JumpController()
