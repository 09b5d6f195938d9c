"""Which animal a drawing shows, from its proportions: cat, dog, horse, ...

A recognised :class:`~kiosk.sketch.model.Character` is reduced to a few
measures that do not depend on the drawing's size, position or facing
(:func:`proportions`), each a length over the torso bone (``root`` to
``spine_3``) unless said otherwise:

``legs``
    the drawn leg, shoulder or hip down to the toe joint along its three
    links, mean of the fore and the rear leg: a dachshund's are a quarter of
    its torso, a horse's longer than it;
``height``
    the standing height H (ground to the top of the back);
``neck``
    the neck link, head joint to neck joint: a horse's is long;
``head``
    the head link, head joint to the far end of the head stroke: a kitten's
    head is big for its body;
``head_width``
    the head stroke's width across its axis over its length (only when the
    head is drawn as an outline, not a line): a kitten's head is round;
``tail_rise``
    the sine of the tail's angle above the horizontal, from ``tail_1`` to the
    tail's end (-1 hangs straight down, 1 straight up): a horse's tail hangs.

Each species' looks (:class:`Look`) are prototypes: a typical value and a
spread for some of these measures, from the species' body-plan data. A
look's score is a Gaussian likelihood, ``exp(-d^2 / 2)`` with ``d^2`` the
sum over its measures of ``((value - typical) / spread)^2``; the scores of a
species' looks add up, and the species' scores are normalised to sum to 1.
:func:`classify` returns the best species, its best look (``kitten`` is a
look of ``cat``) and the scores.

Pure: numpy only; the looks come in as plain data (:mod:`kiosk.bodyplans`
reads them).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from kiosk.sketch.model import Character

__all__ = ["MEASURES", "Look", "SpeciesGuess", "classify", "proportions"]

#: The measures :func:`proportions` returns, in order.
MEASURES: tuple[str, ...] = ("legs", "height", "neck", "head", "head_width", "tail_rise")


@dataclass(frozen=True)
class Look:
    """How one form of a species is drawn: ``measures`` maps a measure to (typical, spread)."""

    species: str
    form: str
    measures: Mapping[str, tuple[float, float]]
    prior: float = 1.0


@dataclass(frozen=True)
class SpeciesGuess:
    """The species a drawing most looks like, its best-matching form and every species' score."""

    species: str
    form: str
    scores: Mapping[str, float]
    measures: Mapping[str, float]


def _length(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.hypot(*(np.asarray(b, dtype=float) - np.asarray(a, dtype=float))))


def _width_across(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Extent of ``points`` ``(N, 2)`` across the line from ``a`` to ``b``."""
    axis = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    norm = float(np.hypot(*axis))
    if norm < 1e-9 or len(points) < 3:
        return 0.0
    normal = np.array([-axis[1], axis[0]]) / norm
    across = (np.asarray(points, dtype=float) - a) @ normal
    return float(np.percentile(across, 97) - np.percentile(across, 3))


def proportions(character: Character) -> dict[str, float]:
    """The drawing's measures (see the module docstring); ``head_width`` is NaN for a line head."""
    torso = max(_length(character.joint("root"), character.joint("spine_3")), 1e-6)
    legs = []
    for base, chain in (
        ("fore_near_shoulder", ("fore_near_elbow", "fore_near_wrist", "fore_near_toe")),
        ("rear_near_hip", ("rear_near_knee", "rear_near_hock", "rear_near_toe")),
    ):
        points = [character.joint(base)] + [character.joint(n) for n in chain]
        legs.append(sum(_length(p, q) for p, q in itertools.pairwise(points)))
    head, head_end = character.joint("head"), character.end("head_end")
    head_length = _length(head, head_end)
    head_width = math.nan
    if "head" in character.parts and head_length > 1e-6:
        stroke = character.strokes[character.parts["head"]]
        width = _width_across(np.asarray(stroke.points, dtype=float), head, head_end)
        # A line head has no width to speak of: leave the measure out.
        if width > 0.2 * head_length:
            head_width = width / head_length
    tail = np.asarray(character.end("tail_end"), dtype=float) - character.joint("tail_1")
    tail_rise = float(-tail[1] / max(float(np.hypot(*tail)), 1e-6))
    return {
        "legs": float(np.mean(legs)) / torso,
        "height": float(character.standing_height) / torso,
        "neck": _length(character.joint("neck"), head) / torso,
        "head": head_length / torso,
        "head_width": head_width,
        "tail_rise": tail_rise,
    }


def classify(character: Character, looks: Sequence[Look]) -> SpeciesGuess:
    """The species ``character`` most looks like among ``looks`` (see the module docstring)."""
    if not looks:
        raise ValueError("no looks to classify against")
    measures = proportions(character)
    return classify_measures(measures, looks)


def classify_measures(measures: Mapping[str, float], looks: Sequence[Look]) -> SpeciesGuess:
    """:func:`classify` on already measured proportions."""
    log_scores = []
    for look in looks:
        d2 = 0.0
        for name, (typical, spread) in look.measures.items():
            value = measures.get(name, math.nan)
            if math.isfinite(value):
                d2 += ((value - typical) / max(spread, 1e-6)) ** 2
        log_scores.append(math.log(max(look.prior, 1e-12)) - d2 / 2.0)
    best = max(log_scores)
    weights = [math.exp(s - best) for s in log_scores]
    species: dict[str, float] = {}
    for look, weight in zip(looks, weights, strict=True):
        species[look.species] = species.get(look.species, 0.0) + weight
    total = sum(species.values())
    scores = {name: value / total for name, value in species.items()}
    winner = max(scores, key=lambda name: scores[name])
    form = max(
        (pair for pair in zip(looks, weights, strict=True) if pair[0].species == winner),
        key=lambda pair: pair[1],
    )[0].form
    return SpeciesGuess(species=winner, form=form, scores=scores, measures=dict(measures))
