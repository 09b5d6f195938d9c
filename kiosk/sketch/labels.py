"""Which stroke is which part: reading a drawing by its structure.

The report labels the links by extremes (rightmost is the head, leftmost the
tail, highest the torso). That breaks for an animal facing left, a tail held
up, annotations drawn between links. Here the drawing is read as a graph of
links that touch (:func:`~kiosk.sketch.geometry.contact_table`) and the
labelling is the cheapest *consistent skeleton* in it:

- a torso, which two leg chains hang from;
- each leg a chain of four links going down from the torso (upper, lower,
  heel, toes), each joined to the next at opposite ends of its axis, the last
  one on the ground;
- a neck joined to one end of the torso, a head on the neck's other end;
- a tail joined to the other end of the torso;
- everything else an annotation (ears, whiskers, stripes, eyes), which costs
  little when it is small or lies inside the head or torso and much when it
  looks like a link.

The fore leg is the chain nearer the neck; facing is the side the neck is on.
A drawing with no consistent reading raises
:class:`~kiosk.errors.NotInterpretable` with a sentence a visitor can act on.

Pure: numpy only; deterministic; never changes its inputs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import combinations, pairwise
from typing import Any

import numpy as np

from kiosk.errors import NotInterpretable
from kiosk.reasons import Reason
from kiosk.sketch.geometry import Contacts, LinkGeometry, levelled
from kiosk.sketch.model import Facing, RecognitionSettings

__all__ = [
    "ANNOTATION",
    "LINK_COUNT",
    "MAX_LEG_CHAINS",
    "TOO_BUSY",
    "Labelling",
    "explain_missing",
    "find_duplicates",
    "label_links",
    "partial_labels",
    "parts_so_far",
]

#: Links of a complete drawing.
LINK_COUNT = 12

#: The label of a stroke read as an annotation (ear, whisker, stripe, eye).
ANNOTATION = "annotation"

_LEG_SEGMENTS = ("upper", "lower", "heel", "toes")

#: How many of the best chains of each kind are combined.
_KEEP_LEGS = 8
#: The most leg chains tried in one labelling (around every torso hypothesis). A
#: drawing whose strokes all touch one another (dozens of long lines crossing) has
#: millions (seconds of search for every pen-up); the drawings of the tests need at
#: most 383. Past it the drawing is refused as too busy (``too_busy``) rather than
#: read for seconds.
MAX_LEG_CHAINS = 5000
TOO_BUSY = Reason.of("too_busy")
_KEEP_HEADS = 8
_KEEP_TAILS = 6

#: Cost of leaving out a link-sized stroke as an annotation.
_LEFTOVER_WEIGHT = 1.2

#: Cost of toes running straight back from the heel (a ground line taken for toes).
_TOES_BACKWARD_WEIGHT = 1.5

#: Two links may be this many times the longer one's length times ``gap_tolerance`` apart...
_GAP_LINK_MULTIPLE = 4.5
#: ...but never less than this fraction of the torso times ``gap_tolerance``: at the scale of
#: the drawing a gap this small is a pen lifted early, whatever the size of the links.
_GAP_FLOOR = 0.25


@dataclass(frozen=True)
class Labelling:
    """A reading of the drawing: stroke index of each part, the rest annotations."""

    parts: dict[str, int]
    annotations: tuple[int, ...]
    facing: Facing
    cost: float
    extra: dict[str, Any] = field(default_factory=dict)


def parts_so_far(count: int) -> Reason:
    """The visitor's reason for a drawing of ``count`` links, fewer than twelve."""
    return Reason.of("too_few_parts", count=count, missing=LINK_COUNT - count)


