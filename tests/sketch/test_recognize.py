"""recognize(): labels and joints of generated drawings, and its errors."""

from __future__ import annotations

import numpy as np
import pytest

from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.sketch.model import BONES, JOINT_NAMES, PART_NAMES, Character
from kiosk.sketch.recognize import recognize
from kiosk.strokes import Stroke
from tests.characters import make_cat
from tests.sketch.synthetic import PRESETS, STYLES, make_drawing, random_proportions


def _joint_error(character: Character, truth: np.ndarray, torso_length: float) -> float:
    """Median joint error as a fraction of the torso length."""
    return float(np.median(np.linalg.norm(character.joints - truth, axis=1)) / torso_length)


def test_the_reports_standard_drawing_is_read_exactly() -> None:
    rng = np.random.default_rng(3)
    drawing = make_drawing(rng)
    character = recognize(drawing.strokes)
    assert character.parts == drawing.parts
    assert character.facing == "right"
    assert character.joints.shape == (len(JOINT_NAMES), 2)
    assert character.ends.shape == (6, 2)
    assert character.bones == list(BONES)
    assert _joint_error(character, drawing.joints, drawing.torso_length) < 0.02
    toes = [drawing.strokes[drawing.parts[p]].points for p in ("fore_toes", "rear_toes")]
    assert character.ground_y == pytest.approx(max(float(t[:, 1].max()) for t in toes))
    torso_top = float(drawing.strokes[drawing.parts["torso"]].points[:, 1].min())
    assert character.standing_height == pytest.approx(character.ground_y - torso_top)


def test_the_hand_built_cat_is_read_with_its_parts() -> None:
    cat = make_cat()
    character = recognize(cat.strokes)
    assert character.parts == cat.parts
    assert character.facing == "right"
    assert character.ground_y == pytest.approx(800.0, abs=1.0)


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_labels_over_proportions_and_styles(preset: str) -> None:
    rng = np.random.default_rng(sum(map(ord, preset)))
    right = 0
    errors = []
    trials = 25
    for _ in range(trials):
        drawing = make_drawing(
            rng,
            random_proportions(rng, preset),
            styles=STYLES,
            torso_style=None,
            head_style=None,
            shuffle=True,
            reverse=True,
        )
        character = recognize(drawing.strokes)
        right += character.parts == drawing.parts and character.facing == drawing.facing
        errors.append(_joint_error(character, drawing.joints, drawing.torso_length))
    assert right >= trials - 1
    assert float(np.median(errors)) < 0.05


def test_a_drawing_is_never_changed() -> None:
    drawing = make_drawing(np.random.default_rng(5))
    copies = [s.points.copy() for s in drawing.strokes]
    character = recognize(drawing.strokes)
    assert character.strokes is drawing.strokes or list(character.strokes) == drawing.strokes
    for stroke, copy in zip(drawing.strokes, copies, strict=True):
        np.testing.assert_array_equal(stroke.points, copy)


def test_eleven_parts_ask_for_one_more() -> None:
    drawing = make_drawing(np.random.default_rng(6))
    with pytest.raises(NotInterpretable) as error:
        recognize(drawing.strokes[:11])
    assert error.value.code == "too_few_parts"
    assert error.value.message == "11 parts so far, one more."


def test_no_strokes_is_unusable() -> None:
    with pytest.raises(UnusableInput):
        recognize([])


def test_nan_coordinates_are_unusable() -> None:
    drawing = make_drawing(np.random.default_rng(7))
    points = drawing.strokes[4].points.copy()
    points[3, 0] = np.nan
    strokes = list(drawing.strokes)
    strokes[4] = Stroke.from_points(points)
    with pytest.raises(UnusableInput, match="stroke 4"):
        recognize(strokes)


def test_single_points_only_are_unusable() -> None:
    with pytest.raises(UnusableInput, match="single point"):
        recognize([Stroke.from_points([[float(i), 2.0]]) for i in range(12)])


def test_every_part_name_is_given_a_stroke() -> None:
    drawing = make_drawing(np.random.default_rng(8))
    character = recognize(drawing.strokes)
    assert sorted(character.parts) == sorted(PART_NAMES)
    assert sorted(character.parts.values()) == list(range(12))
