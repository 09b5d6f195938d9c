"""Trot: diagonal pairs (left fore with right hind, right fore with left hind) move together.

The body plan says how long each foot is down: a cat's trot (duty 0.5)
always has a pair planted, a horse's (duty 0.4) has a moment of flight
after each pair lifts. The cycle count follows the body's size at the
doodle's speed; each ground touch of the doodle is taken by the nearest
fore-foot landing, which is moved onto it. A trot drawn faster than
quadrupeds trot (the body plan's ``gallop_above_froude``) is galloped instead
(:func:`kiosk.animation.gait.gait_for`).

Pure: numpy only.
"""

from __future__ import annotations

from kiosk.animation.body import DEFAULT_BODY
from kiosk.animation.gait import plan_drawn
from kiosk.animation.plan import MotionPlan, SegmentContext, controller

#: The default body plan's trot (a cat's).
TROT = DEFAULT_BODY.gaits["trot"]


@controller("trot")
def plan_trot(context: SegmentContext) -> MotionPlan:
    return plan_drawn(context, "trot")
