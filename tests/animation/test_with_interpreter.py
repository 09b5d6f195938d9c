"""Doodles drawn the way visitors draw, read by the real interpreter, then animated.

The synthetic doodles (``tests/doodle/synthetic.py``) come with every motion,
right to left too, with jitter and hesitations; whatever segments the
interpreter reads from them, every frame must stay physically sane.
"""

from __future__ import annotations

import numpy as np
import pytest

from kiosk.animation import animate
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX, Skeleton
from kiosk.sketch.model import LEG_NAMES
from tests.characters import make_cat

try:
    from kiosk.doodle.interpret import interpret
    from tests.doodle.synthetic import random_doodle
except ImportError:  # pragma: no cover - the interpreter lands from another branch
    interpret = None  # type: ignore[assignment]


@pytest.mark.parametrize("seed", range(0, 48, 4))
def test_interpreted_doodles_animate_sanely(seed: int) -> None:
    if interpret is None:
        pytest.skip("kiosk.doodle.interpret is not there yet")
    cat = make_cat()
    try:
        segments = interpret(random_doodle(seed).strokes, cat)
    except NotImplementedError:
        pytest.skip("kiosk.doodle.interpret is not built yet")
    animation = animate(cat, segments, fps=60.0)
    assert animation.duration == pytest.approx(sum(s.duration for s in segments))
    nodes = np.array([np.vstack([p.joints, p.ends]) for p in animation.frames])
    contacts = np.array([[p.contacts[leg] for leg in LEG_NAMES] for p in animation.frames])
    turning = np.array([p.turn is not None for p in animation.frames])
    assert nodes[..., 1].max() <= cat.ground_y + 0.5
    for k, (_, _, toe, _) in enumerate(LEG_CHAINS.values()):
        held = contacts[1:, k] & contacts[:-1, k] & ~turning[1:] & ~turning[:-1]
        steps = np.linalg.norm(np.diff(nodes[:, NODE_INDEX[toe]], axis=0), axis=1)
        assert steps[held].max(initial=0.0) <= 0.5
    skeleton = Skeleton.from_character(cat)
    angles = np.array([p.angles for p in animation.frames])
    assert np.all((angles >= skeleton.lower - 1e-9) & (angles <= skeleton.upper + 1e-9))
    # Moving doodles move the cat the way they were drawn.
    centre = (nodes[:, NODE_INDEX["root"], 0] + nodes[:, NODE_INDEX["spine_3"], 0]) / 2.0
    travel = sum(
        s.x_end - s.x_start for s in segments if s.type in ("walk", "trot", "gallop", "jump")
    )
    if abs(travel) > 200.0:
        assert np.sign(centre[-1] - centre[0]) == np.sign(travel)
