"""Species from the drawing's proportions: generated and hand-placed animals, every style."""

from __future__ import annotations

import numpy as np
import pytest

from kiosk import bodyplans
from kiosk.sketch.recognize import recognize
from kiosk.sketch.species import Look, classify_measures, proportions
from tests.sketch.hand_drawn import make_hand_drawn
from tests.sketch.synthetic import (
    SyntheticDrawing,
    make_drawing,
    random_proportions,
    styled_drawing,
)

SPECIES = {"cat": "cat", "kitten": "cat", "dachshund": "dog", "horse": "horse"}


def _styled(rng: np.random.Generator, preset: str, case: int) -> SyntheticDrawing:
    return styled_drawing(
        rng,
        preset,
        case,
        shuffle=True,
        reverse=True,
        marks=("ear", "whisker", "stripe"),
        scales=(0.5, 2.0),
        sloppy=(0.0, 0.6),
    )


def test_generated_animals_in_every_style_are_their_species() -> None:
    rng = np.random.default_rng(7)
    right = total = 0
    for preset, species in SPECIES.items():
        for case in range(5):
            drawing = _styled(rng, preset, case)
            guess = bodyplans.guess(recognize(drawing.strokes))
            total += 1
            right += guess.species == species
            assert sum(guess.scores.values()) == pytest.approx(1.0)
            assert all(0.0 <= s <= 1.0 for s in guess.scores.values())
    assert right / total >= 0.9


@pytest.mark.parametrize(
    ("name", "species"),
    [("cat", "cat"), ("kitten", "cat"), ("dachshund", "dog"), ("horse", "horse")],
)
def test_hand_placed_animals_are_their_species(name: str, species: str) -> None:
    rng = np.random.default_rng(11)
    for _ in range(2):
        guess = bodyplans.guess(recognize(make_hand_drawn(rng, name).strokes))
        assert guess.species == species
        assert guess.form == name


def test_proportions_do_not_depend_on_size_or_facing() -> None:
    rng = np.random.default_rng(3)
    drawing = make_drawing(np.random.default_rng(3), random_proportions(rng, "horse"))
    mirrored = make_drawing(
        np.random.default_rng(3),
        random_proportions(np.random.default_rng(3), "horse"),
        facing="left",
        scale=1.7,
    )
    a, b = proportions(recognize(drawing.strokes)), proportions(recognize(mirrored.strokes))
    for key in ("legs", "neck", "head", "tail_rise"):
        assert a[key] == pytest.approx(b[key], abs=0.03)


def test_a_missing_measure_is_left_out() -> None:
    looks = [
        Look("cat", "cat", {"legs": (0.8, 0.1), "head_width": (0.5, 0.1)}),
        Look("cat", "kitten", {"legs": (0.6, 0.1), "head_width": (0.8, 0.1)}),
        Look("horse", "horse", {"legs": (1.1, 0.1)}),
    ]
    guess = classify_measures({"legs": 0.62, "head_width": float("nan")}, looks)
    assert (guess.species, guess.form) == ("cat", "kitten")
