"""The animation's invariants on drawings other than the test cat, as every body plan.

``tests.characters.make_cat`` stands square, its feet under its shoulders and
hips, and its legs are long enough for every gait's lowering. Visitors'
drawings are not: here generated drawings (:mod:`tests.sketch.synthetic`,
fixed seeds, read by the recogniser) of a cat, a kitten, a dachshund and a
horse, with their feet drawn fore or aft of the girdles, play the hand-built
motions (scaled to each drawing) and random doodles
(:func:`tests.doodle.synthetic.random_doodle`, stretched to the drawing and
interpreted) as a cat, a kitten, a dachshund and a horse. Bone lengths, the
ground line, planted feet and joint limits must hold in every frame, to
:data:`TOLERANCE` of the drawing's height (inverse kinematics on a leg at its
joint limits comes within about a pixel of its goal: 1.4 px on a horse 570 px
tall played as a horse).

Before the animator fitted the body to what the legs can do
(``kiosk.animation.animate._solve``), a kitten's deep landing pushed its
forefeet through the ground and slid them, and a cat drawing walked as a horse
sank an elbow 125 px (a fifth of its height) below the ground line.

A sit sets the haunches on the ground itself (it is not fitted); its seated
pose is found by forward kinematics of the whole body (before, two of the horse
drawings failed here: a joint 9 px below the ground line, a planted toe 2 px
off its height).
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache

import numpy as np
import pytest

from kiosk import bodyplans
from kiosk.animation import animate
from kiosk.doodle.interpret import interpret
from kiosk.doodle.model import Segment
from kiosk.sketch.model import Character
from kiosk.sketch.recognize import recognize
from kiosk.strokes import Stroke
from tests.animation.conftest import MOTIONS
from tests.animation.test_animate import _assert_sane
from tests.characters import make_cat
from tests.doodle.synthetic import GROUND_Y, HEIGHT, TORSO, random_doodle
from tests.sketch.synthetic import make_drawing, random_proportions

BODIES = ("cat", "kitten", "dachshund", "horse")
#: Pixels per pixel of the drawing's standing height the invariants may be missed by (at
#: least the test cat's 0.5 px).
TOLERANCE = 0.003


@cache
def drawing(preset: str, seed: int) -> Character:
    """A generated drawing of ``preset``, its proportions varied, drawn at a random scale."""
    rng = np.random.default_rng(1000 + seed)
    made = make_drawing(
        rng,
        random_proportions(rng, preset),
        styles=("line", "ellipse"),
        scale=float(rng.uniform(0.6, 1.6)),
    )
    return recognize(made.strokes)


def scaled(segments: list[Segment], character: Character) -> list[Segment]:
    """``segments`` drawn for the test cat (body centre at x = 650), for ``character``."""
    k = character.standing_height / make_cat().standing_height
    centre = float((character.joint("root")[0] + character.joint("spine_3")[0]) / 2.0)

    def x(value: float) -> float:
        return centre + (value - 650.0) * k

    return [
        replace(
            s,
            x_start=x(s.x_start),
            x_end=x(s.x_end),
            footholds=tuple(x(f) for f in s.footholds),
            apex_height=None if s.apex_height is None else s.apex_height * k,
            apex_x=None if s.apex_x is None else x(s.apex_x),
        )
        for s in segments
    ]


def fitted(seed: int, character: Character) -> list[Segment]:
    """A random doodle stretched to ``character``'s torso and height, interpreted."""
    strokes = []
    for stroke in random_doodle(seed).strokes:
        points = np.asarray(stroke.points, dtype=float).copy()
        points[:, 0] = character.joint("root")[0] + (points[:, 0] - 200.0) * (
            character.torso_length / TORSO
        )
        points[:, 1] = character.ground_y + (points[:, 1] - GROUND_Y) * (
            character.standing_height / HEIGHT
        )
        strokes.append(Stroke.from_points(points, stroke.times))
    return interpret(strokes, character)


def _sane_as(character: Character, segments: list[Segment], name: str) -> None:
    body = bodyplans.body_for(name)
    animation = animate(character, segments, fps=60.0, body=body)
    tolerance = max(0.5, TOLERANCE * character.standing_height)
    _assert_sane(character, animation, body.joint_limits, tolerance)


def _sane_as_every_body(character: Character, segments: list[Segment]) -> None:
    for name in BODIES:
        _sane_as(character, segments, name)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("preset", ["cat", "kitten", "dachshund", "horse"])
