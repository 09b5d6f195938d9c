"""What walk, trot and gallop share: a run of arcs of one kind, and the data collected on it.

Not a controller itself (the registry does not list it).
"""

from __future__ import annotations

from collections.abc import Callable

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.controllers.base import arc_record, run_of, segment_from_pieces
from kiosk.doodle.model import Segment
from kiosk.doodle.pieces import AnalysedDoodle

__all__ = ["GaitController", "gait_segment"]


def gait_segment(
    kind: str,
    doodle: AnalysedDoodle,
    start: int,
    context: DoodleContext,
    belongs: Callable[[int], bool],
    with_footholds: bool,
) -> tuple[Segment, int]:
    """The segment of the run of pieces from ``start`` that ``belongs`` accepts.

    ``extra`` gets ``arcs`` (one :func:`arc_record` per arc), ``steps`` and
    ``max_height``; footholds are the ground contacts the run overlaps.
    """
    end = run_of(doodle, start, belongs)
    pieces = doodle.pieces[start:end]
    arcs = [arc_record(doodle, p) for p in pieces]
    footholds: tuple[float, ...] = ()
    if with_footholds:
        # A touch that ends just before the run (the pen stood on the ground, then a hold
        # ended a little after it rose) is where the feet start from.
        margin = round(context.settings.contact_merge_time * context.settings.sample_rate)
        first = max(0, pieces[0].start - margin)
        footholds = tuple(c.x for c in doodle.contacts_between(first, pieces[-1].end + margin))
    segment = segment_from_pieces(
        kind,
        doodle,
        pieces,
        context,
        footholds=footholds,
        extra={
            "arcs": arcs,
            "steps": len(pieces),
            "max_height": max(p.apex_height for p in pieces),
        },
    )
    return segment, end


class GaitController:
    """A gait read as a run of arcs: a subclass says which pieces it takes (:meth:`takes`).

    ``with_footholds`` says whether the segment lists its ground touches.
    """

    name = ""
    with_footholds = True

    def takes(self, doodle: AnalysedDoodle, index: int, context: DoodleContext) -> bool:
        raise NotImplementedError

    def recognises(self, doodle: AnalysedDoodle, start: int, context: DoodleContext) -> bool:
        return self.takes(doodle, start, context)

    def consume(
        self, doodle: AnalysedDoodle, start: int, context: DoodleContext
    ) -> tuple[Segment, int]:
        return gait_segment(
            self.name,
            doodle,
            start,
            context,
            lambda i: self.takes(doodle, i, context),
            with_footholds=self.with_footholds,
        )