def find_duplicates(
    links: Sequence[LinkGeometry], contacts: Contacts, candidates: Sequence[int]
) -> list[tuple[int, int]]:
    """Pairs of strokes drawn over each other (each lies along the other almost entirely)."""
    if len(candidates) < 2:
        return []
    index = np.asarray(candidates)
    lengths = np.array([links[i].length for i in index])
    near = contacts.point_distance[
        np.ix_(index, np.arange(contacts.point_distance.shape[1]), index)
    ]
    threshold = 0.1 * np.minimum(lengths[:, None], lengths[None, :])  # (C, C)
    covered = (near <= threshold[:, None, :]).mean(axis=1)  # (C, C): a's samples near b
    both = np.minimum(covered, covered.T)
    ratio = np.minimum(lengths[:, None], lengths[None, :]) / np.maximum(
        np.maximum(lengths[:, None], lengths[None, :]), 1e-9
    )
    pairs = []
    for a, b in zip(*np.nonzero(np.triu((both >= 0.7) & (ratio >= 0.5), k=1)), strict=True):
        pairs.append((int(index[a]), int(index[b])))
    return pairs


@dataclass
class _Progress:
    """How far the best torso hypothesis got, to explain a failure."""

    legs: int = 0
    heads: int = 0
    tails: int = 0
    complete: bool = False


Chain = tuple[int, ...]


class _Drawing:
    """Per-drawing tables the search reads many times, as plain Python lists for speed."""

    def __init__(
        self, links: Sequence[LinkGeometry], contacts: Contacts, settings: RecognitionSettings
    ) -> None:
        self.links = links
        self.contacts = contacts
        self.settings = settings
        self.position = contacts.position.tolist()
        self.side_of = contacts.end_side.tolist()
        self.length = [link.length for link in links]
        self.centre_y = [float(link.centre[1]) for link in links]
        self.low = [float(link.samples[:, 1].max()) for link in links]
        self.round = [link.roundness >= settings.round_ratio for link in links]
        self.lengths = np.array(self.length)
        self.area_like = np.array([link.area_like for link in links])
        #: Leg chains tried so far, around every torso (bounded by MAX_LEG_CHAINS).
        self.leg_chains = 0

    def end_cost(self, link: int, other: int) -> float:
        """0 when ``link`` meets ``other`` at one end of its axis, up to 1 in its middle."""
        if self.round[link]:
            return 0.2
        return 1.0 - min(abs(self.side_of[link][other]), 1.0)

    def through_cost(self, link: int, before: int, after: int) -> float:
        """0 when ``link`` meets its neighbours at opposite ends of its axis."""
        side = self.side_of[link]
        cost = 1.0 - min(abs(side[before] - side[after]), 2.0) / 2.0
        if self.round[link]:
            # A round blob has little axis to pass a chain along: trust it less.
            ratio = self.settings.round_ratio
            trust = max(0.0, (0.95 - self.links[link].roundness) / (0.95 - ratio))
            return trust * cost + (1.0 - trust) * 0.6
        return cost


