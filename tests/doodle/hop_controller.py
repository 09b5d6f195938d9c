"""A controller defined outside the package, to show a new motion is one module (test only)."""

from __future__ import annotations

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.controllers.base import segment_from_pieces
from kiosk.doodle.model import Segment
from kiosk.doodle.pieces import AnalysedDoodle


class HopController:
    """A hop: a ground arc whose top is between half the jump line and the jump line."""

    name = "hop"

    def recognises(self, doodle: AnalysedDoodle, start: int, context: DoodleContext) -> bool:
        piece = doodle.pieces[start]
        return (
            piece.kind == "arc"
            and piece.landing == "ground"
            and context.jump_height / 2 < piece.apex_height <= context.jump_height
        )

    def consume(
        self, doodle: AnalysedDoodle, start: int, context: DoodleContext
    ) -> tuple[Segment, int]:
        piece = doodle.pieces[start]
        segment = segment_from_pieces(
            self.name, doodle, [piece], context, apex_height=piece.apex_height
        )
        return segment, start + 1


CONTROLLER = HopController()
