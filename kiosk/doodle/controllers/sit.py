"""The sit controller: a loop (the pen path crossing itself around an enclosed area)."""

from __future__ import annotations

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.controllers.base import segment_from_pieces
from kiosk.doodle.model import Segment
from kiosk.doodle.pieces import AnalysedDoodle

__all__ = ["CONTROLLER", "SitController"]


class SitController:
    name = "sit"

    def recognises(self, doodle: AnalysedDoodle, start: int, context: DoodleContext) -> bool:
        return doodle.pieces[start].kind == "loop"

    def consume(
        self, doodle: AnalysedDoodle, start: int, context: DoodleContext
    ) -> tuple[Segment, int]:
        # Loops drawn one after another are one longer sit.
        end = start + 1
        while end < len(doodle.pieces) and doodle.pieces[end].kind == "loop":
            end += 1
        loops = doodle.pieces[start:end]
        segment = segment_from_pieces(
            self.name,
            doodle,
            loops,
            context,
            direction=0.0,
            extra={
                "loops": len(loops),
                "centre": loops[0].centre,
                "area": sum(p.area for p in loops),
            },
        )
        return segment, end


CONTROLLER = SitController()
