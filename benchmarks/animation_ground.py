"""Feet and the ground line on drawings that are not the test cat, per motion and body.

Generated drawings (``tests/animation/test_any_drawing.py``: a cat, a kitten,
a dachshund and a horse, fixed seeds, proportions varied, read by the
recogniser) play random doodles (``tests/doodle/synthetic.py``, stretched to
each drawing and interpreted) as a cat, a kitten, a dachshund and a horse at
60 fps. For every segment the table counts those where, in some frame, by more
than ``--threshold`` of the drawing's standing height H (default 1 %):

- ``below``: a joint is below the ground line;
- ``slide``: a planted toe joint or toes' tip moves between two frames (turning
  round, where planted feet pivot, is left out);
- ``height``: a planted toe joint is off its standing height above the ground.

Run: ``PYTHONPATH=$PWD .venv/bin/python benchmarks/animation_ground.py [--drawings 3]
[--doodles 20]``. It prints the worst segment of each kind too, with the command-line
arguments that replay it.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kiosk import bodyplans
from kiosk.animation import animate
from kiosk.animation.model import Animation
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX
from kiosk.errors import NotInterpretable
from kiosk.sketch.model import LEG_NAMES, Character
from tests.animation.test_any_drawing import BODIES, drawing, fitted

PRESETS = ("cat", "kitten", "dachshund", "horse")
KINDS = ("below", "slide", "height")


def misses(character: Character, animation: Animation, segments: int) -> np.ndarray:
    """``(segments, 3)`` each segment's worst miss of each kind, in H."""
    frames = animation.frames
    nodes = np.array([np.vstack([p.joints, p.ends]) for p in frames])
    height = character.standing_height
    owner = np.array([p.segment for p in frames])
    turning = np.array([p.turn is not None for p in frames])
    contacts = np.array([[p.contacts[leg] for leg in LEG_NAMES] for p in frames])
    below = (nodes[..., 1].max(axis=1) - character.ground_y) / height
    slide = np.zeros(len(frames))
    off = np.zeros(len(frames))
    still = ~turning[1:] & ~turning[:-1]
    for k, leg in enumerate(LEG_NAMES):
        _, _, toe, toes_end = LEG_CHAINS[leg]
        both = contacts[1:, k] & contacts[:-1, k] & still
        for node in (toe, toes_end):
            steps = np.linalg.norm(np.diff(nodes[:, NODE_INDEX[node]], axis=0), axis=1) / height
            slide[1:] = np.maximum(slide[1:], np.where(both, steps, 0.0))
        rest = character.ground_y - character.joint(toe)[1]
        lifted = character.ground_y - nodes[:, NODE_INDEX[toe], 1]
        off = np.maximum(off, np.where(contacts[:, k], np.abs(lifted - rest) / height, 0.0))
    out = np.zeros((segments, len(KINDS)))
    for i in range(segments):
        mine = owner == i
        if mine.any():
            out[i] = [below[mine].max(), slide[mine].max(), off[mine].max()]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--drawings", type=int, default=3, help="drawings per preset")
    parser.add_argument("--doodles", type=int, default=20, help="random doodles per drawing")
    parser.add_argument("--threshold", type=float, default=0.01, help="in standing heights")
    args = parser.parse_args()
    started = time.perf_counter()
    counts: dict[str, np.ndarray] = defaultdict(lambda: np.zeros(len(KINDS) + 1, dtype=int))
    worst: dict[str, tuple[float, str]] = {kind: (0.0, "") for kind in KINDS}
    for preset in PRESETS:
        for seed in range(args.drawings):
            character = drawing(preset, seed)
            for doodle in range(args.doodles):
                try:
                    segments = fitted(doodle, character)
                except NotInterpretable:
                    continue
                for name in BODIES:
                    body = bodyplans.body_for(name)
                    animation = animate(character, segments, fps=60.0, body=body)
                    for segment, row in zip(
                        segments, misses(character, animation, len(segments)), strict=True
                    ):
                        tally = counts[segment.type]
                        tally[0] += 1
                        tally[1:] += row > args.threshold
                        for kind, value in zip(KINDS, row, strict=True):
                            if value > worst[kind][0]:
                                where = f"{preset} drawing {seed}, doodle {doodle}, as {name}"
                                worst[kind] = (float(value), f"{segment.type}: {where}")
    print(f"segments missing by more than {args.threshold:.1%} of H")
    print(f"{'motion':8} {'segments':>8} " + " ".join(f"{k:>7}" for k in KINDS))
    for motion in sorted(counts):
        n, *missed = counts[motion]
        print(f"{motion:8} {n:>8} " + " ".join(f"{m:>7}" for m in missed))
    for kind, (value, where) in worst.items():
        print(f"worst {kind}: {value:.3f} H ({where})")
    print(f"({time.perf_counter() - started:.1f} s)")


if __name__ == "__main__":
    main()
