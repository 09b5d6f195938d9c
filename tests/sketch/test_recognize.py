"""recognize(): labels and joints of generated drawings, and its errors."""

from __future__ import annotations

import random
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.sketch.model import BONES, JOINT_NAMES, PART_NAMES, Character
from kiosk.sketch.recognize import recognize
from kiosk.strokes import Stroke
from tests.characters import make_cat
from tests.sketch.synthetic import (
    PRESETS,
    STYLES,
    SyntheticDrawing,
    make_drawing,
    random_proportions,
)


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


# --- Structure cases: the drawing read by its structure, not by order or extremes.


def _structure_drawing(rng: np.random.Generator, case: str) -> SyntheticDrawing:
    proportions = random_proportions(rng, str(rng.choice(sorted(PRESETS))))
    options: dict[str, object] = {"styles": STYLES, "torso_style": None, "head_style": None}
    if case == "annotations_anywhere":
        options.update(annotations=("ear", "ear", "whisker", "eye", "stripe"), shuffle=True)
    elif case == "facing_left":
        options.update(facing="left", shuffle=True, reverse=True)
    elif case == "tail_up":
        proportions = replace(proportions, tail_angle=float(rng.uniform(80, 100)))
    elif case == "walking":
        proportions = replace(proportions, lean=float(rng.uniform(12, 22)))
    elif case == "tilted":
        options.update(tilt=float(rng.uniform(-5, 5)))
    elif case == "gaps_and_overlaps":
        options.update(joint_slack=0.04)
    return make_drawing(rng, proportions, **options)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "case",
    ["annotations_anywhere", "facing_left", "tail_up", "walking", "tilted", "gaps_and_overlaps"],
)
def test_structure_cases_are_read(case: str) -> None:
    rng = np.random.default_rng(sum(map(ord, case)))
    trials = 20
    right = 0
    for _ in range(trials):
        drawing = _structure_drawing(rng, case)
        character = recognize(drawing.strokes)
        right += (
            character.parts == drawing.parts
            and character.facing == drawing.facing
            and character.annotations == drawing.annotations
        )
    assert right >= trials - 2


def test_a_left_facing_cat_reports_left_and_its_joints() -> None:
    drawing = make_drawing(np.random.default_rng(21), facing="left")
    character = recognize(drawing.strokes)
    assert character.facing == "left"
    assert character.direction == -1.0
    assert character.joint("spine_3")[0] < character.joint("root")[0]
    assert _joint_error(character, drawing.joints, drawing.torso_length) < 0.02


def test_annotations_bind_to_the_part_they_are_drawn_on() -> None:
    rng = np.random.default_rng(22)
    drawing = make_drawing(rng, annotations=("ear", "whisker", "stripe"), shuffle=True)
    character = recognize(drawing.strokes)
    assert character.annotations == drawing.annotations
    assert len(character.parts) + len(character.annotations) == len(drawing.strokes)


# --- Properties: order, direction, position and scale of the drawing.


@settings(max_examples=30, deadline=None)
@given(st.integers(min_value=0, max_value=2**31 - 1), st.randoms(use_true_random=False))
def test_stroke_order_and_direction_change_nothing(seed: int, shuffler: random.Random) -> None:
    rng = np.random.default_rng(seed)
    drawing = make_drawing(rng, random_proportions(rng), styles=STYLES, torso_style=None)
    original = recognize(drawing.strokes)
    order = list(range(len(drawing.strokes)))
    shuffler.shuffle(order)
    flips = [shuffler.random() < 0.5 for _ in order]
    strokes = []
    for index, flip in zip(order, flips, strict=True):
        stroke = drawing.strokes[index]
        points = stroke.points[::-1] if flip else stroke.points
        strokes.append(Stroke.from_points(points))
    permuted = recognize(strokes)
    assert {part: order[i] for part, i in permuted.parts.items()} == original.parts
    np.testing.assert_allclose(permuted.joints, original.joints, atol=1e-6)
    np.testing.assert_allclose(permuted.ends, original.ends, atol=1e-6)
    assert permuted.ground_y == pytest.approx(original.ground_y)


@settings(max_examples=30, deadline=None)
@given(
    st.integers(min_value=0, max_value=2**31 - 1),
    st.floats(min_value=0.2, max_value=5.0),
    st.floats(min_value=-5000, max_value=5000),
    st.floats(min_value=-5000, max_value=5000),
)
def test_moving_and_scaling_the_drawing_moves_the_joints_the_same_way(
    seed: int, scale: float, dx: float, dy: float
) -> None:
    rng = np.random.default_rng(seed)
    drawing = make_drawing(rng, random_proportions(rng), styles=STYLES)
    original = recognize(drawing.strokes)
    shift = np.array([dx, dy])
    moved = recognize(
        [Stroke(s.points * scale + shift, s.times, s.pressure) for s in drawing.strokes]
    )
    assert moved.parts == original.parts
    tolerance = 1e-6 * scale * (1 + np.abs(original.joints).max()) + 1e-6 * abs(shift).max()
    np.testing.assert_allclose(moved.joints, original.joints * scale + shift, atol=tolerance)
    assert moved.ground_y == pytest.approx(original.ground_y * scale + dy, abs=tolerance)
    assert moved.standing_height == pytest.approx(original.standing_height * scale)
    assert moved.torso_length == pytest.approx(original.torso_length * scale)


