"""Read twelve strokes (and any annotations) into a labelled 26-joint :class:`Character`.

:func:`recognize` is the one entry point: geometry of every stroke
(:mod:`kiosk.sketch.geometry`), the labelling by structure
(:mod:`kiosk.sketch.labels`), the skeleton (:mod:`kiosk.sketch.skeleton`),
then checks that the animal stands: feet on one ground line, legs that do not
cross. Degenerate input raises :class:`~kiosk.errors.UnusableInput`; a drawing
with no consistent reading raises :class:`~kiosk.errors.NotInterpretable`
with a sentence the visitor can act on. The strokes are never changed: the
visitor can add a stroke or undo one and try again.

Pure: numpy and scipy only; no files, no clocks.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.reasons import Reason
from kiosk.sketch.geometry import Contacts, LinkGeometry, contact_table, link_geometries
from kiosk.sketch.labels import (
    LINK_COUNT,
    Labelling,
    explain_missing,
    find_duplicates,
    label_links,
    partial_labels,
    parts_so_far,
)
from kiosk.sketch.model import Character, RecognitionSettings
from kiosk.sketch.skeleton import build_character
from kiosk.strokes import Stroke

__all__ = [
    "MAX_COORDINATE",
    "MAX_STROKES",
    "check_strokes",
    "duplicate_message",
    "link_candidates",
    "recognize",
    "too_many_strokes",
]

#: The most strokes a drawing may have (twelve links and many annotations). The
#: contact table's time grows with the square of the strokes, so a drawing of
#: hundreds of strokes is refused with a sentence rather than read for seconds.
MAX_STROKES = 100
#: The farthest a point may be from the origin, in pixels (far off any screen); beyond
#: it the geometry's squares overflow.
MAX_COORDINATE = 1e6


def too_many_strokes(count: int) -> NotInterpretable:
    """The visitor's reason for a drawing of more than :data:`MAX_STROKES` strokes."""
    return NotInterpretable(Reason.of("too_many_parts", count=count, most=MAX_STROKES))


