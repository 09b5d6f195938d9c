"""Stand: all four feet planted; the animal breathes, looks about and sways its tail.

The idle motion comes from key frames (Catmull-Rom through alternating
offsets every ~0.7 s), faded to the rest pose at both ends.

Pure: numpy only.
"""

from __future__ import annotations

import numpy as np

from kiosk.animation.keyframes import KeyFrames
from kiosk.animation.plan import MotionPlan, SegmentContext, controller


def idle_keys(duration: float, amplitude: float, spacing: float = 0.7) -> KeyFrames:
    """Alternating ``+amplitude`` / ``-amplitude`` keys, zero at both ends."""
    count = max(2, round(duration / spacing) + 1)
    times = np.linspace(0.0, max(duration, 1e-6), count)
    values = amplitude * np.where(np.arange(count) % 2 == 0, 1.0, -1.0)
    values[0] = values[-1] = 0.0
    return KeyFrames(times, values[:, None])


@controller("stand")
def plan_stand(context: SegmentContext) -> MotionPlan:
    plan = MotionPlan.standing(context)
    times = context.times
    duration = context.duration
    height = context.skeleton.standing_height
    breath = idle_keys(duration, 1.0, 0.9).sample(times)[:, 0]
    plan.body[:, 1] += 0.006 * height * breath
    sway = idle_keys(duration, 0.12, 0.7)
    for i, node in enumerate(("tail_2", "tail_3", "tail_4", "tail_end")):
        plan.add_angle(node, sway.sample(times - 0.08 * i)[:, 0])
    plan.add_angle("head", idle_keys(duration, 0.05, 1.1).sample(times)[:, 0])
    return plan
