"""Read a motion doodle into the queue of segments the animal plays, one controller each.

:func:`interpret` is the whole doodle, finished: it raises
:class:`~kiosk.errors.UnusableInput` for an empty doodle, a single tap, NaN
coordinates or a doodle entirely off the drawing surface, and
:class:`~kiosk.errors.NotInterpretable` (the reason :data:`NO_MOTION`, whose
English sentence is :data:`HINT`) when no controller recognises any of it.

:func:`interpret_partial` and :class:`DoodleInterpreter` are for the kiosk
while the visitor draws: they never raise for what is drawn, and say which
segments are recognised so far and whether the last may still grow.

The parse, following the report: each controller in the configured order is
asked whether it recognises the start of the rest of the doodle; the first
that does consumes what it can and its segment joins the queue; then all are
asked about the rest. A controller continues only over pieces no controller
before it in the order recognises. A piece nobody recognises is left out (the animal
holds its pose there); pieces too small to mean anything are ignored.

A segment shorter than :data:`MIN_SEGMENT` (a leftover: a few samples after a
loop) joins its neighbour. Segments come in time order and do not overlap;
each has direction +1.0 or -1.0 (a segment that does not travel keeps the
direction of the one before, the first such keeps the character's).

Pure: no clock, no files.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from kiosk.doodle.context import DoodleContext, GroundedCharacter
from kiosk.doodle.controllers.base import Controller
from kiosk.doodle.model import DoodleSettings, Segment
from kiosk.doodle.pieces import AnalysedDoodle, Piece, analyse
from kiosk.doodle.registry import load_controllers
from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.reasons import Reason
from kiosk.strokes import Stroke

__all__ = [
    "HINT",
    "NO_MOTION",
    "DoodleInterpreter",
    "PartialInterpretation",
    "Reading",
    "interpret",
    "interpret_partial",
    "read",
]

#: What the visitor is told when the doodle matches no controller (the screens translate it).
NO_MOTION = Reason.of("no_motion")
#: Its English sentence, as the command line prints it.
HINT = NO_MOTION.english

_DEFAULT_SETTINGS = DoodleSettings()


@dataclass(frozen=True, eq=False)
class Reading:
    """Everything the parse found: the queue, the pieces left out, and the analysed doodle."""

    segments: tuple[Segment, ...]
    unmatched: tuple[Piece, ...]
    doodle: AnalysedDoodle
    #: Whether the last segment was made from the doodle's last piece.
    reaches_end: bool


@dataclass(frozen=True, eq=False)
class PartialInterpretation:
    """What the kiosk shows while the visitor draws.

    ``segments`` recognised so far; ``last_may_grow`` True when the last one
    ends where the doodle ends so far, so more drawing may lengthen or change
    it; ``unmatched`` the (t_start, t_end) of drawn stretches no controller
    recognised; ``hint`` :data:`NO_MOTION` when something was drawn but nothing
    recognised; ``problem`` the one-line reason when the doodle cannot be
    read at all yet (empty, a tap, off the surface).
    """

    segments: tuple[Segment, ...] = ()
    last_may_grow: bool = False
    unmatched: tuple[tuple[float, float], ...] = ()
    hint: Reason | None = None
    problem: str | None = None

    def __iter__(self) -> Iterator[Segment]:
        """The segments, so that ``list(interpret_partial(...))`` is the segments so far."""
        return iter(self.segments)

    def __len__(self) -> int:
        return len(self.segments)


def parse(
    doodle: AnalysedDoodle, context: DoodleContext, controllers: Sequence[Controller]
) -> Reading:
    """Run ``controllers`` over the pieces of ``doodle`` (see the module docstring)."""
    pieces = doodle.pieces
    segments: list[Segment] = []
    unmatched: list[Piece] = []
    index = 0
    reaches_end = False
    unmatched_since = False
    while index < len(pieces):
        for position, controller in enumerate(controllers):
            if controller.recognises(doodle, index, context):
                segment, following = controller.consume(doodle, index, context)
                if following <= index:
                    raise RuntimeError(f"controller {controller.name} consumed nothing")
                # A controller asked earlier gets the pieces it recognises, even in the middle
                # of another's run: that is what the configured order means.
                earlier = controllers[:position]
                for claimed in range(index + 1, following):
                    if any(c.recognises(doodle, claimed, context) for c in earlier):
                        shorter = replace(doodle, pieces=pieces[:claimed])
                        segment, following = controller.consume(shorter, index, context)
                        break
                _append(segments, segment, merge=not unmatched_since)
                unmatched_since = False
                index = following
                reaches_end = index >= len(pieces)
                break
        else:
            if not pieces[index].fragment:
                unmatched.append(pieces[index])
                unmatched_since = True
            index += 1
            reaches_end = reaches_end and pieces[index - 1].fragment
    segments = _absorb_leftovers(segments)
    return Reading(
        tuple(_settle_directions(segments, context.facing)),
        tuple(unmatched),
        doodle,
        reaches_end and bool(segments),
    )


#: Segment types that, one right after the other, are one longer segment.
_MERGING = ("stand", "sit")


def _append(segments: list[Segment], segment: Segment, merge: bool) -> None:
    """Append ``segment``, or lengthen the last one when both stand (or both sit) with only
    fragments between them."""
    last = segments[-1] if segments else None
    if not (merge and last is not None and last.type == segment.type in _MERGING):
        segments.append(segment)
        return
    segments[-1] = replace(
        last,
        t_end=segment.t_end,
        x_end=segment.x_end,
        path=np.concatenate([last.path, segment.path]),
        path_times=np.concatenate([last.path_times, segment.path_times]),
    )


#: Seconds: a segment shorter than this is a leftover (a few samples after a loop, the
#: tail of a stroke), not a motion of its own; it joins the segment before it (or after).
MIN_SEGMENT = 0.2

_MOVING = ("walk", "trot", "gallop")


def _absorb_leftovers(segments: list[Segment]) -> list[Segment]:
    """Segments with every leftover shorter than :data:`MIN_SEGMENT` joined to a neighbour.

    The neighbour keeps its type and takes the leftover's time (and, for a
    gait, its travel), so the sitting cat does not jump up for a 0.1 s
    "walk" left after its loop.
    """
    if len(segments) < 2:
        return segments
    out = list(segments)
    index = 0
    while index < len(out) and len(out) > 1:
        short = out[index]
        if short.duration >= MIN_SEGMENT:
            index += 1
            continue
        if index > 0:
            before = out[index - 1]
            out[index - 1] = replace(
                before,
                t_end=short.t_end,
                x_end=short.x_end if before.type in _MOVING else before.x_end,
                path=np.concatenate([before.path, short.path]),
                path_times=np.concatenate([before.path_times, short.path_times]),
            )
        else:
            after = out[1]
            out[1] = replace(
                after,
                t_start=short.t_start,
                x_start=short.x_start if after.type in _MOVING else after.x_start,
                path=np.concatenate([short.path, after.path]),
                path_times=np.concatenate([short.path_times, after.path_times]),
            )
        del out[index]
    return out


def _settle_directions(segments: list[Segment], facing: float) -> list[Segment]:
    """Give segments that do not travel the direction of the one before (or ``facing``)."""
    out = []
    heading = facing
    for segment in segments:
        if segment.direction in (1.0, -1.0):
            heading = segment.direction
        else:
            segment = replace(segment, direction=heading)
        out.append(segment)
    return out


def read(
    doodle: Sequence[Stroke],
    character: GroundedCharacter,
    settings: DoodleSettings = _DEFAULT_SETTINGS,
    *,
    surface: tuple[float, float] | None = None,
) -> Reading:
    """The full :class:`Reading` of ``doodle``; raises ``UnusableInput`` like :func:`interpret`."""
    context = DoodleContext.from_character(character, settings)
    analysed = analyse(doodle, context, surface)
    return parse(analysed, context, load_controllers(settings.controllers))


def interpret(
    doodle: Sequence[Stroke],
    character: GroundedCharacter,
    settings: DoodleSettings = _DEFAULT_SETTINGS,
    *,
    surface: tuple[float, float] | None = None,
) -> list[Segment]:
    """The queue of segments of the finished ``doodle`` drawn for ``character``.

    ``surface`` (width, height), when given, rejects a doodle drawn entirely
    off the drawing surface. Only ``ground_y``, ``standing_height``,
    ``torso_length`` and ``direction`` of the character are used.
    """
    reading = read(doodle, character, settings, surface=surface)
    if not reading.segments:
        raise NotInterpretable(NO_MOTION)
    return list(reading.segments)


def interpret_partial(
    doodle: Sequence[Stroke],
    character: GroundedCharacter,
    settings: DoodleSettings = _DEFAULT_SETTINGS,
    *,
    surface: tuple[float, float] | None = None,
    finished: bool = False,
) -> PartialInterpretation:
    """The segments recognised in what is drawn so far; never raises for the drawing.

    ``finished`` says the visitor is done, so the last segment cannot grow.
    """
    try:
        reading = read(doodle, character, settings, surface=surface)
    except UnusableInput as problem:
        return PartialInterpretation(problem=problem.message)
    unmatched = tuple(
        (reading.doodle.time(p.start), reading.doodle.time(p.end)) for p in reading.unmatched
    )
    return PartialInterpretation(
        segments=reading.segments,
        last_may_grow=reading.reaches_end and not finished,
        unmatched=unmatched,
        hint=NO_MOTION if not reading.segments else None,
    )


@dataclass
class DoodleInterpreter:
    """Collects the doodle as the pen draws it and reads it on demand, for the kiosk.

    Feed it with :meth:`begin_stroke`, :meth:`add_points` and
    :meth:`end_stroke`; :meth:`reading` re-reads only when points were added
    since the last call. Times are the pen's own (any origin).
    """

    character: GroundedCharacter
    settings: DoodleSettings = field(default_factory=DoodleSettings)
    surface: tuple[float, float] | None = None
    _strokes: list[Stroke] = field(default_factory=list)
    _points: list[np.ndarray] = field(default_factory=list)
    _times: list[np.ndarray] = field(default_factory=list)
    _drawing: bool = False
    _cached: PartialInterpretation | None = None
    _cached_finished: bool = False

    def begin_stroke(self) -> None:
        if self._drawing:
            self.end_stroke()
        self._drawing = True
        self._points, self._times = [], []

    def add_points(self, points: np.ndarray, times: np.ndarray) -> None:
        """Append ``(K, 2) float`` points with their ``(K,) float`` times to the current stroke."""
        if not self._drawing:
            self.begin_stroke()
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        times = np.asarray(times, dtype=np.float64).reshape(len(points))
        if len(points):
            self._points.append(points)
            self._times.append(times)
            self._cached = None

    def end_stroke(self) -> None:
        stroke = self._current()
        if stroke is not None:
            self._strokes.append(stroke)
        self._drawing = False
        self._points, self._times = [], []
        self._cached = None

    def clear(self) -> None:
        self._strokes = []
        self._drawing = False
        self._points, self._times = [], []
        self._cached = None

    def strokes(self) -> list[Stroke]:
        """The strokes so far, the one being drawn included."""
        current = self._current()
        return [*self._strokes, *([current] if current is not None else [])]

    def reading(self, finished: bool = False) -> PartialInterpretation:
        if self._cached is None or self._cached_finished != finished:
            self._cached = interpret_partial(
                self.strokes(),
                self.character,
                self.settings,
                surface=self.surface,
                finished=finished,
            )
            self._cached_finished = finished
        return self._cached

    def _current(self) -> Stroke | None:
        if not self._points:
            return None
        return Stroke.from_points(np.concatenate(self._points), np.concatenate(self._times))