class _TorsoReading:
    """The search for the best skeleton around one stroke taken as the torso.

    Chains are scored on their own (gaps relative to the tolerance, links met
    at their ends, legs going down), the best few of each kind are kept, then
    every compatible combination of two legs, a neck with its head and a tail
    is scored together (which end is the front, the order of attachments
    along the torso, what is left out as annotations).
    """

    def __init__(self, drawing: _Drawing, torso: int, candidates: list[int]) -> None:
        self.drawing = drawing
        self.torso = torso
        self.candidates = candidates
        settings = drawing.settings
        self.reference = drawing.length[torso]
        body = drawing.links[torso]
        if drawing.round[torso]:
            # A round body has no axis of its own: in a side view it runs left to right.
            level = levelled(body)
            meeting = drawing.contacts.meeting[torso]
            self.along_torso = ((meeting[:, 0] - level.centre[0]) / level.half_length).tolist()
        else:
            self.along_torso = drawing.position[torso]
        is_candidate = np.zeros(len(drawing.links), dtype=bool)
        is_candidate[candidates] = True
        lengths = drawing.lengths
        # Small links (a dachshund's toes) need a tolerance of their own size, which may
        # still be larger than the links (tiny legs drawn with gaps between the strokes).
        local = _GAP_LINK_MULTIPLE * np.maximum(lengths[:, None], lengths[None, :])
        tolerance = settings.gap_tolerance * np.clip(
            local, _GAP_FLOOR * self.reference, self.reference
        )
        gap = drawing.contacts.gap
        adjacent = (gap <= tolerance) & is_candidate[:, None] & is_candidate[None, :]
        rows = adjacent.tolist()
        self.neighbours = {i: [j for j, near in enumerate(rows[i]) if near] for i in candidates}
        self.closeness = (gap / np.maximum(tolerance, 1e-9)).tolist()
        costs = _leftover_costs(
            torso,
            self.reference,
            adjacent,
            is_candidate,
            lengths,
            drawing.area_like,
            drawing.contacts,
            settings,
        )
        self.leftover = {i: float(costs[i]) for i in candidates}
        self.torso_inside = drawing.contacts.inside[:, torso].tolist()
        self._toes_direction: dict[tuple[int, int], float] = {}
        # The direction along the torso in which its axis positions grow.
        self.forward = np.array([1.0, 0.0]) if drawing.round[torso] else body.axis
        if drawing.round[torso]:
            self.downward = np.array([0.0, 1.0])
        else:
            self.downward = body.normal if body.normal[1] >= 0 else -body.normal
        centres = np.stack([link.centre for link in drawing.links])
        self.hangs_below = ((centres - body.centre) @ self.downward > 0.0).tolist()
        self.away = body.area_distance(centres).tolist()

    def inside_penalty(self, stroke: int) -> float:
        """A link that lies inside the torso is more likely a stripe."""
        fraction = self.torso_inside[stroke]
        limit = max(self.drawing.settings.annotation_inside, 0.8)
        return 0.0 if fraction <= limit else 3.0 * (fraction - limit) / (1.0 - limit)

    def legs(self) -> list[tuple[float, Chain]]:
        """The best leg chains (upper, lower, heel, toes) hanging from the torso."""
        d, torso, near = self.drawing, self.torso, self.neighbours
        close = self.closeness
        found: list[tuple[float, Chain]] = []
        for upper in near[torso]:
            # Legs hang below the torso axis (which may slope, with long forelegs).
            if not self.hangs_below[upper]:
                continue
            for lower in near[upper]:
                if lower == torso:
                    continue
                for heel in near[lower]:
                    if heel in (torso, upper):
                        continue
                    if d.leg_chains + len(found) + len(near[heel]) > MAX_LEG_CHAINS:
                        raise NotInterpretable(TOO_BUSY)
                    for toes in near[heel]:
                        if toes in (torso, upper, lower):
                            continue
                        chain = (upper, lower, heel, toes)
                        cost = (
                            close[torso][upper]
                            + close[upper][lower]
                            + close[lower][heel]
                            + close[heel][toes]
                        )
                        cost += d.through_cost(upper, torso, lower)
                        cost += d.through_cost(lower, upper, heel)
                        cost += d.through_cost(heel, lower, toes)
                        cost += d.end_cost(toes, heel) + d.end_cost(upper, torso)
                        cost += self._going_down(chain)
                        # Toes longer than the rest of the leg are a ground line drawn under it.
                        rest = d.length[upper] + d.length[lower] + d.length[heel]
                        cost += 3.0 if d.length[toes] > rest else 0.0
                        cost += sum(self.inside_penalty(i) for i in chain)
                        found.append((cost, chain))
        d.leg_chains += len(found)
        return self._keep(found, _KEEP_LEGS)

    def _going_down(self, chain: Chain) -> float:
        """Cost of a leg whose links do not go down, each lower than the one above."""
        d, cost = self.drawing, 0.0
        for above, below in pairwise(chain):
            cost += max(0.0, d.low[above] - d.low[below])
            cost += max(0.0, d.centre_y[above] - d.centre_y[below])
        return 4.0 * cost / self.reference

    def heads(self) -> list[tuple[float, Chain]]:
        """The best (neck, head) chains leaving the torso."""
        d, torso, near = self.drawing, self.torso, self.neighbours
        inside = d.contacts.inside
        found: list[tuple[float, Chain]] = []
        for neck in near[torso]:
            for head in near[neck]:
                if head == torso:
                    continue
                cost = self.closeness[torso][neck] + self.closeness[neck][head]
                cost += d.end_cost(torso, neck) + d.through_cost(neck, torso, head)
                cost += d.end_cost(head, neck)
                cost += self.inside_penalty(neck) + self.inside_penalty(head)
                # A head lies beyond its neck, not over it (as a whisker over a head does).
                cost += 2.0 * float(inside[head, neck])
                # The head is the far end of the chain, further from the body than the neck.
                if self.away[head] < self.away[neck]:
                    cost += 1.0
                found.append((cost, (neck, head)))
        return self._keep(found, _KEEP_HEADS)

    def tails(self) -> list[tuple[float, Chain]]:
        """The best tails: one link met at its end, at an end of the torso."""
        d, torso = self.drawing, self.torso
        found: list[tuple[float, Chain]] = []
        for tail in self.neighbours[torso]:
            cost = self.closeness[torso][tail] + d.end_cost(torso, tail)
            cost += d.end_cost(tail, torso) + self.inside_penalty(tail)
            found.append((cost, (tail,)))
        return self._keep(found, _KEEP_TAILS)

    def toes_backward(self, leg: Chain, side: float) -> float:
        """0 when the toes run forward from the heel, up to 1 when they run straight back."""
        key = (leg[2], leg[3])
        if key not in self._toes_direction:
            links = self.drawing.links
            toes = links[leg[3]]
            meeting = self.drawing.contacts.meeting[leg[2], leg[3]]
            if toes.roundness >= self.drawing.settings.round_ratio or toes.degenerate:
                self._toes_direction[key] = 0.0
            else:
                run = toes.furthest_end(meeting) - meeting
                norm = float(np.linalg.norm(run))
                self._toes_direction[key] = float(run @ self.forward) / norm if norm else 0.0
        return max(0.0, -side * self._toes_direction[key])

    def _rearmost_tail(
        self, tails: list[tuple[float, Chain]], chosen: int, used: set[int], neck_along: float
    ) -> int:
        """Of the plausible tails, the one joined nearest the rear end of the torso.

        With two tails drawn, their costs are often within noise of each other,
        so the cheaper one would be an arbitrary choice; the rear-most is the
        tail (the other is left as an annotation). Plausible: joined to the
        torso at its own end, on the rear half, not lying inside the body, and
        not much worse a fit than the cheapest.
        """
        d, torso = self.drawing, self.torso
        side = 1.0 if neck_along >= 0 else -1.0
        fit = {chain[0]: cost + self.leftover[chain[0]] for cost, chain in tails}
        limit = fit.get(chosen, 0.0) + 1.5
        plausible = [
            tail
            for tail in fit
            if tail not in used
            and side * self.along_torso[tail] < 0
            and fit[tail] <= limit
            and self.inside_penalty(tail) == 0.0
            and d.end_cost(tail, torso) <= 0.5
        ]
        if chosen not in plausible:
            plausible.append(chosen)
        return min(plausible, key=lambda tail: (side * self.along_torso[tail], tail))

    def _keep(self, found: list[tuple[float, Chain]], count: int) -> list[tuple[float, Chain]]:
        """The ``count`` best chains by their own fit, then charged with what they leave out."""
        found.sort()
        return [
            (cost - sum(self.leftover[i] for i in chain), chain) for cost, chain in found[:count]
        ]

    def best(self, progress: _Progress) -> Labelling | None:
        """The cheapest complete skeleton around this torso, or None; fills ``progress``."""
        d, torso = self.drawing, self.torso
        position = self.along_torso
        legs, heads, tails = self.legs(), self.heads(), self.tails()
        progress.legs = _disjoint_leg_count(legs)
        progress.heads, progress.tails = len(heads), len(tails)
        base = sum(self.leftover.values()) - self.leftover[torso]
        best: tuple[float, Chain, Chain, Chain, int] | None = None
        for (cost_a, leg_a), (cost_b, leg_b) in combinations(legs, 2):
            if set(leg_a) & set(leg_b):
                continue
            ground = max(d.low[leg_a[3]], d.low[leg_b[3]])
            # Legs that touch below the body are crossed, or one "toe" is a ground line.
            touching = sum(self.closeness[a][b] <= 0.1 for a in leg_a[1:] for b in leg_b[1:])
            crossed = 3.0 * touching
            for cost_h, (neck, head) in heads:
                if neck in leg_a or neck in leg_b or head in leg_a or head in leg_b:
                    continue
                # The front is the end the neck leaves from; the fore leg hangs nearer it.
                side = 1.0 if position[neck] >= 0 else -1.0
                # Toes point forward: a "toe" running back from its heel is a ground line.
                toes_cost = _TOES_BACKWARD_WEIGHT * (
                    self.toes_backward(leg_a, side) + self.toes_backward(leg_b, side)
                )
                along_a, along_b = side * position[leg_a[0]], side * position[leg_b[0]]
                fore, rear = (leg_a, leg_b) if along_a >= along_b else (leg_b, leg_a)
                along_fore, along_rear = max(along_a, along_b), min(along_a, along_b)
                # A head resting lower than the feet is not a standing animal's head.
                head_cost = 3.0 * max(0.0, d.low[head] - ground + 0.05 * self.reference)
                head_cost /= self.reference
                for cost_t, (tail,) in tails:
                    if tail in (neck, head) or tail in leg_a or tail in leg_b:
                        continue
                    along_tail = side * position[tail]
                    if along_tail >= 0:
                        continue
                    order = (
                        max(0.0, along_tail - along_rear - 0.15)
                        + max(0.0, along_rear - along_fore)
                        + max(0.0, along_fore - side * position[neck] - 0.15)
                    )
                    total = (
                        base
                        + cost_a
                        + cost_b
                        + crossed
                        + cost_h
                        + cost_t
                        + head_cost
                        + toes_cost
                        + 3.0 * order
                    )
                    progress.complete = True
                    if best is None or total < best[0] - 1e-12:
                        best = (total, fore, rear, (neck, head), tail)
        if best is None:
            return None
        total, fore, rear, (neck, head), tail = best
        tail = self._rearmost_tail(tails, tail, {*fore, *rear, neck, head}, position[neck])
        parts = {"torso": torso, "neck": neck, "head": head, "tail": tail}
        for prefix, chain in (("fore", fore), ("rear", rear)):
            for segment, stroke in zip(_LEG_SEGMENTS, chain, strict=True):
                parts[f"{prefix}_{segment}"] = stroke
        used = set(parts.values())
        meeting = d.contacts.meeting
        facing: Facing = "right" if meeting[torso, neck][0] >= meeting[torso, tail][0] else "left"
        return Labelling(
            parts=parts,
            annotations=tuple(i for i in range(len(d.links)) if i not in used),
            facing=facing,
            cost=float(total),
        )


