"""The pen path cut into pieces the controllers read: holds, loops and arcs.

:func:`analyse` finds, on a :class:`~kiosk.doodle.path.PenPath`:

- **loops**: the path crossing itself around an enclosed area (at least
  ``loop_min_area`` H², round enough, see the settings); the rise into a
  loop and the fall out of it belong to the loop;
- **holds**: the pen within ``stand_tolerance`` H for at least
  ``stand_min_time`` seconds (holds inside a loop are part of the loop);
- **ground contacts**: runs of points within ``ground_tolerance`` H of the
  ground line, touches less than ``contact_merge_time`` apart merged into one
  (a wavy contact); each has a foothold x, the middle of the run;
- **arcs**: what is left, cut at its low points (dips of at least
  ``arc_min_height`` H), each with its top, its landing and its stride.

Pieces tile the path in time order, neighbours sharing their boundary
sample. Knows nothing of which controller takes which piece. Pure.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Literal

import numpy as np
from scipy.ndimage import maximum_filter1d, minimum_filter1d

from kiosk.doodle.context import DoodleContext
from kiosk.doodle.geometry import (
    polygon_area,
    polyline_length,
    resample_by_distance,
    self_crossings,
)
from kiosk.doodle.path import Movement, PenPath, movements, prepare_path
from kiosk.peaks import find_peaks
from kiosk.strokes import Stroke

__all__ = ["AnalysedDoodle", "Contact", "Piece", "analyse", "analyse_path"]

PieceKind = Literal["arc", "loop", "hold"]


@dataclass(frozen=True)
class Contact:
    """A ground touch: path indices ``start`` .. ``end`` and its foothold ``x``.

    The foothold is the middle of the touch's lowest samples (within a fifth of the
    ground band of its deepest one): the bottom of a bump, the middle of a
    flat or wavy drag along the ground.
    """

    start: int
    end: int
    x: float


@dataclass(frozen=True)
class Piece:
    """One piece of the path, indices ``start`` .. ``end`` (inclusive) of the pen path.

    For every kind: ``apex`` is the index of the highest point and
    ``apex_height`` its height above the ground line; ``start_height`` and
    ``end_height`` those of the boundary samples; ``direction`` -1, 0 or +1,
    the way it moves across (0 when it moves less than ``min_travel`` H).

    Arcs: ``landing`` is ``"ground"`` or ``"air"``, where the arc comes down
    (its end when it falls at least ``arc_min_height`` H to it, else its start
    when it rises that much from it), ``None`` for a flat piece; ``stride``
    the distance between the footholds at its two ends when both touch the
    ground; ``fragment`` marks a piece too small to mean anything.

    Loops: ``area`` enclosed and ``centre`` ``(x, y)`` of the loop.
    """

    kind: PieceKind
    start: int
    end: int
    apex: int
    apex_height: float
    start_height: float
    end_height: float
    direction: int
    landing: Literal["ground", "air"] | None = None
    stride: float | None = None
    fragment: bool = False
    area: float = 0.0
    centre: tuple[float, float] = (0.0, 0.0)

    @property
    def rise_from_start(self) -> float:
        return self.apex_height - self.start_height

    @property
    def fall_to_end(self) -> float:
        return self.apex_height - self.end_height


@dataclass(frozen=True, eq=False)
class AnalysedDoodle:
    """A doodle read into pieces, ground contacts and 8-way movements, for the controllers."""

    path: PenPath
    pieces: tuple[Piece, ...]
    contacts: tuple[Contact, ...]
    #: Step in pixels of the 8-way :attr:`movements`.
    movement_spacing: float = 10.0

    @cached_property
    def movements(self) -> tuple[Movement, ...]:
        """The path as runs of the eight directions (worked out when first asked for)."""
        return movements(self.path, self.movement_spacing)

    def time(self, index: int) -> float:
        return float(self.path.times[index])

    def x(self, index: int) -> float:
        return float(self.path.points[index, 0])

    def contacts_between(self, start: int, end: int) -> tuple[Contact, ...]:
        """Ground contacts that overlap path indices ``start`` .. ``end``."""
        return tuple(c for c in self.contacts if c.end >= start and c.start <= end)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Inclusive (first, last) index of each run of True in ``(N,) bool``."""
    padded = np.concatenate(([False], mask, [False])).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def find_holds(path: PenPath, context: DoodleContext) -> list[tuple[int, int]]:
    """Index spans where the pen stays within the still spread for ``stand_min_time`` or more."""
    count = len(path)
    if count < 2:
        return []
    step = float(path.times[1] - path.times[0])
    window = int(np.ceil(context.settings.stand_min_time / step - 1e-6))
    if window < 1 or window >= count:
        return []
    # Running max and min over windows of window + 1 samples; the window starting at i is
    # centred at i + size // 2 for scipy's filters.
    size = window + 1
    starts = np.arange(count - window) + size // 2
    extent = [
        maximum_filter1d(axis, size)[starts] - minimum_filter1d(axis, size)[starts]
        for axis in path.points.T
    ]
    still = np.hypot(extent[0], extent[1]) <= context.still_spread
    if not still.any():
        return []
    # A sample is held still when some still window covers it.
    cover = np.zeros(count + 1, dtype=np.int64)
    first = np.flatnonzero(still)
    np.add.at(cover, first, 1)
    np.add.at(cover, first + window + 1, -1)
    return _runs(np.cumsum(cover[:count]) > 0)


