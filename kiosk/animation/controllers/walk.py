"""Walk: the body plan's four-beat walk (a lateral sequence: left hind, left fore, right
hind, right fore), two or three feet always down.

The near legs are the animal's left side when it faces right; the sequence
is the same cycle whichever side is near. How many cycles the segment takes
follows the body's size at the doodle's speed (dynamic similarity, see
:func:`kiosk.animation.gait.timed_cycles`), as long as the legs drawn can
take the stride; the body dips a little at each footfall pair. A walk drawn
faster than the animal walks (the body plan's ``trot_above_froude``: no walk
goes above Froude number 1, and a horse trots from 0.35;
:func:`kiosk.animation.gait.gait_for`), or one the legs could take only in a
scurry of short quick steps (:data:`kiosk.animation.gait.SCURRY`,
:func:`kiosk.animation.gait.plan_drawn`), is trotted instead.

Pure: numpy only.
"""

from __future__ import annotations

from kiosk.animation.body import DEFAULT_BODY
from kiosk.animation.gait import plan_drawn
from kiosk.animation.plan import MotionPlan, SegmentContext, controller

#: The default body plan's walk (a cat's).
WALK = DEFAULT_BODY.gaits["walk"]


@controller("walk")
def plan_walk(context: SegmentContext) -> MotionPlan:
    return plan_drawn(context, "walk")