def _torso_hypotheses(drawing: _Drawing, candidates: list[int]) -> list[int]:
    """The strokes worth trying as the torso: the three longest and the three largest."""
    length = drawing.length
    by_length = sorted(candidates, key=lambda i: -length[i])
    by_area = sorted(
        candidates,
        key=lambda i: -(length[i] * max(drawing.links[i].half_width, 0.1 * length[i])),
    )
    torsos: list[int] = []
    for i in by_length[:3] + by_area[:3]:
        if i not in torsos:
            torsos.append(i)
    return torsos


def label_links(
    links: Sequence[LinkGeometry],
    contacts: Contacts,
    candidates: Sequence[int],
    settings: RecognitionSettings,
) -> Labelling:
    """The cheapest consistent labelling of ``links`` using only ``candidates`` as links.

    Raises :class:`~kiosk.errors.NotInterpretable` when there is none.
    """
    candidate_list = sorted(int(i) for i in candidates)
    if len(candidate_list) < LINK_COUNT:
        raise NotInterpretable(parts_so_far(len(candidate_list)))
    drawing = _Drawing(links, contacts, settings)
    best: Labelling | None = None
    best_progress = _Progress()
    for torso in _torso_hypotheses(drawing, candidate_list):
        progress = _Progress()
        found = _TorsoReading(drawing, torso, candidate_list).best(progress)
        if found is not None and (best is None or found.cost < best.cost - 1e-12):
            best = found
        if _better_progress(progress, best_progress):
            best_progress = progress
    if best is None:
        raise _explain_failure(best_progress)
    return best


