"""Gallop: the body plan's gallop (a cat's or dog's rotary LH RH RF LF, a horse's transverse
LH RH LF RF), or its three-beat canter when the gallop is drawn slowly.

Each foot is down about 30% of the cycle; after the last fore foot lifts, no
foot touches the ground until the first hind foot lands again (the gathered
suspension), and the body rises. The stride follows the body's size at the
doodle's speed but is never shorter than two hip heights; the legs reach
out fore and aft, the spine flexes as the feet gather and extends as they
reach out, and the head is held steady. Each ground touch of the doodle is
taken by the nearest fore-foot landing.

Pure: numpy only.
"""

from __future__ import annotations

from kiosk.animation.body import DEFAULT_BODY
from kiosk.animation.gait import plan_drawn
from kiosk.animation.plan import MotionPlan, SegmentContext, controller

#: The default body plan's gallop (a cat's).
GALLOP = DEFAULT_BODY.gaits["gallop"]


@controller("gallop")
def plan_gallop(context: SegmentContext) -> MotionPlan:
    return plan_drawn(context, "gallop")
