"""An animator defined outside the package, for the "hop" motion of the tests (test only).

A hop is played as a small jump: the jump controller's plan for the segment.
"""

from __future__ import annotations

from kiosk.animation.controllers.jump import plan_jump
from kiosk.animation.plan import MotionPlan, SegmentContext, controller


@controller("hop")
def plan_hop(context: SegmentContext) -> MotionPlan:
    return plan_jump(context)