def _leftover_costs(
    torso: int,
    reference: float,
    adjacent: np.ndarray,
    is_candidate: np.ndarray,
    lengths: np.ndarray,
    area_like: np.ndarray,
    contacts: Contacts,
    settings: RecognitionSettings,
) -> np.ndarray:
    """``(L,) float``: what leaving each stroke out as an annotation costs.

    Little for a small stroke or one inside the head or body (an eye, a
    stripe); much for a link-sized one, and most for one that joins two others
    end to end, which is a link left out rather than an ear.
    """
    parents = area_like & is_candidate
    parents[torso] = True
    enclosing = np.where(parents[None, :], contacts.inside, 0.0)
    np.fill_diagonal(enclosing, 0.0)
    enclosed = enclosing.max(axis=1)
    outside = np.clip(1.0 - enclosed / settings.annotation_inside, 0.0, 1.0)
    side = contacts.end_side
    highest = np.where(adjacent, side, -np.inf).max(axis=1)
    lowest = np.where(adjacent, side, np.inf).min(axis=1)
    two_or_more = adjacent.sum(axis=1) >= 2
    bridging = np.where(two_or_more, np.clip((highest - lowest) / 2.0, 0.0, 1.0), 0.0)
    size = np.minimum(1.0, lengths / (0.4 * reference))
    return _LEFTOVER_WEIGHT * size * outside * (0.3 + 1.4 * bridging)


