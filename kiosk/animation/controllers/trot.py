"""Trot: diagonal pairs (left fore with right hind, right fore with left hind) move together.

Each ground touch of the doodle is one pair's landing: the leading fore foot
of that pair lands on the foothold. Two touches make one cycle, plus one
closing step that brings the animal back to standing.

Pure: numpy only.
"""

from __future__ import annotations

import math

from kiosk.animation.controllers.walk import cycles_for
from kiosk.animation.gait import Gait, plan_gait
from kiosk.animation.plan import MotionPlan, SegmentContext, controller

TROT = Gait(
    footfall={"fore_near": 0.0, "rear_far": 0.0, "fore_far": 0.5, "rear_near": 0.5},
    duty=0.5,
    lift=0.14,
    bob=0.02,
    bobs_per_cycle=2,
    head_nod=0.03,
    tail_sway=0.06,
    toes_flex=1.0,
    min_period=0.32,
    preferred_stride=1.1,
    lead="fore_near",
    touches_per_cycle=2,
)


@controller("trot")
def plan_trot(context: SegmentContext) -> MotionPlan:
    touches = len(context.footholds)
    arcs = math.ceil(touches / 2) + 1 if touches else 0
    return plan_gait(context, TROT, cycles_for(context, TROT, arcs))