def check_strokes(strokes: Sequence[Stroke]) -> None:
    """Raise :class:`UnusableInput` for input nothing can be read from."""
    if len(strokes) == 0:
        raise UnusableInput("the drawing has no strokes")
    for index, stroke in enumerate(strokes):
        points = np.asarray(stroke.points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 2 or len(points) == 0:
            raise UnusableInput(f"stroke {index} has no points")
        if not np.all(np.isfinite(points)):
            raise UnusableInput(f"stroke {index} has NaN or infinite coordinates")
        if float(np.abs(points).max()) > MAX_COORDINATE:
            raise UnusableInput(
                f"stroke {index} has a point more than {MAX_COORDINATE:g} pixels away"
            )
    if all(stroke.path_length <= 0.0 for stroke in strokes):
        raise UnusableInput("every stroke is a single point: there is nothing to recognise")


def link_candidates(
    links: Sequence[LinkGeometry], contacts: Contacts
) -> tuple[list[int], list[tuple[int, int]]]:
    """Strokes that may be links (not dots, not a copy of another), and the copies found."""
    extent = max(link.length for link in links)
    candidates = [i for i, link in enumerate(links) if link.length > 0.01 * extent]
    duplicates = find_duplicates(links, contacts, candidates)
    for a, b in duplicates:
        # Keep the longer of the two as the link; the other is read as an annotation.
        drop = a if links[a].length < links[b].length else b
        if drop in candidates:
            candidates.remove(drop)
    return candidates, duplicates


def duplicate_message(links: Sequence[LinkGeometry], pair: tuple[int, int]) -> NotInterpretable:
    """The visitor's reason for two strokes drawn over each other."""
    middle = np.mean([link.centre[1] for link in links])
    if all(links[i].centre[1] > middle for i in pair):
        return NotInterpretable(Reason.of("same_leg"))
    return NotInterpretable(Reason.of("duplicate_stroke"))


def _check_standing(
    character: Character,
    links: Sequence[LinkGeometry],
    contacts: Contacts,
    labelling: Labelling,
    settings: RecognitionSettings,
) -> None:
    """Raise ``not_standing`` or ``crossed_legs`` for a reading that is not a standing animal."""
    parts = labelling.parts
    strokes = character.strokes
    fore_low = float(np.max(strokes[parts["fore_toes"]].points[:, 1]))
    rear_low = float(np.max(strokes[parts["rear_toes"]].points[:, 1]))
    height = character.standing_height
    torso = links[parts["torso"]]
    # A round body has no axis to be steep; its feet and legs still tell.
    steep = torso.roundness < settings.round_ratio and abs(torso.axis[1]) > np.sin(np.radians(45))
    feet_apart = abs(
        float(np.max(strokes[parts["fore_toes"]].points[:, 0]))
        - float(np.max(strokes[parts["rear_toes"]].points[:, 0]))
    )
    # A drawing tilted a few degrees lifts one foot a little above the other.
    level = settings.ground_tolerance * height + np.tan(np.radians(6.0)) * feet_apart
    if height <= 0 or abs(fore_low - rear_low) > level or steep:
        raise NotInterpretable(Reason.of("not_standing"))
    direction = character.direction
    fore_toe = character.joint("fore_near_toe")[0] * direction
    rear_toe = character.joint("rear_near_toe")[0] * direction
    fore_top = character.joint("spine_3")[0] * direction
    rear_top = character.joint("root")[0] * direction
    crossing = (fore_toe - rear_toe) * (fore_top - rear_top) < 0
    if not crossing:
        tolerance = 0.02 * links[parts["torso"]].length
        fore = [parts[f"fore_{s}"] for s in ("lower", "heel", "toes")]
        rear = [parts[f"rear_{s}"] for s in ("lower", "heel", "toes")]
        crossing = bool(np.min(contacts.gap[np.ix_(fore, rear)]) <= tolerance)
    if crossing:
        raise NotInterpretable(Reason.of("crossed_legs"))


#: Quarter and half turns (y down): a drawing that reads once turned is not standing.
_TURNS = (
    np.array([[-1.0, 0.0], [0.0, -1.0]]),
    np.array([[0.0, -1.0], [1.0, 0.0]]),
    np.array([[0.0, 1.0], [-1.0, 0.0]]),
)


def _reads_turned(
    strokes: Sequence[Stroke], candidates: Sequence[int], settings: RecognitionSettings
) -> bool:
    """True when the drawing has a consistent reading once turned upright."""
    for turn in _TURNS:
        turned = [Stroke(s.points @ turn.T, s.times, s.pressure) for s in strokes]
        links = link_geometries(turned)
        try:
            label_links(links, contact_table(links), candidates, settings)
        except NotInterpretable:
            continue
        return True
    return False


def recognize(
    strokes: Sequence[Stroke],
    settings: RecognitionSettings | None = None,
    jump_line_factor: float = 1.0,
) -> Character:
    """The labelled skeleton of a drawing of a quadruped in side view.

    ``strokes`` in drawing order: twelve links in any order and direction,
    plus any annotations drawn at any moment. Raises
    :class:`~kiosk.errors.UnusableInput` for degenerate input (no strokes,
    NaN coordinates, only single points) and
    :class:`~kiosk.errors.NotInterpretable` (with a ``code``) for a drawing
    with no consistent reading or more than :data:`MAX_STROKES` strokes.
    """
    settings = settings or RecognitionSettings()
    check_strokes(strokes)
    if len(strokes) > MAX_STROKES:
        raise too_many_strokes(len(strokes))
    links = link_geometries(strokes)
    contacts = contact_table(links)
    candidates, duplicates = link_candidates(links, contacts)
    if len(candidates) < LINK_COUNT:
        if duplicates and len(candidates) + len(duplicates) >= LINK_COUNT:
            raise duplicate_message(links, duplicates[0])
        raise NotInterpretable(parts_so_far(len(candidates)))
    try:
        labelling = label_links(links, contacts, candidates, settings)
    except NotInterpretable as failure:
        if failure.code == "too_busy":
            raise  # turned, the drawing would be as busy
        if duplicates:
            raise duplicate_message(links, duplicates[0]) from None
        if _reads_turned(strokes, candidates, settings):
            raise NotInterpretable(Reason.of("not_standing")) from None
        # Say what is missing from the closest partial reading, when that is clear.
        missing = explain_missing(partial_labels(links, contacts, candidates, settings))
        raise (missing or failure) from None
    character = build_character(strokes, links, contacts, labelling, settings, jump_line_factor)
    _check_standing(character, links, contacts, labelling, settings)
    character.annotations = bind_annotations(labelling, contacts, links)
    character.extra["duplicates"] = duplicates
    return character


#: An annotation point this close to a part (torso lengths) touches it.
_TOUCH = 0.04


def bind_annotations(
    labelling: Labelling,
    contacts: Contacts,
    links: Sequence[LinkGeometry] | None = None,
) -> dict[int, str]:
    """Each annotation stroke -> the part it belongs to.

    An annotation goes with the part it touches along most of itself (points
    within a small distance of the part, inside it for a closed shape), so an
    ear at the base of the head that also grazes the neck goes with the head,
    and a stripe reaching out of the body with the torso. One that touches
    nothing goes with the part nearest to most of it (median distance), not
    on average, so one far end cannot pull it elsewhere. A line lying under
    the feet (a ground line) goes with the toes nearest to it, never with the
    body above it.
    """
    part_names = list(labelling.parts)
    part_strokes = np.array([labelling.parts[p] for p in part_names])
    reference = 1.0
    ground: float | None = None
    if links is not None:
        reference = links[labelling.parts["torso"]].length
        ground = max(
            float(links[labelling.parts[toes]].samples[:, 1].max())
            for toes in ("fore_toes", "rear_toes")
        )
    bound: dict[int, str] = {}
    for stroke in labelling.annotations:
        distance = contacts.point_distance[stroke][:, part_strokes]  # (M, P)
        nearest = np.median(distance, axis=0)
        if links is not None and ground is not None:
            samples = links[stroke].samples
            if float(np.median(samples[:, 1])) >= ground - _TOUCH * reference:
                # Under the feet: only the toes can own it.
                toes = [part_names.index(t) for t in ("fore_toes", "rear_toes")]
                pick = min(toes, key=lambda k: (float(nearest[k]), k))
                bound[int(stroke)] = part_names[pick]
                continue
        touching = (distance <= _TOUCH * reference).mean(axis=0) if links is not None else None
        if touching is not None and float(touching.max()) > 0.0:
            # Most touched first; between equally touched parts, the nearer.
            pick = min(range(len(part_names)), key=lambda k: (-touching[k], nearest[k], k))
        else:
            pick = int(np.argmin(nearest))
        bound[int(stroke)] = part_names[pick]
    return bound