def _disjoint_leg_count(legs: list[tuple[float, Chain]]) -> int:
    if not legs:
        return 0
    for (_, a), (_, b) in combinations(legs, 2):
        if not set(a) & set(b):
            return 2
    return 1


def _better_progress(new: _Progress, old: _Progress) -> bool:
    def key(p: _Progress) -> tuple[int, int]:
        return (int(p.complete), min(p.legs, 2) * 4 + min(p.heads, 1) * 2 + min(p.tails, 1))

    return key(new) > key(old)


def _explain_failure(progress: _Progress) -> NotInterpretable:
    if progress.legs < 2:
        return NotInterpretable(Reason.of("no_legs"))
    if progress.heads == 0:
        return NotInterpretable(Reason.of("no_head"))
    if progress.tails == 0:
        return NotInterpretable(Reason.of("no_tail"))
    return NotInterpretable(Reason.of("no_consistent_reading"))


#: An unfinished drawing's body is named only when it is this much longer than any other stroke...
_TORSO_LENGTH_LEAD = 1.5
#: ...and this much larger in area (length times width, width at least a tenth of the length).
_TORSO_AREA_LEAD = 2.0


#: Live labels join two links only within ``gap_tolerance`` times this many of the longer
#: one's lengths (the recogniser allows more): a missing link must not be bridged.
_LIVE_LINK_MULTIPLE = 1.5
#: A stroke reaching this far along the body's axis (half lengths from its centre) is past its end.
_LIVE_BEYOND_END = 1.15


def _evident_torso(
    links: Sequence[LinkGeometry],
    contacts: Contacts,
    candidates: Sequence[int],
    tolerance: float,
) -> int | None:
    """The stroke that is clearly the body of an unfinished drawing, or None.

    The body is by far the largest link of a quadruped; until one stroke
    clearly dominates the others in both length and area (a head drawn first,
    a head with its neck, a tail beside a head) and another stroke is joined
    to it (within ``tolerance`` of its length), no stroke is called the body.
    A single stroke is never named: its shape alone cannot tell a body from a
    head or a tail.
    """
    if len(candidates) < 2:
        return None

    def area(i: int) -> float:
        return links[i].length * max(links[i].half_width, 0.1 * links[i].length)

    by_area = sorted(candidates, key=lambda i: (-area(i), i))
    torso = by_area[0]
    others = [i for i in candidates if i != torso]
    longest_other = max(links[i].length for i in others)
    if links[torso].length < _TORSO_LENGTH_LEAD * longest_other:
        return None
    if area(torso) < _TORSO_AREA_LEAD * area(by_area[1]):
        return None
    # Size alone is not enough (a tail drawn among a few toes dominates them): something
    # must be joined to the body, as legs, neck and tail are.
    reach = tolerance * links[torso].length
    if not any(contacts.gap[torso, i] <= reach for i in others):
        return None
    return torso


