"""Live feedback while the visitor draws: which part each stroke probably is, and what is missing.

:func:`describe_progress` is called at every pen-up with all strokes so far.
Until there are twelve links it reads the drawing cautiously, since a wrong
name misleads the visitor more than no name: nothing is named until one
stroke is clearly the body (much longer and larger than any other stroke, and
something joined to it); then strokes joined closely to it below its axis
start legs, whose chains give upper, lower, heel and toes (a link is never
bridged over a missing one); a stroke rising from one end of the body with
another beyond it is the neck (and that one the head), one joined at the
other end the tail (before the head, legs are named for an animal facing
right unless a bent hind knee points left). Small strokes inside the head or
body are annotations.
Once there are twelve candidate links it runs the full
:func:`~kiosk.sketch.recognize.recognize` and reports its reading, or its
reason when the drawing has no consistent reading. Hints are
:class:`~kiosk.reasons.Reason` data (a code and values), which the kiosk
translates; nothing here is a sentence for the screen.

Cheap enough for every pen-up (a few milliseconds for a full drawing). Pure:
numpy and scipy only; never changes the strokes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.reasons import Reason
from kiosk.sketch.geometry import contact_table, link_geometries
from kiosk.sketch.labels import ANNOTATION, LINK_COUNT, partial_labels
from kiosk.sketch.model import PART_NAMES, Character, RecognitionSettings
from kiosk.sketch.recognize import (
    MAX_STROKES,
    duplicate_message,
    link_candidates,
    recognize,
    too_many_strokes,
)
from kiosk.strokes import Stroke

__all__ = ["SketchProgress", "describe_progress"]


@dataclass(frozen=True)
class SketchProgress:
    """What the kiosk shows after each stroke.

    ``labels`` has one entry per stroke, in drawing order: the probable part
    (a name of :data:`~kiosk.sketch.model.PART_NAMES`) or None, for an
    annotation or a stroke that cannot be placed yet; ``annotations`` are the
    indices of the strokes read as annotations (ears, whiskers, stripes,
    eyes). ``links`` counts the strokes that look like links (placed or not),
    at most twelve; ``missing`` lists the parts not yet found, in contract
    order; ``hint`` is what to tell the visitor, a :class:`~kiosk.reasons.Reason`
    (a code of :data:`~kiosk.reasons.ENGLISH`, as a
    :class:`~kiosk.errors.NotInterpretable` carries), or None. While fewer
    than twelve links are drawn the hint is None (the counter and the
    checklist say what is left) unless something is really wrong, such as two
    strokes drawn over each other. ``character`` is the recognised skeleton
    once the drawing is complete and consistent.
    """

    labels: tuple[str | None, ...]
    links: int
    missing: tuple[str, ...]
    hint: Reason | None
    annotations: tuple[int, ...] = ()
    character: Character | None = None
    total: int = LINK_COUNT

    @property
    def hint_code(self) -> str | None:
        """The hint's stable code, or None."""
        return None if self.hint is None else self.hint.code

    @property
    def counter(self) -> str:
        """``"7 of 12"``."""
        return f"{self.links} of {self.total}"

    @property
    def complete(self) -> bool:
        return self.character is not None


def _usable(stroke: Stroke) -> bool:
    points = np.asarray(stroke.points)
    return points.ndim == 2 and len(points) > 0 and bool(np.all(np.isfinite(points)))


def _progress(
    kinds: Sequence[str | None],
    links: int,
    missing: tuple[str, ...],
    hint: Reason | None,
    character: Character | None = None,
) -> SketchProgress:
    return SketchProgress(
        labels=tuple(None if kind == ANNOTATION else kind for kind in kinds),
        links=links,
        missing=missing,
        hint=hint,
        annotations=tuple(i for i, kind in enumerate(kinds) if kind == ANNOTATION),
        character=character,
    )


def describe_progress(
    strokes: Sequence[Stroke], settings: RecognitionSettings | None = None
) -> SketchProgress:
    """The probable part of each stroke, the counter, the missing parts and a hint."""
    settings = settings or RecognitionSettings()
    if not strokes:
        return _progress(
            (),
            0,
            PART_NAMES,
            Reason.of("start"),
        )
    usable = [i for i, s in enumerate(strokes) if _usable(s)]
    kinds: list[str | None] = [None] * len(strokes)
    if not usable or all(strokes[i].path_length <= 0 for i in usable):
        return _progress(
            [ANNOTATION if i in usable else None for i in range(len(strokes))],
            0,
            PART_NAMES,
            Reason.of("no_lines"),
        )
    if len(strokes) > MAX_STROKES:
        problem = too_many_strokes(len(strokes))
        return _progress(kinds, LINK_COUNT, (), problem.reason)
    hint: Reason | None = None
    if len(usable) >= LINK_COUNT and len(usable) == len(strokes):
        try:
            character = recognize(strokes, settings)
        except NotInterpretable as error:
            hint = error.reason
        except UnusableInput:
            pass
        else:
            for part, index in character.parts.items():
                kinds[index] = part
            for index in character.annotations:
                kinds[index] = ANNOTATION
            return _progress(kinds, LINK_COUNT, (), None, character)
    kept = [strokes[i] for i in usable]
    links = link_geometries(kept)
    contacts = contact_table(links)
    candidates, duplicates = link_candidates(links, contacts)
    if hint is not None and hint.code == "too_few_parts":
        hint = None  # counted again below, over the strokes that look like links
    for position, label in enumerate(partial_labels(links, contacts, candidates, settings)):
        kinds[usable[position]] = label
    found = {kind for kind in kinds if kind not in (None, ANNOTATION)}
    missing = tuple(part for part in PART_NAMES if part not in found)
    count = min(LINK_COUNT, sum(1 for kind in kinds if kind != ANNOTATION))
    if count < LINK_COUNT:
        # The visitor cannot be finished yet: the counter and checklist say enough, and a
        # hint now would only discourage. Only a real mistake is worth a sentence.
        hint = None
        if duplicates:
            hint = duplicate_message(links, duplicates[0]).reason
    elif hint is None and None in kinds:
        hint = Reason.of("disconnected")
    return _progress(kinds, count, missing, hint)
