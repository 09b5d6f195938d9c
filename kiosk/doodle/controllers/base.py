"""The controller interface, and helpers controllers share to build their segments.

A controller is asked, piece by piece, whether it recognises the start of
the rest of the doodle (:meth:`Controller.recognises`); the first that does
consumes as many pieces as it can continue over (:meth:`Controller.consume`)
and returns its :class:`~kiosk.doodle.model.Segment` with the data it
collected (heights, where and when they are reached, ground touches).
Animating the segment is not a controller's job here: animators map
``Segment.type`` to their own code.

Pure; controllers never keep state between doodles.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.model import Segment
from kiosk.doodle.pieces import AnalysedDoodle, Piece

__all__ = [
    "Controller",
    "arc_record",
    "comes_down_for_takeoff",
    "is_ground_arc",
    "is_walk_arc",
    "resolved_stride",
    "run_of",
    "segment_from_pieces",
    "stays_below_jump_line",
]


@runtime_checkable
class Controller(Protocol):
    """Recognises and consumes one kind of motion in an :class:`AnalysedDoodle`.

    ``start`` is an index into ``doodle.pieces``.
    """

    @property
    def name(self) -> str:
        """The segment type this controller makes (and its name in the registry)."""
        ...

    def recognises(self, doodle: AnalysedDoodle, start: int, context: DoodleContext) -> bool:
        """Whether the piece at ``start`` begins this motion."""
        ...

    def consume(
        self, doodle: AnalysedDoodle, start: int, context: DoodleContext
    ) -> tuple[Segment, int]:
        """The segment made from pieces ``start`` onward, and the index of the first piece left.

        Only called when :meth:`recognises` said yes; the returned index is
        greater than ``start``.
        """
        ...


def arc_record(doodle: AnalysedDoodle, piece: Piece) -> dict[str, float]:
    """The report's data of one arc: its top, where and when it is reached, its ends."""
    return {
        "t_start": doodle.time(piece.start),
        "t_apex": doodle.time(piece.apex),
        "t_end": doodle.time(piece.end),
        "x_start": doodle.x(piece.start),
        "x_apex": doodle.x(piece.apex),
        "x_end": doodle.x(piece.end),
        "height": piece.apex_height,
    }


def segment_from_pieces(
    kind: str,
    doodle: AnalysedDoodle,
    pieces: Sequence[Piece],
    context: DoodleContext,
    **fields: Any,
) -> Segment:
    """A segment covering ``pieces`` (consecutive): times, x, path and direction filled in.

    ``direction`` is that of the pieces' overall travel; 0.0 when they do not
    travel (the interpreter settles it from the neighbouring segments).
    """
    first, last = pieces[0].start, pieces[-1].end
    x_start, x_end = doodle.x(first), doodle.x(last)
    dx = x_end - x_start
    direction = 0.0 if abs(dx) < context.min_travel else (1.0 if dx > 0 else -1.0)
    path = doodle.path
    fields.setdefault("extra", {})
    return Segment(
        type=kind,
        t_start=doodle.time(first),
        t_end=doodle.time(last),
        x_start=x_start,
        x_end=x_end,
        path=path.points[first : last + 1].copy(),
        path_times=path.times[first : last + 1].copy(),
        direction=fields.pop("direction", direction),
        **fields,
    )


def stays_below_jump_line(piece: Piece, context: DoodleContext) -> bool:
    return piece.apex_height <= context.jump_height


def is_ground_arc(piece: Piece, context: DoodleContext) -> bool:
    """An arc that comes down onto the ground without crossing the jump line (trot, gallop)."""
    return (
        piece.kind == "arc"
        and not piece.fragment
        and piece.landing == "ground"
        and stays_below_jump_line(piece, context)
    )


def comes_down_for_takeoff(doodle: AnalysedDoodle, index: int, context: DoodleContext) -> bool:
    """An arc from the walk band down onto the ground right before a jump's take-off.

    A trot or gallop arc starts and ends on the ground; this one starts in the
    air, after a walk arc, and only comes down so that the jump can start from
    the ground: it is the walk's last step, not a one-bump trot.
    """
    pieces = doodle.pieces
    if not 0 < index < len(pieces) - 1:
        return False
    piece, before, after = pieces[index], pieces[index - 1], pieces[index + 1]
    return (
        is_ground_arc(piece, context)
        and piece.start_height > context.ground_band
        and piece.end_height <= context.ground_band
        and is_walk_arc(before, context)
        and after.kind == "arc"
        and after.apex_height > context.jump_height
        and after.start_height <= context.ground_band
    )


def is_walk_arc(piece: Piece, context: DoodleContext) -> bool:
    """An arc (or a flat run) between the ground band and the jump line that lands in the air.

    A flat run (no rise or dip of ``arc_min_height``) reads as walking too,
    unless it is above the jump line.
    """
    return (
        piece.kind == "arc"
        and not piece.fragment
        and piece.landing != "ground"
        and stays_below_jump_line(piece, context)
    )


def resolved_stride(doodle: AnalysedDoodle, index: int, context: DoodleContext) -> float:
    """The stride of ground arc ``index``; one that touches the ground at one end only
    takes that of its nearest neighbour in the same run of ground arcs (or its own width).
    """
    pieces = doodle.pieces
    own = pieces[index].stride
    if own is not None:
        return own
    for step in (1, -1):
        other = index + step
        while 0 <= other < len(pieces) and is_ground_arc(pieces[other], context):
            stride = pieces[other].stride
            if stride is not None:
                return stride
            other += step
    piece = pieces[index]
    return abs(doodle.x(piece.end) - doodle.x(piece.start))


def run_of(
    doodle: AnalysedDoodle,
    start: int,
    belongs: Any,
) -> int:
    """Index after the run of pieces from ``start`` for which ``belongs(index)`` holds and
    that keep going the same way across."""
    pieces = doodle.pieces
    heading = pieces[start].direction
    index = start + 1
    while index < len(pieces) and belongs(index):
        piece = pieces[index]
        if heading != 0 and piece.direction not in (0, heading):
            break
        heading = heading or piece.direction
        index += 1
    return index