def partial_labels(
    links: Sequence[LinkGeometry],
    contacts: Contacts,
    candidates: Sequence[int],
    settings: RecognitionSettings,
) -> list[str | None]:
    """A cautious reading of an unfinished drawing: a label per link or None.

    Nothing is named until one stroke is clearly the body (:func:`_evident_torso`:
    much longer and larger than any other, something joined to it). Then
    strokes joined closely to it below its axis, not reaching past its ends,
    start legs (chains give upper, lower, heel, toes, each link joined within
    its own size, so a missing link is never bridged); a stroke rising from one
    end with another beyond it is the neck (and that one the head); once they
    show which end is the front, a stroke joined at the other end is the tail.
    Before the neck and head, legs are named front and back for an animal
    facing right, as the kiosk asks, unless a clearly bent leg (a hind knee,
    :func:`_faces_left`) points left. Small strokes inside the head or body are
    :data:`ANNOTATION`. Indices are those of ``links``.
    """
    labels: list[str | None] = [None] * len(links)
    for i in range(len(links)):
        if i not in candidates:
            labels[i] = ANNOTATION
    torso = _evident_torso(links, contacts, candidates, settings.gap_tolerance)
    if torso is None:
        # No stroke is clearly the body yet: naming one would only mislead.
        return labels
    labels[torso] = "torso"
    body = links[torso]
    tolerance = settings.gap_tolerance * body.length
    gap = contacts.gap
    if body.roundness >= settings.round_ratio:
        # A round body has no axis of its own: in a side view it runs left to right.
        body = levelled(body)
        along = (contacts.meeting[torso][:, 0] - body.centre[0]) / body.half_length
        downward = np.array([0.0, 1.0])
    else:
        along = contacts.position[torso]
        downward = body.normal if body.normal[1] >= 0 else -body.normal
    rest = [i for i in candidates if i != torso]

    def neighbours(i: int, exclude: set[int]) -> list[int]:
        near = [j for j in rest if j not in exclude and gap[i, j] <= tolerance]
        return sorted(near, key=lambda j: gap[i, j])

    def joined(i: int, j: int) -> bool:
        """Cautious: within a gap the size of the smaller side's links, not of the body."""
        size = min(body.length, _LIVE_LINK_MULTIPLE * max(links[i].length, links[j].length))
        if i == torso or j == torso:
            size = min(body.length, _LIVE_LINK_MULTIPLE * links[j if i == torso else i].length)
        return bool(gap[i, j] <= settings.gap_tolerance * size)

    def leg_neighbours(i: int, exclude: set[int]) -> list[int]:
        near = [j for j in rest if j not in exclude and joined(i, j)]
        return sorted(near, key=lambda j: gap[i, j])

    attached = neighbours(torso, set())
    centres = np.stack([link.centre for link in links])
    below_body = ((centres - body.centre) @ downward > 0).tolist()
    # A stroke reaching out past the end of the body is a tail (or neck), even hanging down.
    reach = [float(np.abs(body.local(link.samples)[:, 0]).max()) for link in links]
    beyond_end = [r > _LIVE_BEYOND_END * body.half_length for r in reach]
    hanging = [i for i in attached if below_body[i] and not beyond_end[i] and joined(torso, i)]
    ends = [i for i in attached if not below_body[i] or beyond_end[i]]
    # Which end is the front: the one with a neck carrying a head, else facing right.
    front = 1.0 if body.axis[0] >= 0 else -1.0
    used = {torso}
    neck_head: tuple[int, int] | None = None
    away = body.area_distance(np.stack([link.centre for link in links]))
    for i in sorted(ends, key=lambda j: gap[torso, j]):
        if below_body[i]:
            continue  # a neck rises from the body; a stroke hanging down is no neck
        # The head touches the neck further from the body than the neck does, above the body.
        beyond = [
            j
            for j in leg_neighbours(i, {torso, *hanging})
            if away[j] > away[i] and not below_body[j]
        ]
        if beyond:
            neck_head = (i, beyond[0])
            front = 1.0 if along[i] >= 0 else -1.0
            break
    if neck_head is not None:
        labels[neck_head[0]], labels[neck_head[1]] = "neck", "head"
        used.update(neck_head)
    for i in ends:
        if i in used or neck_head is None:
            # Until the neck and head are drawn, a stroke at an end of the body may be
            # either; the legs are named for an animal facing right, as the kiosk asks.
            continue
        if front * along[i] < 0 and "tail" not in labels and joined(torso, i):
            labels[i] = "tail"
            used.add(i)
    for top in sorted(hanging, key=lambda j: gap[torso, j]):
        if top in used:
            continue
        prefix = "fore" if front * along[top] >= 0 else "rear"
        if f"{prefix}_upper" in labels:
            continue
        chain = [top]
        used.add(top)
        while len(chain) < len(_LEG_SEGMENTS):
            below = [
                j
                for j in leg_neighbours(chain[-1], used)
                if links[j].centre[1] >= links[chain[-1]].centre[1] - 0.1 * body.length
                and not beyond_end[j]
            ]
            if not below:
                break
            chain.append(below[0])
            used.add(below[0])
        for segment, stroke in zip(_LEG_SEGMENTS, chain, strict=False):
            labels[stroke] = f"{prefix}_{segment}"
    if neck_head is None and _faces_left(labels, links, contacts):
        # The hind leg's knee says the front is on the left: swap front and back legs.
        swap = {"fore": "rear", "rear": "fore"}
        for i, label in enumerate(labels):
            if label is not None and label.split("_")[0] in swap:
                head, _, segment = label.partition("_")
                labels[i] = f"{swap[head]}_{segment}"
    return _annotations_inside(labels, links, contacts, candidates, settings)