def find_loops(path: PenPath, context: DoodleContext) -> list[tuple[int, int, float, np.ndarray]]:
    """``(start, end, area, centre)`` of each loop, in order, not overlapping.

    A crossing of steps k and m encloses the polygon from the crossing point
    through the path between them; it is a loop when that polygon is large
    and round enough and the path goes on the way it came in (a path that
    turns round and crosses itself coming back is no loop). Crossings are
    taken greedily in path order.
    """
    settings = context.settings
    height = context.standing_height
    chosen = resample_by_distance(path.points, settings.loop_resolution * height)
    coarse = path.points[chosen]
    first, second, where = self_crossings(coarse)
    # How far along the path to look for the way it goes before and after a crossing.
    reach = max(1, round(0.3 / settings.loop_resolution))
    loops: list[tuple[int, int, float, np.ndarray]] = []
    last_end = -1
    for k, m, point in zip(first, second, where, strict=True):
        if k <= last_end:
            continue
        polygon = np.vstack([point, coarse[k + 1 : m + 1]])
        area = polygon_area(polygon)
        if area < settings.loop_min_area * height * height:
            continue
        perimeter = polyline_length(np.vstack([polygon, point]))
        if 4 * np.pi * area < settings.loop_min_roundness * perimeter * perimeter:
            continue
        if _turns_back(coarse, int(k), int(m), reach):
            continue
        loops.append((int(chosen[k]), int(chosen[m + 1]), area, polygon.mean(axis=0)))
        last_end = int(m)
    return loops


def _turns_back(coarse: np.ndarray, first: int, second: int, reach: int) -> bool:
    """Whether the path leaves the crossing going back the way it came (turning round).

    A sit's loop curls and goes on the same way; a path that turns round and
    comes back over itself also crosses itself, but is not a loop.
    """
    before = coarse[first + 1, 0] - coarse[max(first + 1 - reach, 0), 0]
    after = coarse[min(second + reach, len(coarse) - 1), 0] - coarse[second, 0]
    return bool(before * after < 0)


