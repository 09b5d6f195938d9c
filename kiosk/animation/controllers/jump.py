"""Jump: anticipation crouch, take-off, flight, front feet first on landing, follow-through.

Phases (fractions of the segment): the body crouches with all feet planted,
deeper for a higher jump (inverse kinematics holds the feet); the forelegs
lift, then the hind legs push off at an angle that is steeper for a higher
jump; in flight the body centre follows two half-parabolas that meet at the
doodle's apex, ``apex_height`` above its standing height at ``apex_x``,
pitched along its path, the legs tucking and reaching from key frames; the
front feet land first at the arc's end and are pinned; the hind feet land
close behind them (inverse kinematics: the legs are the visitor's own); the
constraint moves to the hind feet while the forelegs step forward and the
body rises back to standing.

Pure: numpy only.
"""

from __future__ import annotations

import numpy as np

from kiosk.animation.gait import _lower_to_reach
from kiosk.animation.keyframes import KeyFrames
from kiosk.animation.plan import MotionPlan, SegmentContext, controller, smoothstep
from kiosk.sketch.model import LEG_NAMES

#: Fraction of the fore-to-hind foot distance by which the hind feet land closer to the
#: front feet than they stand (at most ``GATHER_REACH`` leg lengths: short legs gather less).
GATHER = 0.4
GATHER_REACH = 0.7
#: Deepest crouch and landing dip, in leg heights.
DEEPEST = 0.3


