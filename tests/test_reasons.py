"""The core's reasons are data (a code and values) whose English is the command line's wording."""

from __future__ import annotations

import ast
import pickle
from pathlib import Path

import pytest

from kiosk.errors import NotInterpretable
from kiosk.reasons import ENGLISH, Reason, render
from kiosk.sketch.labels import parts_so_far
from kiosk.sketch.recognize import MAX_STROKES, too_many_strokes

#: The sentences the command line printed when the core still wrote them itself.
BEFORE = {
    Reason.of("not_standing"): "Draw the legs standing on the ground.",
    Reason.of("crossed_legs"): "The front and back legs cross; draw them apart, each under its "
    "end of the body.",
    Reason.of("legs_together"): "Draw the front legs under the chest and the back legs under "
    "the hips.",
    Reason.of("same_leg"): "These two strokes look like the same leg.",
    Reason.of("duplicate_stroke"): "These two strokes are drawn over each other; undo one of them.",
    Reason.of("no_legs"): "Draw two legs, each in four strokes from the body down to the ground:"
    " upper leg, lower leg, heel and toes.",
    Reason.of("no_head"): "Draw a neck and a head at one end of the body.",
    Reason.of("no_tail"): "Draw a tail at the other end of the body.",
    Reason.of("no_consistent_reading"): "The neck and the tail must be at opposite ends of the "
    "body.",
    Reason.of("incomplete_fore_leg"): "The front leg needs four strokes from the body down to "
    "the ground: upper leg, lower leg, heel and toes.",
    Reason.of("incomplete_rear_leg"): "The back leg needs four strokes from the body down to "
    "the ground: upper leg, lower leg, heel and toes.",
    Reason.of("disconnected"): "Make each part touch the one it joins.",
    Reason.of("no_motion"): "Draw bumps along the ground to trot, a tall arc to jump, a loop to "
    "sit.",
    Reason.of("too_busy"): "That drawing is too busy to read: undo a few strokes.",
    Reason.of("start"): "Draw the animal from the side in twelve strokes: body, head, neck, "
    "tail and two legs of four strokes each.",
    Reason.of("no_lines"): "Draw each part as one line: press, draw, lift.",
    parts_so_far(0): "0 parts so far, 12 more.",
    parts_so_far(1): "1 part so far, 11 more.",
    parts_so_far(5): "5 parts so far, 7 more.",
    parts_so_far(11): "11 parts so far, one more.",
    too_many_strokes(140).reason: f"There are too many strokes (140; at most {MAX_STROKES}): "
    "undo a few.",
}


@pytest.mark.parametrize("reason", list(BEFORE), ids=lambda r: f"{r.code}{dict(r.values)}")
def test_the_english_is_the_wording_the_command_line_always_had(reason: Reason) -> None:
    assert reason.english == BEFORE[reason]
    assert str(NotInterpretable(reason)) == BEFORE[reason]


def test_every_code_has_its_sentence() -> None:
    assert {reason.code for reason in BEFORE} == set(ENGLISH)


def test_a_reason_is_a_value() -> None:
    one = Reason.of("too_few_parts", missing=7, count=5)
    assert one == Reason.of("too_few_parts", count=5, missing=7)
    assert one.values == (("count", "5"), ("missing", "7"))
    assert hash(one) == hash(Reason.of("too_few_parts", count="5", missing="7"))
    assert Reason.of("brand_new", x=1).english == "brand_new: x=1"


def test_render_fills_values_and_picks_singular_or_plural() -> None:
    values = {"n": "1", "m": "3"}
    assert render("{n} {n:cat|cats}, {m} {m:cat|cats}", values) == "1 cat, 3 cats"
    assert render("{m:one|#} more, {n:one|#} more", values) == "3 more, one more"
    assert render("{missing} stays", values) == "{missing} stays"  # no such value


def test_not_interpretable_carries_its_reason_across_processes() -> None:
    error = NotInterpretable(parts_so_far(4))
    assert error.code == "too_few_parts" and error.reason == parts_so_far(4)
    back = pickle.loads(pickle.dumps(error))
    assert back.reason == error.reason and back.message == error.message
    # A stand-in stage's own sentence and code (test doubles).
    double = pickle.loads(pickle.dumps(NotInterpretable("Draw a cat.", "not_standing")))
    assert (double.message, double.code) == ("Draw a cat.", "not_standing")
    with pytest.raises(ValueError):
        NotInterpretable(Reason.of("no_tail"), "no_head")


def test_the_core_raises_reasons_not_sentences() -> None:
    """Every ``NotInterpretable(...)`` in kiosk/sketch and kiosk/doodle gets one Reason."""
    kiosk = Path(__file__).resolve().parents[1] / "kiosk"
    calls = []
    for path in sorted([*(kiosk / "sketch").rglob("*.py"), *(kiosk / "doodle").rglob("*.py")]):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "NotInterpretable":
                calls.append(node)
                where = f"{path.relative_to(kiosk)}:{node.lineno}"
                assert len(node.args) == 1 and not node.keywords, where
                assert not isinstance(node.args[0], ast.Constant | ast.JoinedStr), where
    assert len(calls) >= 10