def find_contacts(path: PenPath, context: DoodleContext) -> tuple[Contact, ...]:
    """Ground contacts, touches closer in time than ``contact_merge_time`` merged."""
    runs = _runs(path.heights <= context.ground_band)
    if not runs:
        return ()
    step = float(path.times[1] - path.times[0]) if len(path) > 1 else 1.0
    gap = round(context.settings.contact_merge_time / step)
    merged = [runs[0]]
    for a, b in runs[1:]:
        if a - merged[-1][1] - 1 <= gap:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    x, heights = path.points[:, 0], path.heights
    contacts = []
    for a, b in merged:
        # The foot lands where the pen is lowest; a wavy or flat contact has several such
        # places, so take the middle of all of them rather than the single deepest sample.
        touch = heights[a : b + 1]
        if a == 0 or b == len(heights) - 1:
            # Cut off by the doodle's start or end: only one side of the bump was drawn.
            contacts.append(Contact(a, b, float(x[a + int(np.argmin(touch))])))
            continue
        lowest = a + np.flatnonzero(touch <= touch.min() + 0.2 * context.ground_band)
        contacts.append(Contact(a, b, float((x[lowest[0]] + x[lowest[-1]]) / 2)))
    return tuple(contacts)


def _without(span: tuple[int, int], taken: Sequence[tuple[int, int]]) -> list[tuple[int, int]]:
    """The parts of ``span`` outside every span of ``taken`` (sharing boundary samples)."""
    parts = [span]
    for a, b in taken:
        next_parts = []
        for c, d in parts:
            if b <= c or a >= d:
                next_parts.append((c, d))
                continue
            if c < a:
                next_parts.append((c, a))
            if b < d:
                next_parts.append((b, d))
        parts = next_parts
    return parts


def _direction(path: PenPath, start: int, end: int, context: DoodleContext) -> int:
    dx = float(path.points[end, 0] - path.points[start, 0])
    return 0 if abs(dx) < context.min_travel else (1 if dx > 0 else -1)


def _piece(
    kind: PieceKind,
    path: PenPath,
    start: int,
    end: int,
    context: DoodleContext,
    contacts: Sequence[Contact],
) -> Piece:
    heights = path.heights[start : end + 1]
    top = float(heights.max())
    start_height, end_height = float(heights[0]), float(heights[-1])
    common = {
        "kind": kind,
        "start": start,
        "end": end,
        "apex": start + _top(heights, top, context.ground_band * 0.2),
        "apex_height": top,
        "start_height": start_height,
        "end_height": end_height,
        "direction": _direction(path, start, end, context),
    }
    if kind != "arc":
        return Piece(**common)  # type: ignore[arg-type]
    minimum = context.arc_min_height
    landing_height: float | None = None
    if top - end_height >= minimum:
        landing_height = end_height
    elif top - start_height >= minimum:
        landing_height = start_height
    landing: Literal["ground", "air"] | None = None
    if landing_height is not None:
        landing = "ground" if landing_height <= context.ground_band else "air"
    first, last = _foothold(contacts, start), _foothold(contacts, end)
    stride = abs(last - first) if first is not None and last is not None else None
    span = path.points[start : end + 1]
    extent = span.max(axis=0) - span.min(axis=0)
    return Piece(
        **common,  # type: ignore[arg-type]
        landing=landing,
        stride=stride,
        fragment=bool(max(extent) < context.min_travel),
    )


def _top(heights: np.ndarray, top: float, depth: float) -> int:
    """Index of the middle of the samples within ``depth`` of the highest one (``top``).

    A flat or paused top has many samples about as high; its middle is where
    the top is, rather than wherever the jitter put the single highest one.
    """
    near = np.flatnonzero(heights >= top - depth)
    middle = near[np.argmin(np.abs(near - (near[0] + near[-1]) / 2))]
    return int(middle)


def _foothold(contacts: Sequence[Contact], index: int) -> float | None:
    for contact in contacts:
        if contact.start <= index <= contact.end:
            return contact.x
    return None