# --- Drawings with no consistent reading: each says why, in words a visitor can act on.


def _shrink_leg(drawing: SyntheticDrawing, prefix: str, factor: float) -> list[Stroke]:
    """The drawing with one leg shrunk toward its top: its foot lifted off the ground."""
    strokes = list(drawing.strokes)
    pivot = strokes[drawing.parts[f"{prefix}_upper"]].points[:, 1].argmin()
    top = strokes[drawing.parts[f"{prefix}_upper"]].points[pivot]
    for segment in ("upper", "lower", "heel", "toes"):
        index = drawing.parts[f"{prefix}_{segment}"]
        stroke = strokes[index]
        strokes[index] = Stroke((stroke.points - top) * factor + top, stroke.times, stroke.pressure)
    return strokes


def _violations() -> dict[str, tuple[list[Stroke], str]]:
    rng = np.random.default_rng(30)
    cases: dict[str, tuple[list[Stroke], str]] = {}
    crossed = make_drawing(rng, replace(PRESETS["long_legged"], lean=-30.0))
    cases["crossed legs"] = (crossed.strokes, "crossed_legs")
    cases["lying on its side"] = (make_drawing(rng, tilt=90.0).strokes, "not_standing")
    cases["upside down"] = (make_drawing(rng, tilt=180.0).strokes, "not_standing")
    cases["much tilted"] = (make_drawing(rng, tilt=35.0).strokes, "not_standing")
    cases["a foot lifted"] = (_shrink_leg(make_drawing(rng), "fore", 0.6), "not_standing")
    drawing = make_drawing(rng)
    strokes = list(drawing.strokes)
    lower = strokes[drawing.parts["fore_lower"]].points
    strokes[drawing.parts["fore_heel"]] = Stroke.from_points(
        lower[::-1] + rng.normal(0, 1, lower.shape)
    )
    cases["the same leg twice"] = (strokes, "same_leg")
    drawing = make_drawing(rng)
    strokes = list(drawing.strokes)
    strokes[drawing.parts["head"]] = strokes[drawing.parts["head"]].translated(600, -300)
    cases["the head away from the neck"] = (strokes, "no_head")
    drawing = make_drawing(rng)
    strokes = list(drawing.strokes)
    strokes[drawing.parts["tail"]] = strokes[drawing.parts["tail"]].translated(-500, -300)
    cases["the tail away from the body"] = (strokes, "no_tail")
    drawing = make_drawing(rng)
    strokes = list(drawing.strokes)
    strokes[drawing.parts["rear_toes"]] = strokes[drawing.parts["rear_toes"]].translated(-500, 90)
    cases["toes away from the leg"] = (strokes, "incomplete_rear_leg")
    cases["eleven parts"] = (make_drawing(rng).strokes[:11], "too_few_parts")
    cases["four parts"] = (make_drawing(rng).strokes[:4], "too_few_parts")
    return cases


VIOLATIONS = _violations()


@pytest.mark.parametrize("case", sorted(VIOLATIONS))
def test_a_drawing_with_no_consistent_reading_says_why(case: str) -> None:
    strokes, code = VIOLATIONS[case]
    copies = [s.points.copy() for s in strokes]
    with pytest.raises(NotInterpretable) as error:
        recognize(strokes)
    assert error.value.code == code
    assert error.value.exit_code == 3
    message = error.value.message
    assert message.endswith(".") and "\n" not in message
    assert message[0].isupper() or message[0].isdigit()
    for stroke, copy in zip(strokes, copies, strict=True):
        np.testing.assert_array_equal(stroke.points, copy)


def test_four_parts_say_how_many_more() -> None:
    with pytest.raises(NotInterpretable, match=r"^4 parts so far, 8 more\.$"):
        recognize(VIOLATIONS["four parts"][0])


def test_a_dot_is_an_annotation_not_a_link() -> None:
    drawing = make_drawing(np.random.default_rng(31))
    eye = drawing.strokes[drawing.parts["head"]].points.mean(axis=0)
    strokes = [*drawing.strokes, Stroke.from_points([eye])]
    character = recognize(strokes)
    assert character.parts == drawing.parts
    assert character.annotations == {12: "head"}


def test_a_dot_among_eleven_links_is_not_the_twelfth() -> None:
    drawing = make_drawing(np.random.default_rng(32))
    strokes = [*drawing.strokes[:11], Stroke.from_points([[500.0, 500.0], [500.0, 500.0]])]
    with pytest.raises(NotInterpretable, match=r"^11 parts so far, one more\.$"):
        recognize(strokes)
