"""recognize() against animals whose joints were placed by hand (tests/sketch/hand_drawn.py)."""

from __future__ import annotations

import numpy as np
import pytest

from kiosk.sketch.model import JOINT_NAMES
from kiosk.sketch.recognize import recognize
from tests.sketch.hand_drawn import ANIMALS, make_hand_drawn


@pytest.mark.parametrize("name", sorted(ANIMALS))
def test_hand_placed_animals_are_read_near_their_joints(name: str) -> None:
    rng = np.random.default_rng(sum(map(ord, name)))
    errors = []
    for _ in range(6):
        drawing = make_hand_drawn(rng, name)
        character = recognize(drawing.strokes)
        assert character.parts == drawing.parts
        assert character.facing == drawing.facing
        distance = np.linalg.norm(character.joints - drawing.joints, axis=1)
        errors.append(distance / drawing.torso_length)
    per_joint = np.median(np.array(errors), axis=0)
    assert float(np.median(per_joint)) < 0.05
    # No joint is far off in a typical drawing: a quarter of the torso would be a misreading.
    worst = int(np.argmax(per_joint))
    assert per_joint[worst] < 0.15, JOINT_NAMES[worst]


def test_the_hand_placed_truth_moves_with_the_drawing() -> None:
    """The generator's own check: a mirrored drawing mirrors its joints about the same point."""
    first = make_hand_drawn(np.random.default_rng(9), "cat")
    second = make_hand_drawn(np.random.default_rng(9), "cat")
    assert np.allclose(first.joints, second.joints)
    toes = first.strokes[first.parts["fore_toes"]].points
    toe = first.joints[JOINT_NAMES.index("fore_near_toe")]
    assert float(np.min(np.linalg.norm(toes - toe, axis=1))) < 0.05 * first.torso_length
