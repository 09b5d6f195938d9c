"""Walk: the four-beat lateral sequence (left hind, left fore, right hind, right fore).

Each foot stays on the ground 65% of the cycle, so two or three feet are
always down. The near legs are the animal's left side when it faces right;
the sequence is the same cycle whichever side is near. One gait cycle per
arc of the doodle, as long as the legs drawn can take the stride; the body
dips a little at each footfall pair.

Pure: numpy only.
"""

from __future__ import annotations

import math

from kiosk.animation.gait import Gait, count_arcs, plan_gait, stride_limits
from kiosk.animation.plan import MotionPlan, SegmentContext, controller

WALK = Gait(
    footfall={"rear_near": 0.0, "fore_near": 0.25, "rear_far": 0.5, "fore_far": 0.75},
    duty=0.65,
    lift=0.10,
    bob=0.015,
    bobs_per_cycle=2,
    head_nod=0.04,
    tail_sway=0.07,
    toes_flex=0.8,
    min_period=0.45,
    preferred_stride=0.9,
)


def cycles_for(context: SegmentContext, gait: Gait, arcs: int) -> int:
    """Cycles to cover the segment: the doodle's count where the legs allow, else more or fewer."""
    preferred, longest = stride_limits(context, gait)
    fewest = max(1, math.ceil(context.distance / longest))
    wanted = arcs if arcs > 0 else max(1, round(context.distance / preferred))
    most = max(1, math.floor(context.duration / gait.min_period))
    return max(fewest, min(wanted, most))


@controller("walk")
def plan_walk(context: SegmentContext) -> MotionPlan:
    return plan_gait(context, WALK, cycles_for(context, WALK, count_arcs(context)))
