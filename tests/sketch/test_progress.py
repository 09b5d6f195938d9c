"""describe_progress(): the probable part of each stroke while the visitor draws."""

from __future__ import annotations

import numpy as np

from kiosk.sketch.model import PART_NAMES
from kiosk.sketch.progress import describe_progress
from kiosk.strokes import Stroke
from tests.sketch.synthetic import SyntheticDrawing, make_drawing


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
        if count == 1:
            expected = "1 part so far, 11 more."
        elif count == 11:
            expected = "11 parts so far, one more."
        else:
            expected = f"{count} parts so far, {12 - count} more."
        assert progress.hint == expected
        assert progress.hint_code == "too_few_parts"
        assert not progress.complete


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
    assert progress.hint == "Draw a tail at the other end of the body."
    assert progress.hint_code == "no_tail"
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
