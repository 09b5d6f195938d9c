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
from itertools import combinations
from typing import Any

import numpy as np

from kiosk.errors import NotInterpretable
from kiosk.sketch.geometry import Contacts, LinkGeometry
from kiosk.sketch.model import Facing, RecognitionSettings

__all__ = ["LINK_COUNT", "Labelling", "find_duplicates", "label_links", "parts_so_far"]

#: Links of a complete drawing.
LINK_COUNT = 12

_LEG_SEGMENTS = ("upper", "lower", "heel", "toes")

#: How many of the best chains of each kind are combined.
_KEEP_LEGS = 7
_KEEP_HEADS = 5
_KEEP_TAILS = 5

#: Cost of leaving out a link-sized stroke as an annotation.
_LEFTOVER_WEIGHT = 1.2


@dataclass(frozen=True)
class Labelling:
    """A reading of the drawing: stroke index of each part, the rest annotations."""

    parts: dict[str, int]
    annotations: tuple[int, ...]
    facing: Facing
    cost: float
    extra: dict[str, Any] = field(default_factory=dict)


def parts_so_far(count: int) -> str:
    """The visitor's sentence for a drawing of ``count`` links, fewer than twelve."""
    missing = LINK_COUNT - count
    parts = "part" if count == 1 else "parts"
    more = "one more" if missing == 1 else f"{missing} more"
    return f"{count} {parts} so far, {more}."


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
        raise NotInterpretable(parts_so_far(len(candidate_list)), "too_few_parts")
    gap = contacts.gap.tolist()
    position = contacts.position.tolist()
    inside = contacts.inside
    length = [link.length for link in links]
    centre_y = [float(link.centre[1]) for link in links]
    low = [float(link.samples[:, 1].max()) for link in links]
    round_ = [link.roundness >= settings.round_ratio for link in links]
    area_like = [link.area_like for link in links]

    def end_cost(link: int, other: int) -> float:
        """0 when ``link`` meets ``other`` at one end of its axis, up to 1 in its middle."""
        if round_[link]:
            return 0.2
        return 1.0 - min(abs(position[link][other]), 1.0)

    def through_cost(link: int, before: int, after: int) -> float:
        """0 when ``link`` meets its neighbours at opposite ends of its axis."""
        if round_[link]:
            # A round blob has no axis to pass a chain along: a head, a paw, rarely a neck.
            return 0.6
        return 1.0 - min(abs(position[link][before] - position[link][after]), 2.0) / 2.0

    # Torso hypotheses: the longest and the largest strokes.
    by_length = sorted(candidate_list, key=lambda i: -length[i])
    by_area = sorted(
        candidate_list, key=lambda i: -(length[i] * max(links[i].half_width, 0.1 * length[i]))
    )
    torsos: list[int] = []
    for i in by_length[:3] + by_area[:3]:
        if i not in torsos:
            torsos.append(i)

    best: Labelling | None = None
    best_progress = _Progress()
    candidate_set = set(candidate_list)
    for torso in torsos:
        reference = length[torso]
        # Small links (a dachshund's toes) need a tolerance of their own size.
        pair_tolerance = [
            [
                settings.gap_tolerance * min(reference, 2.5 * max(length[i], length[j]))
                for j in range(len(links))
            ]
            for i in range(len(links))
        ]
        neighbours = {
            i: [j for j in candidate_list if j != i and gap[i][j] <= pair_tolerance[i][j]]
            for i in candidate_list
        }

        def closeness(a: int, b: int, pair_tolerance: list[list[float]] = pair_tolerance) -> float:
            return gap[a][b] / max(pair_tolerance[a][b], 1e-9)

        torso_inside = inside[:, torso]
        area_parents = [j for j in candidate_list if area_like[j] and j != torso]

        def leftover_cost(
            stroke: int,
            torso: int = torso,
            reference: float = reference,
            area_parents: list[int] = area_parents,
        ) -> float:
            """What leaving ``stroke`` out as an annotation costs."""
            enclosed = float(inside[stroke, torso])
            for parent in area_parents:
                if parent != stroke:
                    enclosed = max(enclosed, float(inside[stroke, parent]))
            if enclosed >= settings.annotation_inside:
                return 0.0
            return _LEFTOVER_WEIGHT * min(1.0, length[stroke] / (0.4 * reference))

        leftover = {i: leftover_cost(i) for i in candidate_list}

        def inside_penalty(stroke: int, torso_inside: np.ndarray = torso_inside) -> float:
            """A link that lies inside the torso is more likely a stripe."""
            fraction = float(torso_inside[stroke])
            limit = settings.annotation_inside
            return 0.0 if fraction <= limit else 3.0 * (fraction - limit) / (1.0 - limit)

        # Leg chains hanging from the torso.
        legs: list[tuple[float, tuple[int, int, int, int]]] = []
        torso_link = links[torso]
        downward = torso_link.normal if torso_link.normal[1] >= 0 else -torso_link.normal
        for upper in neighbours[torso]:
            # Legs hang below the torso axis (which may slope, with long forelegs).
            if float((links[upper].centre - torso_link.centre) @ downward) <= 0.0:
                continue
            for lower in neighbours[upper]:
                if lower == torso:
                    continue
                for heel in neighbours[lower]:
                    if heel in (torso, upper):
                        continue
                    for toes in neighbours[heel]:
                        if toes in (torso, upper, lower):
                            continue
                        chain = (upper, lower, heel, toes)
                        cost = (
                            closeness(torso, upper)
                            + closeness(upper, lower)
                            + closeness(lower, heel)
                            + closeness(heel, toes)
                        )
                        cost += through_cost(upper, torso, lower)
                        cost += through_cost(lower, upper, heel)
                        cost += through_cost(heel, lower, toes)
                        cost += end_cost(toes, heel) + end_cost(upper, torso)
                        lows = [low[i] for i in chain]
                        centres = [centre_y[i] for i in chain]
                        for k in range(3):
                            cost += 4.0 * max(0.0, lows[k] - lows[k + 1]) / reference
                            cost += 4.0 * max(0.0, centres[k] - centres[k + 1]) / reference
                        cost += sum(inside_penalty(i) for i in chain)
                        cost -= sum(leftover[i] for i in chain)
                        legs.append((cost, chain))
        legs.sort()
        legs = legs[:_KEEP_LEGS]

        heads: list[tuple[float, tuple[int, int]]] = []
        link_centres = np.stack([link.centre for link in links])
        away = torso_link.area_distance(link_centres).tolist()
        for neck in neighbours[torso]:
            for head in neighbours[neck]:
                if head == torso:
                    continue
                cost = closeness(torso, neck) + closeness(neck, head)
                cost += end_cost(torso, neck) + through_cost(neck, torso, head)
                cost += end_cost(head, neck)
                cost += inside_penalty(neck) + inside_penalty(head)
                # The head is the far end of the chain, further from the body than the neck.
                if away[head] < away[neck]:
                    cost += 1.0
                cost -= leftover[neck] + leftover[head]
                heads.append((cost, (neck, head)))
        heads.sort()
        heads = heads[:_KEEP_HEADS]

        tails: list[tuple[float, int]] = []
        for tail in neighbours[torso]:
            cost = closeness(torso, tail) + end_cost(torso, tail) + end_cost(tail, torso)
            cost += inside_penalty(tail) - leftover[tail]
            tails.append((cost, tail))
        tails.sort()
        tails = tails[:_KEEP_TAILS]

        progress = _Progress(
            legs=_disjoint_leg_count(legs), heads=len(heads), tails=len(tails), complete=False
        )
        base = sum(leftover.values()) - leftover[torso]
        for (cost_a, leg_a), (cost_b, leg_b) in combinations(legs, 2):
            if set(leg_a) & set(leg_b):
                continue
            ground = max(low[leg_a[3]], low[leg_b[3]])
            for cost_h, (neck, head) in heads:
                if neck in leg_a or neck in leg_b or head in leg_a or head in leg_b:
                    continue
                side = 1.0 if position[torso][neck] >= 0 else -1.0
                along_a = side * position[torso][leg_a[0]]
                along_b = side * position[torso][leg_b[0]]
                fore, rear = (leg_a, leg_b) if along_a >= along_b else (leg_b, leg_a)
                along_fore, along_rear = max(along_a, along_b), min(along_a, along_b)
                # A head resting lower than the feet is not a standing animal's head.
                head_cost = 3.0 * max(0.0, low[head] - ground + 0.05 * reference) / reference
                for cost_t, tail in tails:
                    if tail in (neck, head) or tail in leg_a or tail in leg_b:
                        continue
                    along_tail = side * position[torso][tail]
                    if along_tail >= 0:
                        continue
                    order = (
                        max(0.0, along_tail - along_rear - 0.15)
                        + max(0.0, along_rear - along_fore)
                        + max(0.0, along_fore - side * position[torso][neck] - 0.15)
                    )
                    total = base + cost_a + cost_b + cost_h + cost_t + head_cost + 3.0 * order
                    progress.complete = True
                    if best is None or total < best.cost - 1e-12:
                        parts = {"torso": torso, "neck": neck, "head": head, "tail": tail}
                        for prefix, chain in (("fore", fore), ("rear", rear)):
                            for segment, stroke in zip(_LEG_SEGMENTS, chain, strict=True):
                                parts[f"{prefix}_{segment}"] = stroke
                        used = set(parts.values())
                        neck_x = float(contacts.meeting[torso, neck][0])
                        tail_x = float(contacts.meeting[torso, tail][0])
                        best = Labelling(
                            parts=parts,
                            annotations=tuple(i for i in range(len(links)) if i not in used),
                            facing="right" if neck_x >= tail_x else "left",
                            cost=float(total),
                        )
        if _better_progress(progress, best_progress):
            best_progress = progress
    del candidate_set
    if best is None:
        raise _explain_failure(best_progress)
    return best


def _disjoint_leg_count(legs: list[tuple[float, tuple[int, int, int, int]]]) -> int:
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
        return NotInterpretable(
            "Draw two legs, each in four strokes from the body down to the ground:"
            " upper leg, lower leg, heel and toes.",
            "no_legs",
        )
    if progress.heads == 0:
        return NotInterpretable("Draw a neck and a head at one end of the body.", "no_head")
    if progress.tails == 0:
        return NotInterpretable("Draw a tail at the other end of the body.", "no_tail")
    return NotInterpretable(
        "The neck and the tail must be at opposite ends of the body.", "no_consistent_reading"
    )