@pytest.mark.parametrize("motion", ["walk", "trot", "gallop", "jump", "sit"])
def test_every_motion_on_generated_drawings_is_physically_sane(
    motion: str, preset: str, seed: int
) -> None:
    character = drawing(preset, seed)
    _sane_as_every_body(character, scaled(MOTIONS[motion], character))


#: Random doodles of walks, trots and gallops only (and the pen held still): 1-4 segments.
GAIT_DOODLES = (2, 11, 16, 18, 20, 53, 58, 59)


@pytest.mark.parametrize("seed", range(2))
@pytest.mark.parametrize("preset", ["cat", "kitten", "dachshund", "horse"])
def test_random_gait_doodles_on_generated_drawings_are_physically_sane(
    preset: str, seed: int
) -> None:
    character = drawing(preset, seed)
    played = 0
    for doodle in GAIT_DOODLES:
        segments = fitted(doodle, character)
        # (Stretched to a small drawing a slow stretch may read as a sit.)
        if {s.type for s in segments} <= {"walk", "trot", "gallop", "stand"}:
            _sane_as_every_body(character, segments)
            played += 1
    assert played >= 6


def test_a_swinging_foot_whose_toes_would_scrape_through_the_ground_is_lifted() -> None:
    """A cat drawing jumping, walking and jumping again as a horse: a swinging forefoot
    follows its goal so near the ground that its toes, at their joint's limit, could not turn
    up clear of it; they went 7.5 px below the ground line before the foot was lifted."""
    character = drawing("cat", 0)
    segments = fitted(7, character)
    assert [s.type for s in segments] == ["jump", "walk", "jump", "jump"]
    _sane_as(character, segments, "horse")


def test_a_girdle_risen_for_a_sunk_leg_does_not_sink_again_for_a_short_one() -> None:
    """A dachshund drawing walking off from a sit as a kitten: as it gets up, one forefoot
    lands far ahead of its pitched-up shoulder while the other, planted, folds under it.
    Sinking the shoulders for the one sank the other's elbow, rising for that left the first
    short again, round after round: the elbow ended 16 px (7.5 % of the height) below the
    ground. A girdle that has risen once stays up, and the short foot lands late."""
    character = drawing("dachshund", 1)
    segments = fitted(33, character)
    assert [s.type for s in segments] == ["gallop", "sit", "walk", "trot"]
    _sane_as(character, segments, "kitten")


def test_a_landing_foreleg_keeps_its_toes_within_their_range() -> None:
    """A dachshund drawing whose forefeet have toes longer than the cannon and drawn steep,
    jumping as a cat: the landing folds the forelegs, and the leg smoothing turned a planted
    cannon back past what the toes joint allows, so the toes stopped at their limit and their
    tip moved 4 px (2.1 % of the height) on the ground. A candidate cannon that leaves a
    planted foot's toes outside their range now costs like any joint outside its limits."""
    character = drawing("dachshund", 0)
    segments = fitted(21, character)
    assert [s.type for s in segments] == ["jump", "stand"]
    _sane_as(character, segments, "cat")


def test_a_foot_that_reaches_its_landing_a_frame_late_lands_then() -> None:
    """The same dachshund drawing getting up from a sit into a gallop, as a dachshund: a
    forefoot, its leg stretched to the shoulder's limit, came in at the ground's height a
    frame behind its landing spot and was planted there, then slid 8 px (4 % of the height)
    onto it. It lands when it gets there."""
    character = drawing("dachshund", 0)
    segments = fitted(4, character)
    assert [s.type for s in segments] == ["sit", "gallop", "walk"]
    _sane_as(character, segments, "dachshund")


def test_a_long_body_on_short_legs_lands_its_forefeet_side_by_side() -> None:
    """The same dachshund drawing galloping into a jump, as a dachshund: the far forefoot
    landed a twenty-fifth of the body's length behind the near one, a fifth of this short
    leg's length; the shoulder then came down ahead of it past the shoulder joint's reach,
    the cannon turned back past what the toes allow, and their tip moved 5 px (2.6 % of the
    height) on the ground. The stagger is at most 0.08 foreleg lengths."""
    character = drawing("dachshund", 0)
    segments = fitted(1, character)
    assert [s.type for s in segments] == ["gallop", "jump"]
    _sane_as(character, segments, "dachshund")