def _separated(heights: np.ndarray, valleys: np.ndarray, context: DoodleContext) -> list[int]:
    """The valleys with no real arc between them reduced to the lowest of each group.

    Two equally low samples at the bottom of one bump both count as
    prominent; only a rise of ``arc_min_height`` between them makes two.
    """
    kept: list[int] = []
    for valley in (int(v) for v in valleys):
        if kept:
            between = heights[kept[-1] : valley + 1].max()
            if between - max(heights[kept[-1]], heights[valley]) < context.arc_min_height:
                if heights[valley] < heights[kept[-1]]:
                    kept[-1] = valley
                continue
        kept.append(valley)
    return kept


def _arcs(
    path: PenPath, start: int, end: int, context: DoodleContext, contacts: Sequence[Contact]
) -> list[Piece]:
    if end <= start:
        return []
    heights = path.heights[start : end + 1]
    valleys, _ = find_peaks(-heights, prominence=context.arc_min_height)
    bounds = [start, *(start + int(v) for v in _separated(heights, valleys, context)), end]
    return [_piece("arc", path, a, b, context, contacts) for a, b in itertools.pairwise(bounds)]


def _absorb_into_loops(pieces: list[Piece], path: PenPath, context: DoodleContext) -> list[Piece]:
    """A loop takes the rise that leads into it and the fall that leads out of it.

    Only a piece that climbs all the way into the loop (its top within half
    ``arc_min_height`` of the loop end) or falls all the way out of it; an
    arc that goes up and down on its own stays an arc.
    """
    minimum = context.arc_min_height
    out: list[Piece] = []
    index = 0
    while index < len(pieces):
        piece = pieces[index]
        if piece.kind != "loop":
            out.append(piece)
            index += 1
            continue
        start, end = piece.start, piece.end
        before = out[-1] if out else None
        if (
            before is not None
            and before.kind == "arc"
            and before.end == start
            and before.rise_from_start >= minimum
            and before.fall_to_end < minimum / 2
        ):
            out.pop()
            start = before.start
        after = pieces[index + 1] if index + 1 < len(pieces) else None
        if (
            after is not None
            and after.kind == "arc"
            and after.start == end
            and after.rise_from_start < minimum / 2
            and after.fall_to_end >= minimum
        ):
            end = after.end
            index += 1
        grown = _piece("loop", path, start, end, context, ())
        out.append(replace(grown, area=piece.area, centre=piece.centre))
        index += 1
    return out


def analyse_path(path: PenPath, context: DoodleContext) -> AnalysedDoodle:
    """Cut a prepared pen path into pieces (see the module docstring)."""
    contacts = find_contacts(path, context)
    loops = find_loops(path, context)
    loop_spans = [(a, b) for a, b, _, _ in loops]
    step = float(path.times[1] - path.times[0]) if len(path) > 1 else 1.0
    holds = [
        part
        for span in find_holds(path, context)
        for part in _without(span, loop_spans)
        if (part[1] - part[0]) * step >= context.settings.stand_min_time - 1e-9
    ]
    blocks: list[Piece] = [
        replace(
            _piece("loop", path, a, b, context, contacts),
            area=float(area),
            centre=(float(centre[0]), float(centre[1])),
        )
        for a, b, area, centre in loops
    ]
    blocks += [_piece("hold", path, a, b, context, contacts) for a, b in holds]
    blocks.sort(key=lambda p: p.start)
    pieces: list[Piece] = []
    cursor = 0
    for block in blocks:
        pieces += _arcs(path, cursor, block.start, context, contacts)
        pieces.append(block)
        cursor = block.end
    pieces += _arcs(path, cursor, len(path) - 1, context, contacts)
    pieces = _absorb_into_loops(pieces, path, context)
    spacing = context.settings.loop_resolution * context.standing_height
    return AnalysedDoodle(path, tuple(pieces), contacts, spacing)


def analyse(
    doodle: Sequence[Stroke],
    context: DoodleContext,
    surface: tuple[float, float] | None = None,
) -> AnalysedDoodle:
    """Prepare (:func:`~kiosk.doodle.path.prepare_path`) and cut the strokes of ``doodle``."""
    return analyse_path(prepare_path(doodle, context, surface), context)
