"""The hand-built test cat is self-consistent (other tests lean on it)."""

from __future__ import annotations

import numpy as np

from kiosk.sketch.model import BONES, JOINT_NAMES
from tests.characters import make_cat


def test_cat_numbers() -> None:
    cat = make_cat()
    toes = np.vstack(
        [cat.strokes[cat.parts["fore_toes"]].points, cat.strokes[cat.parts["rear_toes"]].points]
    )
    assert toes[:, 1].max() == cat.ground_y == 800.0
    torso = cat.strokes[cat.parts["torso"]].points
    assert cat.ground_y - torso[:, 1].min() == cat.standing_height
    assert np.linalg.norm(cat.joint("spine_3") - cat.joint("root")) == cat.torso_length
    assert cat.jump_line_y == 800.0 - 295.0
    assert len(cat.to_json()["joints"]) == len(JOINT_NAMES) == 26
    assert len(BONES) == 25


def test_cat_left_is_mirrored() -> None:
    right, left = make_cat(), make_cat(facing="left")
    assert left.direction == -1.0
    assert np.allclose(left.joints[:, 0], -right.joints[:, 0])
