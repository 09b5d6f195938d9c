"""describe_progress(): the probable part of each stroke while the visitor draws."""

from __future__ import annotations

import numpy as np

from kiosk.reasons import Reason
from kiosk.sketch.model import PART_NAMES
from kiosk.sketch.progress import describe_progress
from kiosk.strokes import Stroke
from tests.sketch.synthetic import (
    PRESETS,
    STYLES,
    SyntheticDrawing,
    make_drawing,
    random_proportions,
)


def _truth(drawing: SyntheticDrawing) -> list[str | None]:
    labels: list[str | None] = [None] * len(drawing.strokes)
    for part, index in drawing.parts.items():
        labels[index] = part
    return labels


def test_nothing_drawn_yet() -> None:
    progress = describe_progress([])
    assert progress.counter == "0 of 12"
    assert progress.missing == PART_NAMES
    assert progress.hint is not None and not progress.complete


def test_the_counter_follows_the_links_drawn() -> None:
    drawing = make_drawing(np.random.default_rng(50))
    for count in range(1, 12):
        progress = describe_progress(drawing.strokes[:count])
        assert progress.counter == f"{count} of 12"
        assert len(progress.labels) == count
        # The visitor cannot be finished yet: no discouraging hint, the counter says enough.
        assert progress.hint is None and progress.hint_code is None
        assert not progress.complete


def test_a_head_drawn_first_is_not_called_the_body() -> None:
    for seed in range(56, 62):
        drawing = make_drawing(np.random.default_rng(seed))
        head, neck, tail = (drawing.strokes[drawing.parts[p]] for p in ("head", "neck", "tail"))
        assert describe_progress([head]).labels == (None,)
        assert "torso" not in describe_progress([head, neck]).labels
        assert "torso" not in describe_progress([head, neck, tail]).labels
        assert "torso" not in describe_progress([tail, head]).labels


def test_a_single_stroke_is_not_named() -> None:
    drawing = make_drawing(np.random.default_rng(62))
    for part in ("torso", "head", "fore_upper", "tail"):
        progress = describe_progress([drawing.strokes[drawing.parts[part]]])
        assert progress.labels == (None,) and progress.hint is None
        assert progress.counter == "1 of 12"


def test_a_leg_stroke_drawn_twice_is_said_before_the_end() -> None:
    drawing = make_drawing(np.random.default_rng(63))
    order = [drawing.parts[p] for p in ("torso", "rear_upper", "rear_lower")]
    strokes = [drawing.strokes[i] for i in order]
    strokes.append(strokes[-1].translated(2.0, 1.0))
    progress = describe_progress(strokes)
    assert progress.hint_code == "same_leg"


def test_a_body_drawn_first_then_legs_are_named_as_they_come() -> None:
    drawing = make_drawing(np.random.default_rng(51))
    order = [drawing.parts[p] for p in ("torso", "rear_upper", "rear_lower", "fore_upper")]
    progress = describe_progress([drawing.strokes[i] for i in order])
    assert progress.labels == ("torso", "rear_upper", "rear_lower", "fore_upper")
    assert "head" in progress.missing and "torso" not in progress.missing


def test_a_complete_drawing_gives_the_character() -> None:
    drawing = make_drawing(np.random.default_rng(52), annotations=("ear", "stripe"), shuffle=True)
    progress = describe_progress(drawing.strokes)
    assert progress.complete and progress.character is not None
    assert list(progress.labels) == _truth(drawing)
    assert progress.annotations == tuple(sorted(drawing.annotations))
    assert progress.counter == "12 of 12"
    assert progress.missing == () and progress.hint is None


def test_most_strokes_are_named_right_while_drawing() -> None:
    rng = np.random.default_rng(53)
    right = total = 0
    for _ in range(5):
        drawing = make_drawing(rng, shuffle=False)
        truth = _truth(drawing)
        # The report's order: head, neck, torso, tail, then the legs.
        for count in range(4, 12):
            labels = describe_progress(drawing.strokes[:count]).labels
            right += sum(label == truth[i] for i, label in enumerate(labels))
            total += count
    assert right / total >= 0.8