#: A knee this far out of the line from hip to hock (fraction of upper + lower leg) is bent.
_KNEE_BEND = 0.05


def _faces_left(
    labels: Sequence[str | None], links: Sequence[LinkGeometry], contacts: Contacts
) -> bool:
    """True when the legs named so far bend like hind legs of an animal facing left.

    A hind leg's knee points forward, out of the line from hip to hock; a
    foreleg is nearly straight. The leg that bends most, when it bends
    clearly, is the hind leg and its knee the front.
    """
    bends: list[tuple[float, str]] = []  # (bend to +x, prefix)
    for prefix in ("fore", "rear"):
        if f"{prefix}_upper" not in labels or f"{prefix}_lower" not in labels:
            continue
        upper, lower = labels.index(f"{prefix}_upper"), labels.index(f"{prefix}_lower")
        knee = contacts.meeting[upper, lower]
        top = links[upper].furthest_end(knee)
        bottom = links[lower].furthest_end(knee)
        line = bottom - top
        size = links[upper].length + links[lower].length
        if float(np.linalg.norm(line)) <= 1e-9 or size <= 0:
            continue
        along = float((knee - top) @ line) / float(line @ line)
        across_x = float(knee[0] - (top[0] + along * line[0]))
        bends.append((across_x / size, prefix))
    if not bends:
        return False
    bend = max((item[0] for item in bends), key=abs)
    # Whatever it was named, the clearly bent leg is a hind leg; its knee points to the front.
    return bend <= -_KNEE_BEND


def _annotations_inside(
    labels: list[str | None],
    links: Sequence[LinkGeometry],
    contacts: Contacts,
    candidates: Sequence[int],
    settings: RecognitionSettings,
) -> list[str | None]:
    """``labels`` with the unplaced strokes lying inside the head or body as annotations."""
    holders = [j for j, label in enumerate(labels) if label in ("torso", "head")]
    for i in candidates:
        inside = any(contacts.inside[i, j] >= settings.annotation_inside for j in holders)
        if labels[i] is None and inside:
            labels[i] = ANNOTATION
    return labels


def explain_missing(labels: Sequence[str | None]) -> NotInterpretable | None:
    """The visitor's reason for what a partial reading lacks, or None if it lacks nothing."""
    found = {label for label in labels if label not in (None, ANNOTATION)}
    if "torso" not in found:
        return None
    if not {"neck", "head"} <= found:
        return NotInterpretable(Reason.of("no_head"))
    if "tail" not in found:
        return NotInterpretable(Reason.of("no_tail"))
    for prefix in ("fore", "rear"):
        if any(f"{prefix}_{segment}" not in found for segment in _LEG_SEGMENTS):
            return NotInterpretable(Reason.of(f"incomplete_{prefix}_leg"))
    if None in labels:
        return NotInterpretable(Reason.of("disconnected"))
    return None
