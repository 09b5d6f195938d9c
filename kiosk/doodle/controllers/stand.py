"""The stand controller: the pen held nearly still; the animal stands that long."""

from __future__ import annotations

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.controllers.base import segment_from_pieces
from kiosk.doodle.model import Segment
from kiosk.doodle.pieces import AnalysedDoodle

__all__ = ["CONTROLLER", "StandController"]


class StandController:
    name = "stand"

    def recognises(self, doodle: AnalysedDoodle, start: int, context: DoodleContext) -> bool:
        return doodle.pieces[start].kind == "hold"

    def consume(
        self, doodle: AnalysedDoodle, start: int, context: DoodleContext
    ) -> tuple[Segment, int]:
        piece = doodle.pieces[start]
        held = doodle.path.points[piece.start : piece.end + 1]
        x, y = (float(v) for v in held.mean(axis=0))
        segment = segment_from_pieces(
            self.name, doodle, [piece], context, direction=0.0, extra={"x": x, "y": y}
        )
        return segment, start + 1


CONTROLLER = StandController()