def test_a_finished_drawing_with_a_problem_keeps_its_labels_and_says_why() -> None:
    drawing = make_drawing(np.random.default_rng(54))
    strokes = list(drawing.strokes)
    strokes[drawing.parts["tail"]] = strokes[drawing.parts["tail"]].translated(-500, -300)
    progress = describe_progress(strokes)
    assert not progress.complete
    assert progress.hint == Reason.of("no_tail")  # data, which the kiosk translates
    assert progress.hint_code == "no_tail"
    assert progress.hint.english == "Draw a tail at the other end of the body."
    assert "tail" in progress.missing
    assert progress.labels[drawing.parts["head"]] == "head"


def test_dots_and_nan_strokes_do_not_break_it() -> None:
    drawing = make_drawing(np.random.default_rng(55))
    dot = Stroke.from_points([[10.0, 10.0]])
    broken = Stroke.from_points([[np.nan, 1.0], [2.0, 3.0]])
    progress = describe_progress([*drawing.strokes[:5], dot, broken])
    assert progress.labels[5] is None and progress.annotations == (5,)
    assert progress.labels[6] is None
    assert describe_progress([dot]).links == 0


def _live_labels(rng: np.random.Generator, drawings: int) -> tuple[int, int, int]:
    """Strokes shown, named and named wrong over every unfinished prefix of shuffled drawings."""
    shown = named = wrong = 0
    for _ in range(drawings):
        preset = str(rng.choice(sorted(PRESETS)))
        drawing = make_drawing(
            rng,
            random_proportions(rng, preset),
            styles=STYLES,
            torso_style=None,
            head_style=None,
            shuffle=True,
        )
        truth = _truth(drawing)
        for count in range(1, 12):
            for index, label in enumerate(describe_progress(drawing.strokes[:count]).labels):
                shown += 1
                if label is not None:
                    named += 1
                    wrong += label != truth[index]
    return shown, named, wrong


def test_a_part_named_while_drawing_is_almost_always_right() -> None:
    """Any order, any proportions: a wrong name misleads more than no name."""
    shown, named, wrong = _live_labels(np.random.default_rng(64), 15)
    assert wrong <= 0.05 * named  # the benchmark measures about 1 %; the first reading 30 %
    assert named >= 0.3 * shown


def test_no_tail_is_named_before_the_head_shows_which_end_is_the_front() -> None:
    """A neck drawn before its head, on an animal facing left, is not called the tail."""
    for seed in range(65, 71):
        drawing = make_drawing(np.random.default_rng(seed), facing="left")
        parts = ("torso", "neck", "fore_upper")
        progress = describe_progress([drawing.strokes[drawing.parts[p]] for p in parts])
        assert progress.labels[1] is None
        with_head = [*parts, "head"]
        progress = describe_progress([drawing.strokes[drawing.parts[p]] for p in with_head])
        assert progress.labels[:2] == ("torso", "neck") and progress.labels[3] == "head"


def test_legs_drawn_before_the_head_are_told_apart_by_the_hind_knee() -> None:
    """Facing left or right, the bent leg is the hind leg: front and back are not swapped."""
    right = total = 0
    for seed in range(71, 81):
        for facing in ("right", "left"):
            drawing = make_drawing(np.random.default_rng(seed), facing=facing)
            parts = ("torso", "fore_upper", "fore_lower", "rear_upper", "rear_lower")
            labels = describe_progress([drawing.strokes[drawing.parts[p]] for p in parts]).labels
            named = [(label, part) for label, part in zip(labels, parts, strict=True) if label]
            right += sum(label == part for label, part in named)
            total += len(parts)
            assert all(label == part for label, part in named), (seed, facing, labels)
    assert right >= 0.8 * total
