"""Jump: anticipation crouch, push-off, a flight under gravity, landing, follow-through.

Timing. The flight is ballistic at the animal's scale (``context.gravity``,
pixels/s^2): from the take-off height to the doodle's apex (``apex_height``
above the standing body) and down to the landing height it takes
``sqrt(2 rise / g) + sqrt(2 fall / g)``. The rest of the drawn time goes to
the crouch (0.15-0.45 s), the push-off (the hind legs extend, as long as it
takes to reach the take-off speed from the crouch), the landing (the body
goes on down for 3-6 frames, 0.05-0.1 s, at a constant deceleration while
the forelegs fold and the body levels out about them) and the
follow-through (the hind feet land, the forelegs step forward, the body
rises back; 0.25-0.45 s). The flight's top comes when the pen reached the
top of the drawn arc where it can.

Drawn slower than that (more time than the jump needs), the jump is not
stretched into a float: it keeps its physical length and the animal stands
still for the rest of the segment, before the crouch and after the
follow-through, so the segment still ends when it was drawn to and the
next segment starts on time. Drawn faster than gravity allows for its
height (the flight would not fit), the jump is lower: the apex comes down
until the flight fits the drawn time, so the flight is never faster than
gravity.

Shape. The root (the pelvis end of the spine) follows the parabola exactly
while no foot is down: the body centre is placed from it and the body's
pitch, which turns nose up at take-off and nose down for the landing, still
at both ends of the flight. Horizontal speed is constant in flight and
eases in during the push-off and out after landing. The forelegs lift
first and tuck, then reach forward and down for the landing over the second
half of the flight; the hind legs push, tuck under the body and land close
behind the forefeet. The tail counterbalances the pitch.

Landing. The forefeet touch down under the shoulders at ``TOUCH_REACH`` of
the legs, the body nose down and, so, higher than standing: that is where
the feet meet the ground, and the fall is taken from there (a body planned
to touch down lower drove the forelegs from 0.92 of their length to 0.65 in
the touch-down frame: a fall stopped dead and a forearm turning 36 degrees
in one frame). The front stops first, at its own constant deceleration, as
the forelegs fold toward ``LANDING_FOLD`` (a small animal's fast landing
deeper, to ``DEEPEST_FOLD``, so that the fall still takes 3 frames); the
body levels out about it while the hips go on down (no lower than
``HIND_LANDING`` of the hind legs); the centre stops at a constant
deceleration. The legs' last joint is chosen frame by frame so that no bone
snaps (the gaits' leg smoothing), and the toes fold or flatten no faster
than ``TOES_RATE``.

Pure: numpy only.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from kiosk.animation.gait import FOLD, _lower_to_reach, _smooth_legs, girdle_gaps
from kiosk.animation.keyframes import KeyFrames
from kiosk.animation.plan import MotionPlan, SegmentContext, controller, posed_angles, smoothstep
from kiosk.sketch.model import LEG_NAMES

__all__ = ["JumpTiming", "plan_jump", "timing"]

#: Fraction of the fore-to-hind foot distance by which the hind feet land closer to the
#: front feet than they stand (at most ``GATHER_REACH`` leg lengths: short legs gather less).
GATHER = 0.4
GATHER_REACH = 0.35
#: Deepest crouch and landing dip, in leg heights.
DEEPEST = 0.3
#: Seconds of the crouch, the landing absorption and the follow-through: (shortest, longest).
CROUCH = (0.15, 0.45)
ABSORB = (0.05, 0.1)
FOLLOW = (0.25, 0.45)
#: How far the forelegs reach (fraction of their length) when the forefeet touch down:
#: not locked straight, so that they can start to fold at once.
TOUCH_REACH = 0.92
#: How far the forelegs fold when they take the landing: from ``TOUCH_REACH`` at
#: touch-down to this (just above the fold limit the gait's lowering keeps).
LANDING_FOLD = 0.62
#: Lowest the hips go over the absorption, in hind-leg lengths above the ground (the hind
#: feet come down under them after).
HIND_LANDING = 0.65
#: Deepest the forelegs fold when the gentler ``LANDING_FOLD`` would stop the fall in
#: less than 3 frames (a small animal's fast landing), in leg lengths.
DEEPEST_FOLD = 0.4
#: Fastest the toes fold or flatten, radians per second (15 degrees a frame at 60 fps).
TOES_RATE = 15.0
#: How far ahead of its rest spot under the shoulder a forefoot lands, in foreleg lengths.
FORE_AHEAD = 0.0
#: How far behind the near forefoot the far one lands: this share of the body's length, but
#: no more than ``FORE_STAGGER_REACH`` foreleg lengths (a long body on short legs planted it
#: a fifth of a leg behind, and its shoulder came down ahead of it past the joint's reach).
FORE_STAGGER = 0.04
FORE_STAGGER_REACH = 0.08
#: Height the body centre rises above standing as the legs extend at take-off, in H.
EXTENSION = 0.08
#: How far the hind legs reach (fraction of their length) when their feet leave the ground:
#: the push has straightened them, and they go on extending back in the air.
TAKEOFF_REACH = 0.85
#: The nose-up pitch at take-off lifts the shoulders by at most this many foreleg lengths
#: (a long body on short legs pitches less).
SHOULDER_LIFT = 0.5
#: Fastest a body pitch change may move any node relative to the root, in H per second
#: (0.2 H a frame at 60 fps, under the 0.35 H rule with room for the legs' own motion).
PITCH_SWEEP = 12.0
#: Fastest pitch change at take-off, radians per second (3 degrees a frame at 60 fps: the
#: legs' own swing adds to every bone's turn).
PITCH_RATE = 3.0


class JumpTiming:
    """When each phase starts (playback seconds from the segment's start) and the flight."""

    def __init__(self, **values: float) -> None:
        self.crouch_start = values["crouch_start"]
        self.push_start = values["push_start"]
        self.takeoff = values["takeoff"]
        self.landing = values["landing"]
        self.absorbed = values["absorbed"]
        self.settled = values["settled"]
        self.apex_height = values["apex_height"]
        self.rise = values["rise"]
        self.fall = values["fall"]

    @property
    def flight(self) -> float:
        return self.landing - self.takeoff


def _drawn_apex_time(context: SegmentContext) -> float | None:
    """Playback seconds from the segment's start at which the pen reached the arc's top."""
    path, times = context.path, context.path_times
    if len(path) < 3 or len(times) != len(path):
        return None
    return float(times[int(np.argmin(path[:, 1]))])


def timing(
    context: SegmentContext,
    crouch: float,
    rise_fall: Callable[[float], tuple[float, float]],
    give: float = 0.0,
) -> JumpTiming:
    """The phases of the jump (see the module docstring); ``crouch`` is its depth in pixels,
    ``rise_fall(apex)`` how far the root rises from take-off to the top and falls from the top
    to the landing for an apex that high (pixels), ``give`` how far the body centre can go on
    down after the forefeet touch (pixels): the absorption lasts as long as stopping the fall in
    that distance at a constant deceleration takes (3-6 frames at 60 fps)."""
    skeleton = context.skeleton
    height = skeleton.standing_height
    duration = max(context.duration, 1e-6)
    gravity = context.gravity
    drawn = context.segment.apex_height
    apex_height = max(float(drawn) if drawn is not None else 0.5 * height, 0.0)
    extension = EXTENSION * height

    def flight_of(apex: float) -> tuple[float, float, float]:
        rise, fall = rise_fall(apex)
        return math.sqrt(2.0 * rise / gravity) + math.sqrt(2.0 * fall / gravity), rise, fall

    shortest = CROUCH[0] + 0.05 + ABSORB[0] + FOLLOW[0]
    flight, rise, fall = flight_of(apex_height)
    room = duration - shortest
    if flight > room:
        # Drawn faster than gravity allows: a lower jump that fits.
        low, high = 0.0, apex_height
        for _ in range(40):
            middle = (low + high) / 2.0
            if flight_of(middle)[0] <= max(room, 0.0):
                low = middle
            else:
                high = middle
        apex_height = low
        flight, rise, fall = flight_of(apex_height)
    up_speed = math.sqrt(2.0 * gravity * rise)
    push = float(np.clip(2.0 * (crouch + extension) / max(up_speed, 1e-6), 0.05, 0.25))
    spare = max(duration - flight - push, 0.0)
    crouch_time = float(np.clip(0.4 * spare, CROUCH[0], CROUCH[1]))
    down_speed = math.sqrt(2.0 * gravity * fall)
    absorb = float(np.clip(2.0 * give / max(down_speed, 1e-6), ABSORB[0], ABSORB[1]))
    follow = float(np.clip(0.5 * spare, FOLLOW[0], FOLLOW[1]))
    total = crouch_time + push + flight + absorb + follow
    if total > duration:
        # Too short even for the shortest phases: squeeze them in proportion.
        scale = max(duration - flight, 0.0) / max(total - flight, 1e-9)
        crouch_time, push, absorb, follow = (v * scale for v in (crouch_time, push, absorb, follow))
        total = duration
    # Put the top of the flight where the pen's top was, if the phases fit around it.
    earliest = crouch_time + push
    latest = duration - flight - absorb - follow
    apex_at = _drawn_apex_time(context)
    if apex_at is None:
        takeoff = (earliest + latest) / 2.0
    else:
        up_time = math.sqrt(2.0 * rise / gravity)
        takeoff = float(np.clip(apex_at - up_time, earliest, max(latest, earliest)))
    return JumpTiming(
        crouch_start=takeoff - push - crouch_time,
        push_start=takeoff - push,
        takeoff=takeoff,
        landing=takeoff + flight,
        absorbed=takeoff + flight + absorb,
        settled=takeoff + flight + absorb + follow,
        apex_height=apex_height,
        rise=rise,
        fall=fall,
    )


def _hermite(
    t: np.ndarray, t0: float, t1: float, p0: float, p1: float, v0: float, v1: float
) -> np.ndarray:
    """The cubic from ``p0`` (velocity ``v0``) at ``t0`` to ``p1`` (``v1``) at ``t1``."""
    span = max(t1 - t0, 1e-9)
    s = np.clip((t - t0) / span, 0.0, 1.0)
    s2, s3 = s * s, s * s * s
    return (
        (2 * s3 - 3 * s2 + 1) * p0
        + (s3 - 2 * s2 + s) * span * v0
        + (-2 * s3 + 3 * s2) * p1
        + (s3 - s2) * span * v1
    )


@controller("jump")
def plan_jump(context: SegmentContext) -> MotionPlan:
    plan = MotionPlan.standing(context)
    skeleton = context.skeleton
    times = context.times
    height = skeleton.standing_height
    rest_y = float(skeleton.body_centre[1])
    distance = context.distance
    body_length = skeleton.body_length
    gravity = context.gravity

    legs = min(skeleton.leg_height(leg) for leg in LEG_NAMES)
    reach = min(skeleton.leg_length(leg) for leg in LEG_NAMES)
    deepest = DEEPEST * legs
    drawn = context.segment.apex_height
    wanted = max(float(drawn) if drawn is not None else 0.5 * height, 0.0)
    crouch = float(np.clip(0.06 * height + 0.22 * wanted, 0.2 * deepest, deepest))
    gather = min(GATHER * body_length, GATHER_REACH * reach)
    landing_x = max(distance, 0.1 * body_length)
    final_x = landing_x + gather
    extension = EXTENSION * height
    extended_y = rest_y - extension
    chord_vector = skeleton.node("spine_3") - skeleton.node("root")
    half_chord = 0.5 * float(np.hypot(*chord_vector))
    rest_angle = math.atan2(chord_vector[1], chord_vector[0])

    hind_reach = min(skeleton.leg_length(leg) for leg in LEG_NAMES[2:])
    fore_reach = min(skeleton.leg_length(leg) for leg in LEG_NAMES[:2])
    # The farthest node from the root: a pitch of dp radians moves it r dp relative to it.
    lever = float(np.hypot(*(skeleton.rest - skeleton.node("root")).T).max())

    def root_below_centre(pitch: float) -> float:
        return -half_chord * math.sin(rest_angle + pitch)

    def pitches(apex: float) -> tuple[float, float]:
        """Nose up for the take-off (steeper for a higher, shorter jump), nose down to land."""
        rise_slope = math.atan2(2.0 * max(apex - extension, 0.0), landing_x / 2.0)
        fall_slope = math.atan2(2.0 * apex, landing_x / 2.0)
        # Landing nose down lifts the hips: no more than the hind legs can still reach down.
        steepest = math.asin(min(1.0, 0.25 * hind_reach / max(half_chord, 1e-6)))
        # Nose up lifts the shoulders: no more than the forelegs can push them.
        highest = math.asin(min(1.0, SHOULDER_LIFT * fore_reach / max(half_chord, 1e-6)))
        return (
            -float(np.clip(0.35 * rise_slope, 0.0, min(0.4, highest))),
            float(np.clip(0.3 * fall_slope, 0.0, min(0.3, steepest))),
        )

    # The forefeet land ahead of the shoulders, reaching: the body then comes forward over
    # them as it goes down, instead of the upper arms swinging back under a falling body.
    ahead = FORE_AHEAD * fore_reach
    stagger = min(FORE_STAGGER * body_length, FORE_STAGGER_REACH * fore_reach)

    def touch_downs(pitch: float) -> dict[str, float]:
        """How far below its shoulder each forefoot is when it touches down on its landing
        spot, the body ``pitch`` nose down and the leg reaching ``TOUCH_REACH`` of its length."""
        cos_l, sin_l = math.cos(pitch), math.sin(pitch)
        out = {}
        for leg, spot in (
            ("fore_near", landing_x + ahead),
            ("fore_far", landing_x + ahead - stagger),
        ):
            base = context.base_offset(leg)
            length = TOUCH_REACH * skeleton.leg_length(leg)
            across = (
                spot + context.foot_offset(leg) - (landing_x + cos_l * base[0] - sin_l * base[1])
            )
            out[leg] = math.sqrt(max(length**2 - across**2, 0.0))
        return out

    def landing_height(pitch: float) -> float:
        """Body centre y when the forefeet touch down, the legs reaching but not locked
        straight (0.92 of their length), so that they can start to fold at once. Nose down,
        that is higher than standing: the feet meet the ground there, and a body planned
        to touch down lower would drive the legs from 0.92 to their standing reach and
        beyond in the touch-down frame (a fall stopped dead, one forearm snapping)."""
        y = -math.inf
        cos_l, sin_l = math.cos(pitch), math.sin(pitch)
        for leg, down in touch_downs(pitch).items():
            base = context.base_offset(leg)
            y = max(y, context.toe_y(leg) - down - (sin_l * base[0] + cos_l * base[1]))
        return y

    def takeoff_centre(pitch: float) -> float:
        """Body centre y at take-off: at least ``EXTENSION`` above standing, and as high as
        the hind legs put it when they leave the ground reaching ``TAKEOFF_REACH`` (the nose-up
        pitch lowers the hips about the body centre; the legs straighten under them)."""
        y = extended_y
        cos_p, sin_p = math.cos(pitch), math.sin(pitch)
        ahead = 0.1 * landing_x  # about where the body centre is when the feet lift
        for leg in LEG_NAMES[2:]:
            base = context.base_offset(leg)
            across = ahead + cos_p * base[0] - sin_p * base[1] - context.foot_offset(leg)
            length = TAKEOFF_REACH * skeleton.leg_length(leg)
            down = math.sqrt(max(length**2 - across**2, 0.0))
            y = min(y, context.toe_y(leg) - down - (sin_p * base[0] + cos_p * base[1]))
        return y

    def rise_fall(apex: float) -> tuple[float, float]:
        up, down = pitches(apex)
        top = rest_y + root_below_centre(0.0) - apex
        start = takeoff_centre(up) + root_below_centre(up)
        end = landing_height(down) + root_below_centre(down)
        return max(start - top, 0.0), max(end - top, 0.0)

    def landing_gives(pitch: float) -> tuple[float, float, float]:
        """How the body can go on down after the forefeet touch with the body ``pitch`` nose
        down: (how far the front can go down as the forelegs fold from their touch-down reach
        to ``LANDING_FOLD``, how far more the body centre can go as the body levels out
        about the front, and the pitch it levels out to), in pixels and radians. The hips
        go on down toward the hind feet, but no lower than ``HIND_LANDING`` of the hind legs
        above the ground once the centre is all the way down."""
        folded = [
            down - LANDING_FOLD * skeleton.leg_length(leg)
            for leg, down in touch_downs(pitch).items()
        ]
        front = max(min(folded), 0.0)
        touch = landing_height(pitch)
        level, end = 0.0, pitch
        for end_pitch in np.linspace(pitch, 0.0, 25)[1:]:
            more = half_chord * (math.sin(rest_angle + pitch) - math.sin(rest_angle + end_pitch))
            centre = touch + front + more
            cos_e, sin_e = math.cos(end_pitch), math.sin(end_pitch)
            if any(
                context.toe_y(leg)
                - (
                    centre
                    + sin_e * context.base_offset(leg)[0]
                    + cos_e * context.base_offset(leg)[1]
                )
                < HIND_LANDING * skeleton.leg_length(leg)
                for leg in LEG_NAMES[2:]
            ):
                break
            level, end = more, float(end_pitch)
        return front, level, end

    # (the hind legs, coming forward under the dipping body to land, must have room too)
    give = sum(landing_gives(pitches(wanted)[1])[:2])
    phases = timing(context, crouch, rise_fall, give)
    apex_height = phases.apex_height
    t_crouch, t_push, t_off = phases.crouch_start, phases.push_start, phases.takeoff
    t_land, t_absorbed, t_settled = phases.landing, phases.absorbed, phases.settled
    flight = max(phases.flight, 1e-6)
    push = max(t_off - t_push, 1e-6)
    # Constant speed in flight; the push accelerates the body to it from the crouch.
    speed = landing_x / (flight + 0.5 * push)
    takeoff_x = 0.5 * push * speed
    takeoff_pitch, landing_pitch = pitches(apex_height)
    landing_y = landing_height(landing_pitch)
    takeoff_y = takeoff_centre(takeoff_pitch)
    pitch = np.zeros(len(times))
    pushing = (times > t_push) & (times <= t_off)
    # The front rises over the push, or longer (from late in the crouch) so that no node
    # sweeps faster than PITCH_SWEEP relative to the root.
    pitch_time = max(
        push,
        1.5 * abs(takeoff_pitch) * lever / (PITCH_SWEEP * height),
        1.5 * abs(takeoff_pitch) / PITCH_RATE,
    )
    pitch_start = max(t_off - pitch_time, t_crouch)
    rising = (times > pitch_start) & (times <= t_off)
    pitch = np.where(
        rising,
        takeoff_pitch * smoothstep((times - pitch_start) / max(t_off - pitch_start, 1e-6)),
        pitch,
    )
    flying = (times > t_off) & (times < t_land)
    in_flight = (times - t_off) / flight
    pitch = np.where(
        flying, takeoff_pitch + (landing_pitch - takeoff_pitch) * smoothstep(in_flight), pitch
    )
    plan.pitch[:] = pitch
    bend = np.where(
        flying, -0.08 * np.sin(np.pi * np.clip(in_flight, 0.0, 1.0)), 0.0
    ) + 0.06 * np.where(
        times <= t_off, smoothstep((times - t_crouch) / max(t_push - t_crouch, 1e-6)), 0.0
    ) * (1.0 - smoothstep((times - t_push) / push))
    plan.spine_bend[:] = bend

    # Vertical: crouch, push (accelerating up to the take-off speed), flight, absorb, settle.
    up_speed = math.sqrt(2.0 * gravity * phases.rise)
    down_speed = math.sqrt(2.0 * gravity * phases.fall)
    crouch_y = rest_y + crouch
    absorb_time = max(t_absorbed - t_land, 1e-6)
    # The fall stops at a constant deceleration over the absorption (3-6 frames): the
    # forelegs fold and brake the front (sooner, at their own constant deceleration), and
    # the body levels out about it while the hips go on down.
    lowest_y = landing_y + 0.5 * down_speed * absorb_time
    front_give, level_give, level_pitch = landing_gives(landing_pitch)
    centre_drop = lowest_y - landing_y
    if centre_drop <= front_give + level_give:
        front_drop = centre_drop * front_give / max(front_give + level_give, 1e-9)
    else:  # not room enough for 3 frames: the forelegs fold deeper, down to DEEPEST_FOLD
        deepest_front = front_give + (LANDING_FOLD - DEEPEST_FOLD) * fore_reach
        front_drop = min(centre_drop - level_give, deepest_front)
        centre_drop = front_drop + level_give
        lowest_y = landing_y + centre_drop
        t_absorbed = t_land + 2.0 * centre_drop / max(down_speed, 1e-6)
        absorb_time = t_absorbed - t_land
    front_time = 2.0 * front_drop / max(down_speed, 1e-6)
    y = np.full(len(times), rest_y)
    x = np.zeros(len(times))
    crouching = (times > t_crouch) & (times <= t_push)
    y = np.where(
        crouching,
        rest_y + crouch * smoothstep((times - t_crouch) / max(t_push - t_crouch, 1e-6)),
        y,
    )
    y = np.where(pushing, _hermite(times, t_push, t_off, crouch_y, takeoff_y, 0.0, -up_speed), y)
    x = np.where(pushing, _hermite(times, t_push, t_off, 0.0, takeoff_x, 0.0, speed), x)
    # Before the feet leave the ground the front rises about the hips, not the body centre:
    # the centre goes up with the pitch so that the hips only ever rise over the push.
    hip = np.mean([context.base_offset(leg) for leg in LEG_NAMES[2:]], axis=0)

    def hip_sink(p: np.ndarray | float) -> np.ndarray:
        return np.asarray(np.sin(p) * hip[0] + (np.cos(p) - 1.0) * hip[1])

    grounded = times <= t_off
    progress = np.clip((y - crouch_y) / min(takeoff_y - crouch_y, -1e-9), 0.0, 1.0)
    y = np.where(
        grounded & (times > pitch_start),
        y - hip_sink(pitch) + hip_sink(takeoff_pitch) * np.where(pushing, progress, 0.0),
        y,
    )
    x = np.where(flying, takeoff_x + speed * (times - t_off), x)
    absorbing = (times >= t_land) & (times < t_absorbed)
    y = np.where(
        absorbing,
        _hermite(times, t_land, t_absorbed, landing_y, lowest_y, down_speed, 0.0),
        y,
    )
    settling = times >= t_absorbed
    y = np.where(
        settling,
        lowest_y
        + (rest_y - lowest_y)
        * smoothstep((times - t_absorbed) / max(t_settled - t_absorbed, 1e-6)),
        y,
    )
    # Over the absorption the pitch follows from where the front and the centre are (the
    # front stops first); then the body levels out (no faster than PITCH_SWEEP).
    since = np.clip(times - t_land, 0.0, None)
    front_y = np.where(
        since < front_time,
        down_speed * since - 0.5 * down_speed * since**2 / max(front_time, 1e-9),
        front_drop,
    )
    centre_y = y - landing_y
    chord_sin = np.clip(
        math.sin(rest_angle + landing_pitch) + (front_y - centre_y) / max(half_chord, 1e-9),
        -1.0,
        1.0,
    )
    pitch = np.where(absorbing, np.arcsin(chord_sin) - rest_angle, pitch)
    end_pitch = (
        float(np.arcsin(chord_sin[absorbing][-1]) - rest_angle) if absorbing.any() else level_pitch
    )
    level_at = t_absorbed + 0.25 * (t_settled - t_absorbed)
    level_at = max(level_at, t_absorbed + 1.5 * abs(end_pitch) * lever / (PITCH_SWEEP * height))
    pitch = np.where(
        settling,
        end_pitch * (1.0 - smoothstep((times - t_absorbed) / max(level_at - t_absorbed, 1e-6))),
        pitch,
    )
    plan.pitch[:] = pitch
    # After landing the body slows from its flight speed to a stop at the gathered stance:
    # x = landing + d (1 - (1 - s)^k) starts at that speed and never overshoots.
    follow_time = max(t_settled - t_land, 1e-6)
    power = max(speed * follow_time / max(final_x - landing_x, 1e-6), 2.0)
    s_after = np.clip((times - t_land) / follow_time, 0.0, 1.0)
    after = times >= t_land
    x = np.where(after, landing_x + (final_x - landing_x) * (1.0 - (1.0 - s_after) ** power), x)
    plan.body[:, 0] = x
    plan.body[:, 1] = y

    # In flight the root follows the parabola under gravity: place the body centre from it.
    offset = _root_offset(context, plan)  # (F, 2) root minus body centre
    root_start = takeoff_y + float(np.interp(t_off, times, offset[:, 1])) if len(times) else 0.0
    root_end = landing_y + float(np.interp(t_land, times, offset[:, 1])) if len(times) else 0.0
    tau = times - t_off
    v0 = (root_end - root_start - 0.5 * gravity * flight**2) / flight
    root_y = root_start + v0 * tau + 0.5 * gravity * tau**2
    plan.body[flying, 1] = root_y[flying] - offset[flying, 1]

    # Feet: where each lands, and a tuck-and-reach in the body's frame while it flies.
    fore_land = {
        "fore_near": landing_x + ahead + context.foot_offset("fore_near"),
        "fore_far": landing_x + ahead + context.foot_offset("fore_far") - stagger,
    }
    rear_land = {leg: final_x + context.foot_offset(leg) for leg in ("rear_near", "rear_far")}
    lead = 0.2 * push
    t_rear_land = t_land + 0.5 * (t_absorbed - t_land) + 0.25 * (t_settled - t_absorbed)
    # The forefeet push the front up and leave the ground half-way through its rise.
    fore_lift = min(t_push, pitch_start + 0.5 * (t_off - pitch_start))
    schedules = {
        "fore_near": (fore_lift, t_land, fore_land["fore_near"]),
        "fore_far": (fore_lift - lead, t_land, fore_land["fore_far"]),
        "rear_near": (t_off, t_rear_land, rear_land["rear_near"]),
        "rear_far": (t_off - 0.3 * lead, t_rear_land + 0.3 * absorb_time, rear_land["rear_far"]),
    }
    for k, leg in enumerate(LEG_NAMES):
        lift_t, land_t, land_x = schedules[leg]
        rest_x = context.foot_offset(leg)
        toe_y = context.toe_y(leg)
        length = skeleton.leg_length(leg)
        base = context.base_offset(leg)
        fore = leg.startswith("fore")
        span = max(land_t - lift_t, 1e-6)
        # The foot relative to its shoulder or hip (body frame), in leg lengths: forelegs
        # tuck, then reach forward and down over the second half of the flight; hind legs
        # push back, then tuck under the body and come forward to land.
        keys = (
            [(0.0, [0.0, 0.95]), (0.3, [0.15, 0.74]), (0.5, [0.25, 0.76]), (1.0, [0.4, 0.86])]
            if fore
            else [(0.0, [0.0, 0.95]), (0.25, [-0.25, 0.85]), (0.6, [0.15, 0.72]), (1.0, [0.3, 0.8])]
        )
        cos_p, sin_p = np.cos(plan.pitch), np.sin(plan.pitch)
        base_x = plan.body[:, 0] + cos_p * base[0] - sin_p * base[1]
        base_y = plan.body[:, 1] + sin_p * base[0] + cos_p * base[1]
        # The swing starts from where the foot is in the body's frame when it lifts, so it
        # goes with the body from the first frame (a foot left behind by a fast take-off
        # would stretch the leg and then snap it up).
        at = float(np.clip(lift_t, times[0], times[-1])) if len(times) else 0.0
        bx, by = (float(np.interp(at, times, v)) for v in (base_x, base_y))
        angle = float(np.interp(at, times, plan.pitch))
        dx, dy = rest_x - bx, toe_y - by
        lift_from = [
            (math.cos(angle) * dx + math.sin(angle) * dy) / length,
            (-math.sin(angle) * dx + math.cos(angle) * dy) / length / 0.97,
        ]
        keys[0] = (0.0, lift_from)
        tuck = KeyFrames.of([(lift_t + s * span, value) for s, value in keys])
        air = (times > lift_t) & (times < land_t)
        offsets = tuck.sample(times) * length * np.array([1.0, 0.97])
        air_x = base_x + cos_p * offsets[:, 0] - sin_p * offsets[:, 1]
        air_y = base_y + sin_p * offsets[:, 0] + cos_p * offsets[:, 1]
        # Blend into the landing spot over the last part of the swing.
        window = 0.3 * span
        blend = smoothstep((times - (land_t - window)) / window)
        air_x = air_x + (land_x - air_x) * blend
        air_y = air_y + (toe_y - air_y) * blend
        planted_x = np.where(times <= lift_t, rest_x, land_x)
        # A foot reaching for a landing spot still out of reach stretches toward it, never
        # further than 0.92 of the leg.
        dx, dy = air_x - base_x, air_y - base_y
        far = np.hypot(dx, dy)
        most = TOUCH_REACH if fore else 0.92
        shrink = np.minimum(1.0, most * skeleton.leg_length(leg) / np.maximum(far, 1e-9))
        air_x, air_y = base_x + dx * shrink, base_y + dy * shrink
        plan.goals[:, k, 0] = np.where(air, air_x, planted_x)
        plan.goals[:, k, 1] = np.where(air, np.minimum(air_y, toe_y), toe_y)
        plan.contacts[:, k] = ~air
        plan.toes_flex[:, k] = np.where(
            air, 0.9 * np.sin(np.pi * np.clip((times - lift_t) / span, 0.0, 1.0)), 0.0
        )

    # Follow-through: the forelegs step forward to stand over the gathered hind feet.
    step_start = t_rear_land + 0.3 * absorb_time
    step_end = max(t_settled - 0.02, step_start + 0.1)
    for k, leg in enumerate(LEG_NAMES[:2]):
        start = step_start + (0.2 * (step_end - step_start) if "far" in leg else 0.0)
        end = step_end - (0.0 if "far" in leg else 0.2 * (step_end - step_start))
        stepping = (times > start) & (times < end)
        s = np.clip((times - start) / (end - start), 0.0, 1.0)
        target = final_x + context.foot_offset(leg)
        landed = fore_land[leg]
        step_x = landed + (target - landed) * smoothstep(s)
        lift = max(0.1 * skeleton.leg_length(leg), 0.04 * height) * np.sin(np.pi * s)
        late = times >= end
        plan.goals[stepping, k, 0] = step_x[stepping]
        plan.goals[stepping, k, 1] = context.toe_y(leg) - lift[stepping]
        plan.goals[late, k, 0] = target
        plan.contacts[stepping, k] = False
        plan.toes_flex[stepping, k] = 0.4 * np.sin(np.pi * s[stepping])

    lowered = plan.body[:, 1].copy()
    # Once the forefeet are down, the hind feet coming forward to land count too: the body
    # does not dip lower than they can fold under it (else it would spring up when they land).
    counted = plan.contacts | (times >= t_land)[:, None]
    # While the forelegs take the landing they fold deeper than a gait's lowering lets them
    # (down to DEEPEST_FOLD), until the body has risen off them again.
    fore_reach_now = _reach(context, plan, LEG_NAMES[:2])
    deep = (times >= t_land) & (fore_reach_now < FOLD + 0.02)
    if deep.any():
        last = int(np.flatnonzero(deep)[-1])
        deep[int(np.flatnonzero(times >= t_land)[0]) : last + 1] = True
    counted[deep, :2] = False
    _lower_to_reach(context, plan, only=counted)
    plan.body[flying, 1] = lowered[flying]
    # A lifted foot's goal is in the body's frame: it moves with the body (a foot left where
    # it was while the body is raised over folded hind legs would stretch its leg straight).
    moved = plan.body[:, 1] - lowered
    for k, leg in enumerate(LEG_NAMES):
        lifted = ~plan.contacts[:, k]
        plan.goals[lifted, k, 1] = np.minimum(
            plan.goals[lifted, k, 1] + moved[lifted], context.toe_y(leg)
        )
        # Toes fold only as far as the foot is off the ground (a foot skimming it keeps them
        # flat rather than have them flipped up out of the ground in one frame).
        clearance = (context.toe_y(leg) - plan.goals[:, k, 1]) / (0.15 * skeleton.leg_length(leg))
        plan.toes_flex[:, k] *= np.clip(clearance, 0.0, 1.0)
        # ... and they neither fold nor flatten faster than TOES_RATE (a foot meeting the
        # ground with the body dropping fast would flip them flat in one frame).
        plan.toes_flex[:, k] = _rate_limited(plan.toes_flex[:, k], times, TOES_RATE)

    _smooth_legs(context, plan)
    # The head stays on the target; the tail swings against the pitch.
    fade = np.clip(plan.pitch, -1.0, 1.0)
    plan.add_angle("neck", -0.5 * fade)
    plan.add_angle("head", -0.3 * fade)
    plan.add_angle("tail_1", -0.5 * fade)
    plan.end_body_x = final_x
    plan.notes.update(
        apex_time=float(t_off + math.sqrt(2.0 * phases.rise / gravity)),
        apex_height=apex_height,
        landing_x=landing_x,
        crouch=crouch,
        takeoff_time=float(t_off),
        fore_land_time=float(t_land),
        rear_land_time=float(t_rear_land),
        flight_time=float(flight),
    )
    return plan


def _rate_limited(values: np.ndarray, times: np.ndarray, rate: float) -> np.ndarray:
    """``values`` ``(F,)`` (non-negative) lowered where needed so that they change by at most
    ``rate`` per second between frames (a lower value wins: it pulls its neighbours down)."""
    out = values.copy()
    steps = np.diff(times) * rate
    for f in range(1, len(out)):
        out[f] = min(out[f], out[f - 1] + steps[f - 1])
    for f in range(len(out) - 2, -1, -1):
        out[f] = min(out[f], out[f + 1] + steps[f])
    return out


def _reach(context: SegmentContext, plan: MotionPlan, legs: tuple[str, ...]) -> np.ndarray:
    """``(F,)`` the shortest distance of a foot goal of ``legs`` from its shoulder or hip, in
    leg lengths, as the plan poses the body."""
    columns = [LEG_NAMES.index(leg) for leg in legs]
    lengths = np.array([context.skeleton.leg_length(leg) for leg in legs])
    return (girdle_gaps(context, plan)[:, columns] / lengths).min(axis=1)


def _root_offset(context: SegmentContext, plan: MotionPlan) -> np.ndarray:
    """``(F, 2)`` where the root is from the body centre, given the plan's pitch and bend."""
    angles, roots = posed_angles(context.skeleton, plan)
    del angles
    return np.asarray(roots - plan.body)
