"""Sit: the hind legs fold and the pelvis lowers while the forelegs stay planted.

A key-frame track of how far down the animal is (0 standing, 1 sitting)
drives the pelvis drop, the tilt of the torso, the tail curling and the
head staying level; the legs reach their planted feet by inverse
kinematics. Unless it is the doodle's last motion, the animal stands up
again at the end so the next controller starts from standing.

Pure: numpy only.
"""

from __future__ import annotations

import numpy as np

from kiosk.animation.keyframes import KeyFrames
from kiosk.animation.plan import MotionPlan, SegmentContext, controller

#: Rest-relative key angles of a folded hind leg (thigh forward, knee and hock folded).
_FOLD = {"knee": -0.5, "hock": 1.2, "toe": -1.0}


@controller("sit")
def plan_sit(context: SegmentContext) -> MotionPlan:
    plan = MotionPlan.standing(context)
    skeleton = context.skeleton
    times = context.times
    duration = max(context.duration, 1e-6)
    down = min(0.4 * duration, 0.9)
    keys = [(0.0, 0.0), (down, 1.0)]
    if context.is_last:
        keys.append((duration, 1.0))
    else:
        keys += [(max(down, duration - down), 1.0), (duration, 0.0)]
    amount = np.clip(KeyFrames.of(keys).sample(times)[:, 0], 0.0, 1.0)

    rear_drop = 0.42 * skeleton.leg_height("rear_near")
    fore_drop = 0.04 * skeleton.leg_height("fore_near")
    chord = float(np.linalg.norm(skeleton.node("spine_3") - skeleton.node("root")))
    plan.pitch[:] = -np.arcsin(np.clip((rear_drop - fore_drop) * amount / chord, -1.0, 1.0))
    plan.body[:, 1] += (rear_drop + fore_drop) / 2.0 * amount
    plan.spine_bend[:] = -0.04 * amount
    for side in ("near", "far"):
        for joint, angle in _FOLD.items():
            plan.add_angle(f"rear_{side}_{joint}", angle * amount)
    plan.add_angle("neck", -0.5 * plan.pitch)
    plan.add_angle("head", -0.4 * plan.pitch)
    for i, node in enumerate(("tail_2", "tail_3", "tail_4", "tail_end")):
        plan.add_angle(node, 0.12 * (i + 1) * amount)
    plan.end_standing = not context.is_last
    return plan
