"""The seated pose on drawings of every shape: the drawn rump on the ground, never through it.

The sit controller pitches the body nose up about the fore shoulders until the
rump the visitor drew (the torso stroke behind the body centre,
``Skeleton.rump``) comes down onto the ground line, no further than the hind
legs have room to fold. These tests look at the drawing as the kiosk shows it:
the torso stroke deformed by the skin (:mod:`kiosk.animation.skinning`, which
binds the strokes itself), not at the skeleton the controller reasons about.

Before the pose was found by forward kinematics, the controller's own model of
the hips ignored how far the shoulder joints hang below the spine: the drawn
torso of a kitten went 17 % of its height through the ground, and the hand-built
test cat sat with its rump 11 % of its height in the air.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from kiosk.animation import animate
from kiosk.animation.model import Animation
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX
from kiosk.animation.skinning import Skin
from kiosk.sketch.model import Character
from kiosk.sketch.recognize import recognize
from tests.animation.conftest import MOTIONS
from tests.animation.test_any_drawing import scaled
from tests.characters import make_cat
from tests.sketch.synthetic import styled_drawing


@cache
def styled(preset: str, seed: int) -> Character:
    """A generated drawing of ``preset`` in any style (:func:`styled_drawing`'s four
    cases in turn)."""
    rng = np.random.default_rng(5000 + seed)
    return recognize(styled_drawing(rng, preset, seed % 4).strokes)


def seated_rump(character: Character, animation: Animation) -> float:
    """Height of the drawn torso's lowest point above the ground in the last frame, in H."""
    skin = Skin(character)
    torso = next(
        i for i, layer in enumerate(skin.layers) if layer.part == "torso" and layer.layer == "body"
    )
    points = skin.deform(animation.frames[-1])[torso]
    return float((character.ground_y - points[:, 1].max()) / character.standing_height)


def test_the_test_cat_sits_with_its_drawn_rump_on_the_ground() -> None:
    cat = make_cat()
    animation = animate(cat, MOTIONS["sit"], fps=60.0)
    assert abs(seated_rump(cat, animation)) <= 0.01


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("preset", ["cat", "kitten", "dachshund", "horse"])
def test_a_seated_rump_never_goes_through_the_ground(preset: str, seed: int) -> None:
    character = styled(preset, seed)
    animation = animate(character, scaled(MOTIONS["sit"], character), fps=60.0)
    # Within 1 % of H: the skin blends the torso between its spine bones, the controller
    # takes the rump rigid with the first.
    assert seated_rump(character, animation) >= -0.01


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("preset", ["cat", "kitten", "dachshund", "horse"])
def test_planted_paws_hold_still_as_the_animal_sits(preset: str, seed: int) -> None:
    """A paw drawn tall (its toe joint high above the ground) sits with its hock raised
    just enough for the toes to keep lying at their drawn angle; with the hock on the
    ground the toes stopped at their joint's limit and their tip turned on the ground
    (2.8 % of the height on a dachshund drawing)."""
    character = styled(preset, seed)
    animation = animate(character, scaled(MOTIONS["sit"], character), fps=60.0)
    nodes = np.array([np.vstack([p.joints, p.ends]) for p in animation.frames])
    for leg, (_, _, toe, toes_end) in LEG_CHAINS.items():
        planted = np.array([p.contacts[leg] for p in animation.frames])
        both = planted[1:] & planted[:-1]
        for node in (toe, toes_end):
            steps = np.linalg.norm(np.diff(nodes[:, NODE_INDEX[node]], axis=0), axis=1)
            assert steps[both].max(initial=0.0) <= 0.02 * character.standing_height, (leg, node)


@pytest.mark.parametrize("seed", [12, 17, 37])
def test_a_seated_tail_base_rests_on_the_ground_not_through_it(seed: int) -> None:
    """Horse drawings whose first tail bone hangs below the drawn rump: pitched until the
    torso stroke alone touched the ground, the tail went 0.9-9 % of the height through it."""
    character = styled("horse", seed)
    animation = animate(character, scaled(MOTIONS["sit"], character), fps=60.0)
    tail = [NODE_INDEX[n] for n in ("tail_1", "tail_2", "tail_3", "tail_4", "tail_end")]
    lowest = max(float(np.vstack([p.joints, p.ends])[tail, 1].max()) for p in animation.frames)
    assert lowest <= character.ground_y + 0.003 * character.standing_height
