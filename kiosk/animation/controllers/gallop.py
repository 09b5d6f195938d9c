"""Gallop: the cat's rotary four-beat (left hind, right hind, right fore, left fore), suspension.

Each foot is down 30% of the cycle; after the last fore foot lifts, no foot
touches the ground until the first hind foot lands again, and the body rises.
The spine flexes and extends once per cycle. Each ground touch of the doodle
is one cycle: the near fore foot lands on the foothold.

Pure: numpy only.
"""

from __future__ import annotations

from kiosk.animation.controllers.walk import cycles_for
from kiosk.animation.gait import Gait, plan_gait
from kiosk.animation.plan import MotionPlan, SegmentContext, controller

GALLOP = Gait(
    footfall={"rear_near": 0.0, "rear_far": 0.1, "fore_far": 0.4, "fore_near": 0.5},
    duty=0.3,
    lift=0.13,
    bob=0.0,
    bobs_per_cycle=1,
    hop=0.06,
    pitch_swing=0.08,
    spine_swing=0.07,
    head_nod=0.05,
    tail_sway=0.1,
    toes_flex=1.1,
    min_period=0.3,
    preferred_stride=1.8,
    lead="fore_near",
)


@controller("gallop")
def plan_gallop(context: SegmentContext) -> MotionPlan:
    touches = len(context.footholds)
    return plan_gait(context, GALLOP, cycles_for(context, GALLOP, touches + 1 if touches else 0))
