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

__all__ = [
    "ANNOTATION",
    "LINK_COUNT",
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
_KEEP_HEADS = 8
_KEEP_TAILS = 6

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
    side_of = contacts.end_side.tolist()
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
        return 1.0 - min(abs(side_of[link][other]), 1.0)

    def through_cost(link: int, before: int, after: int) -> float:
        """0 when ``link`` meets its neighbours at opposite ends of its axis."""
        cost = 1.0 - min(abs(side_of[link][before] - side_of[link][after]), 2.0) / 2.0
        if round_[link]:
            # A round blob has little axis to pass a chain along: trust it less.
            trust = max(0.0, (0.95 - links[link].roundness) / (0.95 - settings.round_ratio))
            return trust * cost + (1.0 - trust) * 0.6
        return cost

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
            neighbours: dict[int, list[int]] = neighbours,
        ) -> float:
            """What leaving ``stroke`` out as an annotation costs."""
            enclosed = float(inside[stroke, torso])
            for parent in area_parents:
                if parent != stroke:
                    enclosed = max(enclosed, float(inside[stroke, parent]))
            if enclosed >= settings.annotation_inside:
                return 0.0
            outside = 1.0 - enclosed / settings.annotation_inside
            # A stroke joining two others end to end is a link left out, not an ear.
            bridging = 0.0
            for a, b in combinations(neighbours[stroke], 2):
                spread = abs(side_of[stroke][a] - side_of[stroke][b]) / 2.0
                bridging = max(bridging, min(1.0, spread))
            size = min(1.0, length[stroke] / (0.4 * reference))
            return _LEFTOVER_WEIGHT * size * outside * (0.3 + 1.4 * bridging)

        leftover = {i: leftover_cost(i) for i in candidate_list}

        def inside_penalty(stroke: int, torso_inside: np.ndarray = torso_inside) -> float:
            """A link that lies inside the torso is more likely a stripe."""
            fraction = float(torso_inside[stroke])
            limit = max(settings.annotation_inside, 0.8)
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
                        legs.append((cost, chain))
        # Prune by how well each chain fits on its own, then count what it leaves out.
        legs.sort()
        legs = [(c - sum(leftover[i] for i in chain), chain) for c, chain in legs[:_KEEP_LEGS]]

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
                # A head lies beyond its neck, not over it (as a whisker over a head does).
                cost += 2.0 * float(inside[head, neck])
                # The head is the far end of the chain, further from the body than the neck.
                if away[head] < away[neck]:
                    cost += 1.0
                heads.append((cost, (neck, head)))
        heads.sort()
        heads = [(c - leftover[n] - leftover[h], (n, h)) for c, (n, h) in heads[:_KEEP_HEADS]]

        tails: list[tuple[float, int]] = []
        for tail in neighbours[torso]:
            cost = closeness(torso, tail) + end_cost(torso, tail) + end_cost(tail, torso)
            cost += inside_penalty(tail)
            tails.append((cost, tail))
        tails.sort()
        tails = [(c - leftover[t], t) for c, t in tails[:_KEEP_TAILS]]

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


def partial_labels(
    links: Sequence[LinkGeometry],
    contacts: Contacts,
    candidates: Sequence[int],
    settings: RecognitionSettings,
) -> list[str | None]:
    """A greedy, forgiving reading of an unfinished drawing: a label per link or None.

    The largest stroke is the body; strokes touching it below its axis start
    legs (chains give upper, lower, heel, toes), a stroke at one end with
    another beyond it is the neck (and that one the head), a lone one at the
    other end the tail; small strokes inside the head or body are
    :data:`ANNOTATION`. Indices are those of ``links``.
    """
    labels: list[str | None] = [None] * len(links)
    for i in range(len(links)):
        if i not in candidates:
            labels[i] = ANNOTATION
    if not candidates:
        return labels
    torso = max(
        candidates, key=lambda i: links[i].length * max(links[i].half_width, 0.1 * links[i].length)
    )
    labels[torso] = "torso"
    body = links[torso]
    tolerance = settings.gap_tolerance * body.length
    gap = contacts.gap
    downward = body.normal if body.normal[1] >= 0 else -body.normal
    rest = [i for i in candidates if i != torso]

    def neighbours(i: int, exclude: set[int]) -> list[int]:
        near = [j for j in rest if j not in exclude and gap[i, j] <= tolerance]
        return sorted(near, key=lambda j: gap[i, j])

    attached = neighbours(torso, set())
    hanging = [i for i in attached if float((links[i].centre - body.centre) @ downward) > 0]
    ends = [i for i in attached if i not in hanging]
    # Which end is the front: the one with a neck carrying a head, else facing right.
    front = 1.0 if body.axis[0] >= 0 else -1.0
    used = {torso}
    neck_head: tuple[int, int] | None = None
    for i in sorted(ends, key=lambda j: gap[torso, j]):
        beyond = [j for j in neighbours(i, {torso, *hanging}) if j not in ends]
        if beyond:
            neck_head = (i, beyond[0])
            front = 1.0 if contacts.position[torso, i] >= 0 else -1.0
            break
    if neck_head is not None:
        labels[neck_head[0]], labels[neck_head[1]] = "neck", "head"
        used.update(neck_head)
    for i in ends:
        if i in used:
            continue
        if front * contacts.position[torso, i] < 0 and "tail" not in labels:
            labels[i] = "tail"
            used.add(i)
    for top in sorted(hanging, key=lambda j: gap[torso, j]):
        if top in used:
            continue
        prefix = "fore" if front * contacts.position[torso, top] >= 0 else "rear"
        if f"{prefix}_upper" in labels:
            continue
        chain = [top]
        used.add(top)
        while len(chain) < len(_LEG_SEGMENTS):
            below = [
                j
                for j in neighbours(chain[-1], used)
                if links[j].centre[1] >= links[chain[-1]].centre[1] - 0.1 * body.length
            ]
            if not below:
                break
            chain.append(below[0])
            used.add(below[0])
        for segment, stroke in zip(_LEG_SEGMENTS, chain, strict=False):
            labels[stroke] = f"{prefix}_{segment}"
    # Unplaced strokes lying inside the head or body are annotations.
    for i in candidates:
        if labels[i] is None:
            holders = [j for j, label in enumerate(labels) if label in ("torso", "head")]
            if any(contacts.inside[i, j] >= settings.annotation_inside for j in holders):
                labels[i] = ANNOTATION
    return labels


def explain_missing(labels: Sequence[str | None]) -> NotInterpretable | None:
    """The visitor's sentence for what a partial reading lacks, or None if it lacks nothing."""
    found = {label for label in labels if label not in (None, ANNOTATION)}
    if "torso" not in found:
        return None
    if not {"neck", "head"} <= found:
        return NotInterpretable("Draw a neck and a head at one end of the body.", "no_head")
    if "tail" not in found:
        return NotInterpretable("Draw a tail at the other end of the body.", "no_tail")
    for prefix, name in (("fore", "front"), ("rear", "back")):
        if any(f"{prefix}_{segment}" not in found for segment in _LEG_SEGMENTS):
            return NotInterpretable(
                f"The {name} leg needs four strokes from the body down to the ground:"
                " upper leg, lower leg, heel and toes.",
                f"incomplete_{prefix}_leg",
            )
    if None in labels:
        return NotInterpretable("Make each part touch the one it joins.", "disconnected")
    return None
