"""Sit: the hind feet step under the body and the rump goes down to the ground.

The seated pose (:func:`seated_pose`): the forelegs stay straight and
planted where they stand, the fore shoulder joints over them; the torso
pitches nose up about them (at most 66 degrees) until the rump the visitor
drew (the torso stroke behind the body centre,
:attr:`~kiosk.animation.skeleton.Skeleton.rump`, with the tail's base) is on
the ground, and no further than leaves the hind legs room to fold under the
hips. The pose is found by forward kinematics of the whole body, so a deep chest (shoulder
joints well below the spine) or a low pelvis pitches as far as it really
takes. Where the pitch alone does not bring the rump down, the shoulders
lower a little (the forelegs keep 0.85 of their length). Each hind foot
steps forward so that its metatarsus lies flat on the ground
(:attr:`MotionPlan.heel`; a paw drawn tall raises its hock just enough for
the toes to keep their drawn angle within their joint's range), the thigh
forward along the belly and the knee folded beside it. The neck and head
turn back against the pitch (the head stays level) and the tail turns back
against it too and lies along the ground.

Sitting down takes :func:`sit_down_time` (0.3-0.7 s); the animal then holds
the pose to the end of the segment, whatever follows. Getting up is the
next segment's job: the animator blends from this pose into it over at
least 0.3 s (:data:`kiosk.animation.animate.GET_UP_TIME`); a ``stand``
right after a sit keeps sitting (:func:`plan_held`), since a pen held still
asks for nothing new.

Pure: numpy only.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from kiosk.animation.plan import MotionPlan, SegmentContext, controller, posed_angles, smoothstep
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX
from kiosk.sketch.model import LEG_NAMES

__all__ = ["plan_held", "plan_sit", "seated_pose", "sit_down_time"]

#: Steepest torso pitch when seated, radians nose up.
STEEPEST = math.radians(66.0)
#: Hock height above the ground when seated, in H.
HOCK = 0.03
#: Arch of the seated back (radians per spine joint).
SPINE_BEND = 0.03
#: Radians short of the toes joint's limit a seated hind paw's toes are kept.
TOES_MARGIN = 0.05
#: Step height of a hind foot moving under the body, in leg lengths.
STEP_LIFT = 0.08


def sit_down_time(duration: float) -> float:
    """Seconds the animal takes to sit down in a sit of ``duration`` seconds."""
    return float(np.clip(0.45 * duration, 0.3, 0.7))


def seated_pose(context: SegmentContext) -> dict[str, object]:
    """The seated pose in the local frame: ``body`` (2,), ``drop``, ``pitch``,
    ``spine_bend``, ``goals`` (4, 2) toe goals and ``heel`` (4,) absolute heel-link angles
    (NaN: free).

    The torso pitches nose up until the drawn rump (or the tail's base) is on the ground,
    no further than keeps the hips high enough for the hind legs to fold under them.
    """
    skeleton = context.skeleton
    height = skeleton.standing_height
    ground = skeleton.ground_y
    shin = min(float(skeleton.lengths[NODE_INDEX[LEG_CHAINS[leg][1][1]]]) for leg in LEG_NAMES[2:])
    hip_floor = HOCK * height + 0.2 * shin
    chord_vector = skeleton.node("spine_3") - skeleton.node("root")
    rest_angle = math.atan2(chord_vector[1], chord_vector[0])
    hips = [NODE_INDEX[LEG_CHAINS[leg][0]] for leg in LEG_NAMES[2:]]
    root, first, tail = NODE_INDEX["root"], NODE_INDEX["spine_1"], NODE_INDEX["tail_1"]
    rump = skeleton.rump - skeleton.rest[root]

    def posed(lift: np.ndarray, drop: float) -> tuple[np.ndarray, np.ndarray]:
        """The body with the torso pitched ``lift`` ``(n,)`` nose up about the fore shoulder
        joints and lowered ``drop`` pixels (the legs as drawn): ``(n, 32, 2)`` its nodes
        and ``(n,)`` the height above the ground of the lowest point of the drawn rump and
        the tail's base."""
        pitch = -lift - rest_angle  # nose up is negative (y down)
        probe = MotionPlan.standing(replace(context, times=np.zeros(len(lift))))
        probe.pitch[:] = pitch
        probe.spine_bend[:] = SPINE_BEND
        probe.body[:] = body_for(context, pitch, np.full(len(lift), drop))
        _seat_head_and_tail(probe, pitch, 1.0)
        angles, roots = posed_angles(skeleton, probe)
        nodes = skeleton.forward(roots, angles)
        lowest = nodes[:, tail, 1]
        if len(rump):
            turn = skeleton.absolute_angles(angles)[:, first] - skeleton.rest_absolute[first]
            below_root = np.sin(turn)[:, None] * rump[:, 0] + np.cos(turn)[:, None] * rump[:, 1]
            lowest = np.maximum(lowest, nodes[:, root, 1] + below_root.max(axis=1))
        return nodes, ground - lowest

    # Nose up until the rump is on the ground (at most STEEPEST: long legs lower the
    # shoulders instead), but never so far that the hips go below the floor.
    lifts = np.radians(np.arange(0.0, math.degrees(STEEPEST) + 0.25, 0.25))
    nodes, rump_up = posed(lifts, 0.0)
    heights = ground - nodes[:, hips, 1].max(axis=1)
    touching = np.flatnonzero(rump_up <= 0.0)
    k = int(touching[0]) if len(touching) else len(lifts) - 1
    under = np.flatnonzero(heights < hip_floor)
    if len(under):
        k = min(k, max(int(under[0]) - 1, 0))
    drop = 0.0
    if rump_up[k] > 0.0:
        # ... and the shoulders lower for the rest, but the forelegs stay nearly straight
        # (at least 0.85 of their length) and the hips above the floor.
        room = min(
            skeleton.leg_height(leg) - 0.85 * skeleton.leg_length(leg) for leg in LEG_NAMES[:2]
        )
        room = min(room, float(heights[k]) - hip_floor)
        drop = float(np.clip(rump_up[k], 0.0, max(room, 0.0)))
    lifted = -float(np.clip(-lifts[k], skeleton.lower[root], skeleton.upper[root]))
    pitch = -lifted - rest_angle
    body = body_for(context, np.array([pitch]), np.array([drop]))[0]
    # Where the hips are in that pose.
    nodes = posed(np.array([lifted]), drop)[0][0]

    goals = np.array([[context.foot_offset(leg), context.toe_y(leg)] for leg in LEG_NAMES])
    heel = np.full(len(LEG_NAMES), np.nan)
    for k, leg in enumerate(LEG_NAMES):
        if not leg.startswith("rear"):
            continue
        base, chain, _, toes_end = LEG_CHAINS[leg]
        hip = nodes[NODE_INDEX[base]]
        thigh, shin, metatarsus = (float(skeleton.lengths[NODE_INDEX[n]]) for n in chain)
        toe_y = context.toe_y(leg)
        hock_y = ground - HOCK * height
        # The metatarsus rises from the hock to the planted toe no steeper than lets the
        # toes lie at their rest angle within their joint's range (a paw drawn tall sits
        # with its hock a little higher), else their tip would turn on the ground.
        toes = NODE_INDEX[toes_end]
        steepest = float(skeleton.upper[toes] - skeleton.rest_absolute[toes]) - TOES_MARGIN
        rise = min(
            max(hock_y - toe_y, 0.0),
            0.9 * metatarsus,
            metatarsus * math.sin(float(np.clip(steepest, 0.0, math.pi / 2.0))),
        )
        if hock_y > toe_y:
            hock_y = toe_y + rise
        run = math.sqrt(max(metatarsus**2 - rise**2, 0.0))
        # The thigh lies forward along the belly, the knee a little below the hip; the shin
        # comes back down from the knee to the hock.
        vertical = hock_y - hip[1]
        # ... and never into the ground: with the hips low the knee rides up by the chest.
        hip_up = ground - hip[1]
        knee_drop = min(0.15 * thigh, 0.5 * max(vertical, 0.0), hip_up - 0.08 * height)
        knee_drop = max(knee_drop, -0.7 * thigh)
        knee_x = math.sqrt(max(thigh**2 - knee_drop**2, 0.0))
        shin_run = math.sqrt(max(shin**2 - (vertical - knee_drop) ** 2, 0.0))
        hock_x = hip[0] + knee_x - shin_run
        goals[k] = [hock_x + run, toe_y]
        heel[k] = math.atan2(toe_y - hock_y, run)
    return {
        "body": body,
        "drop": drop,
        "pitch": pitch,
        "spine_bend": SPINE_BEND,
        "goals": goals,
        "heel": heel,
    }


def body_for(context: SegmentContext, pitch: np.ndarray, drop: np.ndarray) -> np.ndarray:
    """``(F, 2)`` local body centres that keep the fore shoulder joint where it stands,
    ``drop`` ``(F,)`` pixels lower, with the torso pitched by ``pitch`` ``(F,)``."""
    skeleton = context.skeleton
    root = skeleton.node("root")
    spine_3 = skeleton.node("spine_3")
    chord_vector = spine_3 - root
    chord = float(np.hypot(*chord_vector))
    rest_angle = math.atan2(chord_vector[1], chord_vector[0])
    offset = skeleton.node(LEG_CHAINS["fore_near"][0]) - spine_3
    cos_p, sin_p = np.cos(pitch), np.sin(pitch)
    turned = np.c_[cos_p * offset[0] - sin_p * offset[1], sin_p * offset[0] + cos_p * offset[1]]
    withers = spine_3 + offset - turned + np.c_[np.zeros_like(drop), drop]
    angle = rest_angle + pitch
    body = withers - 0.5 * chord * np.c_[np.cos(angle), np.sin(angle)]
    body[:, 0] -= skeleton.body_centre[0]  # local x: from the standing body centre
    return np.asarray(body)


def _plan(context: SegmentContext, down_time: float) -> MotionPlan:
    """Sitting down over ``down_time`` seconds (0: already seated), then holding."""
    plan = MotionPlan.standing(context)
    times = context.times
    skeleton = context.skeleton
    seat = seated_pose(context)
    amount = smoothstep(times / down_time) if down_time > 0.0 else np.ones(len(times))
    pitch = float(seat["pitch"])  # type: ignore[arg-type]
    plan.pitch[:] = pitch * amount
    # The fore shoulder joints stay over the planted forefeet (lowered by ``drop``), the
    # torso pitching about them; the body centre follows.
    plan.body[:] = body_for(context, plan.pitch, float(seat["drop"]) * amount)  # type: ignore[arg-type]
    plan.spine_bend[:] = float(seat["spine_bend"]) * amount  # type: ignore[arg-type]

    goals = np.asarray(seat["goals"])
    heel = np.asarray(seat["heel"])
    plan.heel = np.full((len(times), len(LEG_NAMES)), np.nan)
    plan.heel_weight = np.zeros((len(times), len(LEG_NAMES)))
    for k, leg in enumerate(LEG_NAMES):
        if not leg.startswith("rear"):
            continue
        # Each hind foot steps forward in the first part of the sit-down (the far one a
        # moment later), then the hock comes down onto the ground behind it.
        late = 0.12 if "far" in leg else 0.0
        if down_time > 0.0:
            s = np.clip((times / down_time - late) / 0.55, 0.0, 1.0)
        else:
            s = np.ones(len(times))
        step = smoothstep(s)
        start = plan.goals[:, k].copy()
        plan.goals[:, k, 0] = start[:, 0] + (goals[k, 0] - start[:, 0]) * step
        lift = STEP_LIFT * skeleton.leg_length(leg) * np.sin(np.pi * s)
        plan.goals[:, k, 1] = goals[k, 1] - lift
        stepping = (s > 0.0) & (s < 1.0)
        plan.contacts[:, k] = ~stepping
        plan.toes_flex[:, k] = 0.5 * np.sin(np.pi * s)
        plan.heel[:, k] = heel[k]
        plan.heel_weight[:, k] = amount

    _seat_head_and_tail(plan, plan.pitch, amount)
    plan.end_standing = False
    plan.end_body_x = 0.0
    plan.notes.update(down_time=down_time)
    return plan


def _seat_head_and_tail(plan: MotionPlan, pitch: np.ndarray, amount: np.ndarray | float) -> None:
    """The head stays level (against the body's ``pitch``, ``(F,)``); the tail turns back
    against it too and lies on the ground, ``amount`` (0..1) of the way to seated."""
    plan.add_angle("neck", -0.6 * pitch)
    plan.add_angle("head", -0.4 * pitch)
    plan.add_angle("tail_1", -0.9 * pitch + 0.25 * amount)
    for i, node in enumerate(("tail_2", "tail_3", "tail_4", "tail_end")):
        plan.add_angle(node, 0.12 * (i + 1) * amount)


@controller("sit")
def plan_sit(context: SegmentContext) -> MotionPlan:
    return _plan(context, sit_down_time(context.duration))


def plan_held(context: SegmentContext) -> MotionPlan:
    """A segment played by an animal already sitting: it stays seated throughout."""
    return _plan(context, 0.0)