@controller("jump")
def plan_jump(context: SegmentContext) -> MotionPlan:
    plan = MotionPlan.standing(context)
    skeleton = context.skeleton
    times = context.times
    duration = max(context.duration, 1e-6)
    height = skeleton.standing_height
    rest_y = float(skeleton.body_centre[1])
    apex_height = float(
        context.segment.apex_height if context.segment.apex_height is not None else 0.5 * height
    )
    apex_height = max(apex_height, 0.0)
    distance = context.distance
    body_length = skeleton.body_length

    t_crouch = 0.2 * duration
    t_fore_off = 0.23 * duration
    t_takeoff = 0.3 * duration
    t_fore_land = 0.62 * duration
    t_rear_land = 0.7 * duration
    t_step = 0.78 * duration
    t_stepped = 0.93 * duration

    legs = min(skeleton.leg_height(leg) for leg in LEG_NAMES)
    reach = min(skeleton.leg_length(leg) for leg in LEG_NAMES)
    deepest = DEEPEST * legs
    crouch = float(np.clip(0.06 * height + 0.22 * apex_height, 0.2 * deepest, deepest))
    absorb = float(np.clip(0.06 * height + 0.1 * apex_height, 0.2 * deepest, 0.75 * deepest))
    takeoff_x = 0.04 * body_length
    landing_x = max(distance, takeoff_x)
    if context.apex is not None and landing_x - takeoff_x > 1e-6:
        apex_x = float(
            np.clip(
                context.apex,
                takeoff_x + 0.1 * (landing_x - takeoff_x),
                landing_x - 0.1 * (landing_x - takeoff_x),
            )
        )
    else:
        apex_x = (takeoff_x + landing_x) / 2.0
    gather = min(GATHER * body_length, GATHER_REACH * reach)
    gathered_x = landing_x + gather / 2.0
    final_x = landing_x + gather

    # Flight: constant horizontal speed, two half-parabolas in time meeting at the apex.
    rise_fraction = (apex_x - takeoff_x) / max(landing_x - takeoff_x, 1e-6)
    t_apex = t_takeoff + rise_fraction * (t_fore_land - t_takeoff)
    apex_y = rest_y - apex_height
    rise_slope = np.arctan2(2.0 * apex_height, max(apex_x - takeoff_x, 1e-6))
    fall_slope = np.arctan2(2.0 * apex_height, max(landing_x - apex_x, 1e-6))
    takeoff_pitch = -float(np.clip(0.35 * rise_slope, 0.0, 0.4))
    landing_pitch = float(np.clip(0.3 * fall_slope, 0.0, 0.3))
    # Pitching turns the body about its centre: lift it so the planted end keeps its height.
    half = 0.5 * skeleton.torso_length
    takeoff_y = rest_y - abs(np.sin(takeoff_pitch)) * half
    landing_y = rest_y - abs(np.sin(landing_pitch)) * half * 0.8

    before = KeyFrames.of(
        [
            (0.0, [0.0, rest_y, 0.0, 0.0]),
            (t_crouch, [0.0, rest_y + crouch, 0.0, 0.06]),
            # The body tilts up only once the forelegs are off the ground.
            (t_fore_off + 0.01 * duration, [0.0, rest_y + crouch, 0.0, 0.06]),
            (t_takeoff, [takeoff_x, takeoff_y, takeoff_pitch, -0.08]),
        ]
    )
    after = KeyFrames.of(
        [
            (t_fore_land, [landing_x, landing_y, landing_pitch, 0.0]),
            (t_rear_land, [gathered_x, rest_y + absorb, 0.05, 0.08]),
            (t_step, [gathered_x, rest_y + 0.6 * absorb, 0.0, 0.04]),
            (t_stepped, [final_x, rest_y, 0.0, 0.0]),
            (duration, [final_x, rest_y, 0.0, 0.0]),
        ]
    )
    flying = (times > t_takeoff) & (times < t_fore_land)
    track = np.where((times <= t_takeoff)[:, None], before.sample(times), after.sample(times))
    flight_s = (times - t_takeoff) / max(t_fore_land - t_takeoff, 1e-6)
    flight_x = takeoff_x + (landing_x - takeoff_x) * flight_s
    rise = (times - t_takeoff) / max(t_apex - t_takeoff, 1e-6)
    fall = (t_fore_land - times) / max(t_fore_land - t_apex, 1e-6)
    flight_y = np.where(
        times <= t_apex,
        apex_y + (takeoff_y - apex_y) * (1.0 - rise) ** 2,
        apex_y + (landing_y - apex_y) * (1.0 - fall) ** 2,
    )
    flight_pitch = np.where(
        times <= t_apex,
        takeoff_pitch * (1.0 - smoothstep(rise)),
        landing_pitch * (1.0 - smoothstep(fall)),
    )
    track[flying, 0] = flight_x[flying]
    track[flying, 1] = flight_y[flying]
    track[flying, 2] = flight_pitch[flying]
    track[flying, 3] = -0.08 * (1.0 - smoothstep(flight_s[flying] * 2.0))
    plan.body[:, 0] = track[:, 0]
    plan.body[:, 1] = track[:, 1]
    plan.pitch[:] = track[:, 2]
    plan.spine_bend[:] = track[:, 3]

    # Feet: where each lands, and a tuck-and-reach in the body's frame while it flies.
    fore_land = {
        "fore_near": landing_x + context.foot_offset("fore_near"),
        "fore_far": landing_x + context.foot_offset("fore_far") - 0.04 * body_length,
    }
    # Both hind feet land where they will stand when the animal has finished the jump:
    # ``gather`` closer to the front feet than standing.
    rear_land = {leg: final_x + context.foot_offset(leg) for leg in ("rear_near", "rear_far")}
    # The far feet leave a moment before the near ones (so no planted foot is dragged into
    # the flight) and land a moment after.
    lead = 0.015 * duration
    schedules = {
        "fore_near": (t_fore_off, t_fore_land, fore_land["fore_near"]),
        "fore_far": (t_fore_off - lead, t_fore_land + lead, fore_land["fore_far"]),
        "rear_near": (t_takeoff, t_rear_land, rear_land["rear_near"]),
        "rear_far": (t_takeoff - lead, t_rear_land + lead, rear_land["rear_far"]),
    }
    for k, leg in enumerate(LEG_NAMES):
        lift_t, land_t, land_x = schedules[leg]
        rest_x = context.foot_offset(leg)
        toe_y = context.toe_y(leg)
        reach = skeleton.leg_length(leg)
        base = context.base_offset(leg)
        fore = leg.startswith("fore")
        # Key frames of the foot relative to its shoulder or hip (body frame), in leg lengths.
        tuck = KeyFrames.of(
            [
                (lift_t, [0.0, 1.0]),
                (lift_t + 0.3 * (land_t - lift_t), [0.25, 0.55] if fore else [-0.35, 0.75]),
                (lift_t + 0.65 * (land_t - lift_t), [0.2, 0.6] if fore else [0.25, 0.55]),
                (land_t, [0.3, 0.85] if fore else [0.3, 0.8]),
            ]
        )
        air = (times > lift_t) & (times < land_t)
        offsets = tuck.sample(times) * reach * np.array([1.0, 0.97])
        cos_p, sin_p = np.cos(plan.pitch), np.sin(plan.pitch)
        base_x = plan.body[:, 0] + cos_p * base[0] - sin_p * base[1]
        base_y = plan.body[:, 1] + sin_p * base[0] + cos_p * base[1]
        air_x = base_x + cos_p * offsets[:, 0] - sin_p * offsets[:, 1]
        air_y = base_y + sin_p * offsets[:, 0] + cos_p * offsets[:, 1]
        # Blend into the landing spot over the last part of the flight.
        window = 0.12 * duration
        blend = smoothstep((times - (land_t - window)) / window)
        air_x = air_x + (land_x - air_x) * blend
        air_y = air_y + (toe_y - air_y) * blend
        # ... and out of the take-off spot at its start.
        leave = smoothstep((times - lift_t) / (0.06 * duration))
        air_x = rest_x + (air_x - rest_x) * leave
        air_y = toe_y + (air_y - toe_y) * leave
        planted_x = np.where(times <= lift_t, rest_x, land_x)
        plan.goals[:, k, 0] = np.where(air, air_x, planted_x)
        plan.goals[:, k, 1] = np.where(air, np.minimum(air_y, toe_y), toe_y)
        plan.contacts[:, k] = ~air
        plan.toes_flex[:, k] = np.where(
            air, 0.9 * np.sin(np.pi * np.clip((times - lift_t) / (land_t - lift_t), 0.0, 1.0)), 0.0
        )

    # Follow-through: the forelegs step forward to stand over the gathered hind feet.
    for k, leg in enumerate(LEG_NAMES[:2]):
        start = t_step + (0.03 * duration if "far" in leg else 0.0)
        end = t_stepped - (0.0 if "far" in leg else 0.03 * duration)
        stepping = (times > start) & (times < end)
        s = np.clip((times - start) / (end - start), 0.0, 1.0)
        target = final_x + context.foot_offset(leg)
        landed = fore_land[leg]
        x = landed + (target - landed) * smoothstep(s)
        lift = 0.1 * skeleton.leg_length(leg) * np.sin(np.pi * s)
        late = times >= end
        plan.goals[stepping, k, 0] = x[stepping]
        plan.goals[stepping, k, 1] = context.toe_y(leg) - lift[stepping]
        plan.goals[late, k, 0] = target
        plan.contacts[stepping, k] = False
        plan.toes_flex[stepping, k] = 0.7 * np.sin(np.pi * s[stepping])

    grounded = ~flying
    lowered = plan.body[:, 1].copy()
    _lower_to_reach(context, plan, only=plan.contacts)
    plan.body[flying, 1] = lowered[flying]
    plan.body[grounded, 1] = plan.body[grounded, 1]

    fade = np.clip(plan.pitch, -1.0, 1.0)
    plan.add_angle("neck", -0.5 * fade)
    plan.add_angle("head", -0.3 * fade)
    plan.end_body_x = final_x
    plan.notes.update(
        apex_time=float(t_apex),
        apex_x=apex_x,
        landing_x=landing_x,
        crouch=crouch,
        fore_land_time=float(t_fore_land),
        rear_land_time=float(t_rear_land),
    )
    return plan
