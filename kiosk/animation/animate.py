"""The animator: segments in, one :class:`~kiosk.animation.model.Pose` per frame out.

:func:`animate` plays the segments one after another, each in its drawn time
divided by the speed. For each it asks the segment type's controller
(:data:`~kiosk.animation.plan.CONTROLLERS`) for a plan in the segment's local
frame, then, over all frames at once where it can:

1. poses the body (root position, body pitch, spine bend, key-frame angles)
   by forward kinematics, which gives each leg's shoulder or hip;
2. solves each leg by CCD inverse kinematics toward its foot goal, frame by
   frame, each frame starting from the previous frame's solution (so a leg
   changes little between frames and a sweep or two suffices);
3. lays planted toes flat, folds lifted ones, keeps every toe above the
   ground line;
4. adds the tail's follow-through: the tail joints turn with the body's
   vertical speed, each a little later than the one before; a tail that
   would go below the ground line is turned up to lie along it;
5. fits the body to what the legs can do (:func:`_solve`): a plan made for
   the drawing's proportions can ask a leg to fold further than its joints
   allow (feet drawn well fore or aft, a small animal's deep landing, a
   cat's drawing played as a horse), and then the foot would go through the
   ground; that girdle is raised and the body pitched just enough, eased
   over a few frames, and the legs solved again; a girdle whose planted leg
   is stretched short of its foot is lowered, a foot that still cannot reach
   its landing lands a moment later, and swinging toes that cannot turn up
   clear of the ground are lifted. A plan the legs can follow is untouched;
6. places each segment into the drawing: an animal moving toward -x faces
   -x. When the way it goes reverses (or the first segment goes against the
   drawing's facing) it turns round over :data:`TURN_TIME` seconds or more about
   its body centre, the nose coming toward the viewer: the head leads and the
   neck, shoulders, back, hips and tail follow it a moment later each
   (:data:`_TURN_LAG`), so the body bends round; seen from the side each node
   is foreshortened by the cosine of its own turn angle, and the near and far
   legs, :data:`HALF_WIDTH` of the torso's depth either side of the midline,
   swing apart and stand side by side half-way, stepping on with the gait.
   :attr:`Pose.turn` keeps the side view the pose was projected from, so the
   drawing keeps the torso's and head's width end-on
   (:mod:`kiosk.animation.skinning`). Planted feet pivot in place.

Joint angles are held inside the limits throughout, and bone lengths are
those of the drawing because every pose comes from forward kinematics.

Pure: numpy/scipy only; no clocks.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from kiosk import motions
from kiosk.animation import controllers as _controllers  # noqa: F401  (registers them)
from kiosk.animation.body import DEFAULT_BODY, BodyPlan
from kiosk.animation.controllers.sit import plan_held
from kiosk.animation.ik import solve_ccd
from kiosk.animation.model import Animation, Pose, TurnView
from kiosk.animation.plan import (
    CONTROLLERS,
    DEFAULT_STANDING_HEIGHT_M,
    MotionPlan,
    SegmentContext,
    posed_angles,
)
from kiosk.animation.skeleton import (
    LEG_CHAINS,
    NODE_INDEX,
    NODE_NAMES,
    Skeleton,
    held_leg,
    two_link,
    wrap_angle,
)
from kiosk.doodle.model import Segment
from kiosk.errors import UnusableInput
from kiosk.sketch.model import JOINT_NAMES, LEG_NAMES, Character

__all__ = ["animate"]

_SPINE = [NODE_INDEX[n] for n in ("spine_1", "spine_2", "spine_3")]
_TAIL = [NODE_INDEX[n] for n in ("tail_1", "tail_2", "tail_3", "tail_4", "tail_end")]
_ROOT = NODE_INDEX["root"]
_JOINTS = len(JOINT_NAMES)

#: Shortest turn round, seconds (the issue asks for at least 0.25 s); a long animal takes
#: longer, up to 1 s, so that its head does not swing more than 0.3 H a frame at 60 fps.
TURN_TIME = 0.4
#: How long each node's turn lags the head's, as a fraction of the turn time (nodes in
#: :data:`NODE_NAMES` order): the neck, then the shoulders and forelegs, the back, the hips
#: and hind legs, the tail last.
_TURN_LAG = np.array(
    [
        0.15
        if n == "root" or n.startswith("rear_")
        else 0.12
        if n == "spine_1"
        else 0.09
        if n == "spine_2"
        else 0.06
        if n == "spine_3" or n.startswith("fore_")
        else 0.03
        if n == "neck"
        else 0.0
        if n.startswith("head")
        else 0.15 + 0.04 * (1 + ["tail_1", "tail_2", "tail_3", "tail_4", "tail_end"].index(n))
        for n in NODE_NAMES
    ]
)
#: The node whose turn is the pose's :attr:`Pose.yaw` (the middle of the back).
_BODY_YAW = NODE_INDEX["spine_2"]
#: Half the body's width, as a fraction of the drawn torso's depth.
HALF_WIDTH = 0.2
#: Seconds a sitting animal takes to get up at the start of the next segment.
GET_UP_TIME = 0.4
#: A doodle's ground touch nearer a trot's or gallop's start or end than this share of the
#: hip height is the touch the segment starts or ends on: the animal stands there already, or
#: comes down there to stand, so it takes no landing of its own. (The doodle's contacts bound
#: its pieces, give or take a few pixels of smoothing: otherwise a touch a pixel inside the
#: end asked for one more stride than the same touch a pixel outside.)
END_TOUCH = 0.1
#: Seconds each tail joint lags the one before it.
TAIL_LAG = 0.05
#: Radians a tail joint turns per standing height per second of body vertical speed.
TAIL_GAIN = 0.05


def animate(
    character: Character,
    segments: Sequence[Segment],
    fps: float = 60.0,
    speed: float = 1.0,
    metres_per_pixel: float | None = None,
    body: BodyPlan | None = None,
) -> Animation:
    """The animation of ``segments`` played by ``character`` at ``fps`` frames per second.

    ``body`` is the species' body plan (:mod:`kiosk.animation.body`; default
    a cat). ``metres_per_pixel`` is the animal's scale (gravity in a jump,
    stride timing); ``None`` takes the body plan's typical standing height
    over the drawn one.

    Frames are at ``k / fps`` seconds for ``k = 0 .. floor(duration * fps)``;
    ``duration`` is the sum of the segments' durations divided by ``speed``.
    An empty segment list gives one standing frame. Raises
    :class:`~kiosk.errors.UnusableInput` for a non-positive ``fps`` or
    ``speed`` or a segment type no controller plays.
    """
    if not (math.isfinite(fps) and fps > 0.0):
        raise UnusableInput(f"frames per second must be positive, got {fps}")
    if not (math.isfinite(speed) and speed > 0.0):
        raise UnusableInput(f"speed must be positive, got {speed}")
    for segment in segments:
        if segment.type not in CONTROLLERS:
            raise UnusableInput(f"no controller plays a {segment.type!r} segment")
    body = DEFAULT_BODY if body is None else body
    skeleton = Skeleton.from_character(character, limits=body.joint_limits)
    if metres_per_pixel is None:
        metres_per_pixel = body.standing_height_m / max(skeleton.standing_height, 1e-6)
    if not (math.isfinite(metres_per_pixel) and metres_per_pixel > 0.0):
        raise UnusableInput(f"metres per pixel must be positive, got {metres_per_pixel}")
    durations = np.array([max(0.0, float(s.duration)) / speed for s in segments])
    total = float(durations.sum())
    count = math.floor(total * fps + 1e-9) + 1
    times = np.arange(count) / fps
    starts = np.concatenate([[0.0], np.cumsum(durations)])

    # Which segment each frame plays (the last frame belongs to the last segment).
    owner = np.clip(np.searchsorted(starts, times, side="right") - 1, 0, max(len(segments) - 1, 0))
    plans: list[MotionPlan] = []
    placements: list[tuple[float, float]] = []  # (world x of the local origin, direction)
    body_x = float((character.joint("root")[0] + character.joint("spine_3")[0]) / 2.0)
    facing = character.direction
    for index, segment in enumerate(segments):
        frames = np.flatnonzero(owner == index)
        direction = facing
        delta = float(segment.x_end - segment.x_start)
        if motions.travels(segment.type):
            if abs(delta) > 1e-6:
                direction = 1.0 if delta > 0 else -1.0
            elif segment.direction in (1.0, -1.0):
                direction = float(segment.direction)
        if len(frames) == 0:
            continue
        context = _context(
            skeleton,
            segment,
            index,
            times[frames] - starts[index],
            float(durations[index]),
            direction,
            speed,
            index == len(segments) - 1,
            metres_per_pixel,
            body,
        )
        seated = bool(plans) and not plans[-1].end_standing
        if seated and segment.type == "stand":
            # The pen held still after a sit: the animal stays sitting.
            plan = plan_held(context)
        else:
            plan = CONTROLLERS[segment.type](context)
            if seated:
                _get_up(_seen_from(plans[-1], direction * facing), plan, context.times)
        plans.append(plan)
        placements.append((body_x, direction))
        body_x += direction * plan.end_body_x
        facing = direction
    if not plans:
        context = _context(
            skeleton,
            Segment("stand", 0.0, 0.0, body_x, body_x),
            -1,
            np.zeros(1),
            0.0,
            facing,
            1.0,
            True,
            metres_per_pixel,
            body,
        )
        plans.append(CONTROLLERS["stand"](context))
        placements.append((body_x, facing))
        owner = np.full(1, -1)

    plan = _concatenate(plans)
    frame_counts = [len(p.body) for p in plans]
    origin = np.repeat(np.array([p[0] for p in placements]), frame_counts)
    directions = np.repeat(np.array([p[1] for p in placements]), frame_counts)
    starts_at = np.cumsum([0, *frame_counts[:-1]]).tolist()
    fitted = np.repeat([p.end_standing for p in plans], frame_counts)
    nodes = _solve(skeleton, plan, fps, starts_at, fitted)
    # Long enough that no joint swings more than about 0.3 H a frame at 60 fps.
    rest_x = skeleton.rest[:, 0] - skeleton.rest[_ROOT, 0]
    turn_time = float(
        np.clip(
            1.5 * math.pi * np.abs(rest_x).max() / (0.3 * skeleton.standing_height * 60.0),
            TURN_TIME,
            1.0,
        )
    )
    head_yaw = _yaw(times, directions, np.array(frame_counts), character.direction, turn_time)
    # The head leads the turn and the body follows it, the hips and the tail last: each node
    # turns as the head did a moment before (only the past is looked at).
    node_yaw = np.stack(
        [np.interp(times - lag * turn_time, times, head_yaw) for lag in _TURN_LAG], axis=1
    )
    yaw = node_yaw[:, _BODY_YAW]
    depth = _depth(character)
    # The body centre travels the way the segment goes; the animal is seen turned about it:
    # foreshortened by cos(yaw), mirrored once it has turned past side-on, the near legs
    # swinging round one side of it and the far legs the other (the nose comes toward us).
    pivot = origin + directions * plan.body[:, 0]
    side = nodes.copy()
    side[..., 0] = pivot[:, None] + nodes[..., 0] - plan.body[:, 0][:, None]
    world = side.copy()
    world[..., 0] = (
        pivot[:, None]
        + np.cos(node_yaw) * (side[..., 0] - pivot[:, None])
        - np.sin(node_yaw) * depth
    )
    turning: np.ndarray = np.asarray(((node_yaw > 1e-6) & (node_yaw < math.pi - 1e-6)).any(axis=1))
    facing_now = np.where(np.abs(np.cos(yaw)) > 1e-9, np.sign(np.cos(yaw)), directions)

    poses = [
        Pose(
            t=float(times[f]),
            segment=int(owner[f]),
            joints=world[f, :_JOINTS],
            ends=world[f, _JOINTS:],
            contacts={leg: bool(plan.contacts[f, k]) for k, leg in enumerate(LEG_NAMES)},
            angles=plan.angles[f],
            direction=float(facing_now[f]),
            yaw=float(yaw[f]),
            turn=(TurnView(float(pivot[f]), side[f], node_yaw[f], depth) if turning[f] else None),
        )
        for f in range(len(times))
    ]
    return Animation(fps=fps, duration=total, ground_y=float(character.ground_y), frames=poses)


def _yaw(
    times: np.ndarray,
    directions: np.ndarray,
    counts: np.ndarray,
    facing: float,
    turn_time: float = 0.4,
) -> np.ndarray:
    """``(F,)`` radians the animal is turned about the vertical axis: 0 faces +x, pi faces -x.

    Each segment that goes the other way from the way the animal faces (the
    first one too, against the drawing's facing) starts with a turn round of
    ``turn_time`` seconds, eased in and out. Only the past is looked at,
    so a frame does not change when segments are added after it.
    """
    yaw = np.zeros(len(times))
    current = 0.0 if facing >= 0 else math.pi
    starts = np.concatenate([[0], np.cumsum(counts)])
    turn_from, turn_to, turn_start = current, current, -math.inf
    for index in range(len(counts)):
        first, last = int(starts[index]), int(starts[index + 1])
        if last <= first:
            continue
        target = 0.0 if directions[first] >= 0 else math.pi
        if target != turn_to:
            # Turn from wherever the animal is now (maybe half-way through a turn).
            progress = (times[first] - turn_start) / turn_time
            turn_from = turn_from + (turn_to - turn_from) * float(_ease01(progress))
            turn_to, turn_start = target, float(times[first])
        progress = (times[first:last] - turn_start) / turn_time
        yaw[first:last] = turn_from + (turn_to - turn_from) * _ease01(progress)
    return yaw


def _depth(character: Character) -> np.ndarray:
    """``(32,)`` each node's distance toward the near side from the body's midline: the near
    legs :data:`HALF_WIDTH` of the torso's depth out, the far legs as far the other way."""
    torso = np.asarray(character.strokes[character.parts["torso"]].points, dtype=np.float64)
    half = HALF_WIDTH * float(np.ptp(torso[:, 1])) if len(torso) else 0.0
    return np.array([half if "_near_" in n else -half if "_far_" in n else 0.0 for n in NODE_NAMES])


def _ease01(s: np.ndarray | float) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def _context(
    skeleton: Skeleton,
    segment: Segment,
    index: int,
    times: np.ndarray,
    duration: float,
    direction: float,
    speed: float,
    is_last: bool,
    metres_per_pixel: float = DEFAULT_STANDING_HEIGHT_M / 100.0,
    body: BodyPlan = DEFAULT_BODY,
) -> SegmentContext:
    """The segment seen from its local frame: x from where it starts, toward its direction."""
    moving = motions.travels(segment.type)
    distance = abs(float(segment.x_end - segment.x_start)) if moving else 0.0
    footholds = direction * (np.asarray(segment.footholds, dtype=np.float64) - segment.x_start)
    # The touches a segment starts and ends on (its pieces are bounded by the doodle's ground
    # contacts, give or take a few pixels of smoothing) take no landing of their own.
    margin = END_TOUCH * max(skeleton.hip_height, 0.0)
    inside = (footholds > margin) & (footholds < distance - margin)
    footholds = footholds[inside] if moving else footholds[:0]
    apex = None
    if segment.apex_x is not None:
        apex = direction * (float(segment.apex_x) - float(segment.x_start))
    path = np.asarray(segment.path, dtype=np.float64).reshape(-1, 2).copy()
    path[:, 0] = direction * (path[:, 0] - segment.x_start)
    path_times = (np.asarray(segment.path_times, dtype=np.float64) - segment.t_start) / speed
    return SegmentContext(
        skeleton=skeleton,
        segment=segment,
        index=index,
        times=times,
        duration=duration,
        distance=distance,
        footholds=footholds,
        apex=apex,
        path=path,
        path_times=path_times,
        is_last=is_last,
        metres_per_pixel=metres_per_pixel,
        body=body,
    )


def _seen_from(plan: MotionPlan, way: float) -> MotionPlan:
    """``plan`` (a sit) as the next segment's local frame sees its last pose: the same for
    ``way`` 1, and for -1 (the next segment goes the other way, its frame mirrored about the
    same origin) with the body centre on the other side of the origin, the feet where they
    stand from it. A sit that ends off its origin would otherwise jump twice that far as
    the animal sets off the other way (35 px for a cat sitting back 18 px)."""
    if way > 0.0:
        return plan
    shift = -2.0 * float(plan.body[-1, 0])
    body, goals = plan.body.copy(), plan.goals.copy()
    body[-1, 0] += shift
    goals[-1, :, 0] += shift
    return replace(plan, body=body, goals=goals)


def _get_up(previous: MotionPlan, plan: MotionPlan, times: np.ndarray) -> None:
    """Blend the start of ``plan`` from the last pose of ``previous`` (a sit) over
    :data:`GET_UP_TIME`: the body rises, the hind feet step back to where ``plan`` has them.

    Both plans are canonical and relative to the same body centre, so this holds
    whichever way the next segment goes (a turn round plays over it).
    """
    last = -1
    weight = 1.0 - _ease01(times / GET_UP_TIME)
    rows = np.flatnonzero(weight > 0.0)
    if len(rows) == 0:
        return
    w = weight[rows]
    plan.body[rows] = w[:, None] * previous.body[last] + (1.0 - w[:, None]) * plan.body[rows]
    for name in ("pitch", "spine_bend"):
        values = getattr(plan, name)
        values[rows] = w * getattr(previous, name)[last] + (1.0 - w) * values[rows]
    plan.angles[rows] = w[:, None] * previous.angles[last] + (1.0 - w[:, None]) * plan.angles[rows]
    plan.toes_flex[rows] = (
        w[:, None] * previous.toes_flex[last] + (1.0 - w[:, None]) * plan.toes_flex[rows]
    )
    old_heel, old_weight = _heels(previous)
    heel, heel_weight = _heels(plan)
    heel, heel_weight = heel.copy(), heel_weight.copy()
    named = np.isfinite(old_heel[last])
    heel[np.ix_(rows, np.flatnonzero(named))] = old_heel[last][named]
    heel_weight[rows] = np.where(
        named, np.maximum(w[:, None] * old_weight[last], heel_weight[rows]), heel_weight[rows]
    )
    plan.heel, plan.heel_weight = heel, heel_weight
    for k in range(len(LEG_NAMES)):
        start = previous.goals[last, k]
        # Only a foot that stands somewhere else when the next motion starts (a hind foot
        # the sit drew under the body) steps there, lifted a little. One that already stands
        # where the next motion has it keeps that motion's own steps: were it lifted for the
        # whole get-up too, a gallop after a sit would get up with all four feet in the air.
        if np.hypot(*(plan.goals[rows[0], k] - start)) <= 0.25:
            continue
        length = float(np.hypot(*(plan.goals[rows[-1], k] - start)))
        plan.goals[rows, k] = w[:, None] * start + (1.0 - w[:, None]) * plan.goals[rows, k]
        plan.goals[rows, k, 1] -= 0.15 * length * np.sin(np.pi * (1.0 - w))
        plan.contacts[rows, k] = False


def _heels(plan: MotionPlan) -> tuple[np.ndarray, np.ndarray]:
    """The plan's ``(F, 4)`` heel angles and weights (zero weight where it names none)."""
    shape = plan.contacts.shape
    heel = plan.heel if plan.heel is not None else np.full(shape, np.nan)
    weight = plan.heel_weight if plan.heel_weight is not None else np.zeros(shape)
    return heel, weight


def _concatenate(plans: list[MotionPlan]) -> MotionPlan:
    first = plans[0]
    if len(plans) == 1:
        return first
    heels = [_heels(p) for p in plans]
    return MotionPlan(
        body=np.concatenate([p.body for p in plans]),
        pitch=np.concatenate([p.pitch for p in plans]),
        spine_bend=np.concatenate([p.spine_bend for p in plans]),
        angles=np.concatenate([p.angles for p in plans]),
        goals=np.concatenate([p.goals for p in plans]),
        solve=np.concatenate([p.solve for p in plans]),
        contacts=np.concatenate([p.contacts for p in plans]),
        toes_flex=np.concatenate([p.toes_flex for p in plans]),
        end_body_x=plans[-1].end_body_x,
        end_standing=plans[-1].end_standing,
        locked=np.concatenate(
            [
                p.locked if p.locked is not None else np.zeros_like(p.contacts, dtype=bool)
                for p in plans
            ]
        ),
        heel=np.concatenate([h[0] for h in heels]),
        heel_weight=np.concatenate([h[1] for h in heels]),
    )


def _solve(
    skeleton: Skeleton,
    plan: MotionPlan,
    fps: float,
    starts: Sequence[int] = (0,),
    fitted: np.ndarray | None = None,
) -> np.ndarray:
    """``(F, 32, 2)`` node positions in the local frames; ``plan.angles`` is updated in place.

    ``starts`` are the first frames of the segments. Where a leg cannot fold as far as the
    plan asks (a foot planted under a shoulder the body has lowered for the other leg's
    reach, a forefoot taking a small animal's deep landing), inverse kinematics leaves its
    foot below the goal and its joints below the ground; the girdle it hangs from is then
    lifted just enough, by raising and pitching the body (:func:`_fit_girdles`), and the
    legs solved again; a swinging foot whose toes would scrape through the ground is lifted
    clear. All this in the frames ``fitted`` ``(F,) bool`` allows (default all; a sit sets
    its own haunches on the ground). A plan every leg can follow is left exactly as it
    was."""
    body, pitch = plan.body[:, 1].copy(), plan.pitch.copy()
    keys, feet_y = plan.angles, plan.goals[..., 1].copy()
    lift = np.zeros((len(keys), len(_GIRDLES)))
    feet_lift = np.zeros((len(keys), len(LEG_NAMES)))
    width = max(1, round(GIRDLE_EASE * fps))
    rose = np.zeros(lift.shape, dtype=bool)  # where a girdle has risen for a sunk leg
    previous: tuple[np.ndarray, np.ndarray] | None = None
    for attempt in range(GIRDLE_ROUNDS + 1):
        plan.angles = keys
        nodes, angles = _solve_once(skeleton, plan, fps, previous)
        need, feet = _misfit(skeleton, plan, nodes)
        if fitted is not None:
            need[~fitted] = 0.0
            feet[~fitted] = 0.0
        if attempt == GIRDLE_ROUNDS or not (need.any() or feet.any()):
            break
        up = _eased(np.maximum(need, 0.0), starts, width) * GIRDLE_GAIN
        # A girdle sinks for a short leg only where it has never risen for a sunk one (it
        # would sink that leg again, round after round): there the short foot lands late.
        rose |= up > 0.0
        down = _eased(np.maximum(-need, 0.0) * ~rose, starts, width) * ~rose
        step = up - down
        lift += step
        _fit_girdles(plan, nodes, lift, body, pitch)
        # A swinging foot lifts clear, easing in and out within its swing.
        raised = _eased(feet, starts, width) * ~plan.contacts
        feet_lift += raised
        plan.goals[..., 1] = feet_y - feet_lift
        # Only the frames this round moved are solved again.
        previous = ((step != 0.0).any(axis=1) | (raised != 0.0).any(axis=1), angles)
    plan.angles = angles
    _land_where_reached(plan, nodes, starts, fitted)
    return nodes


def _land_where_reached(
    plan: MotionPlan, nodes: np.ndarray, starts: Sequence[int], fitted: np.ndarray | None
) -> None:
    """A foot planned down that its leg, stretched as far as it goes, still holds above or
    short of its goal at the start or the end of its stance has not landed yet, or has
    lifted already: its contact starts when the foot gets there and ends when it leaves (a
    horse's forefoot reaching for a landing far ahead of its shoulder while the other is
    still planted behind; a short-legged galloper's forefoot skimming in at the ground's
    height a frame behind its landing, which it reached a frame later: planted, it slid 8
    px). A foot below its goal is sunk, and its girdle lifts instead."""
    # Stances are taken segment by segment (a frame never depends on a later segment).
    cut = np.zeros(len(nodes) + 1, dtype=bool)
    cut[list(starts)] = True
    for k, leg in enumerate(LEG_NAMES):
        toe = nodes[:, NODE_INDEX[LEG_CHAINS[leg][2]]]
        goal = plan.goals[:, k]
        missed = np.hypot(*(goal - toe).T) > GIRDLE_SLACK
        above = missed & (toe[:, 1] < goal[:, 1])
        short = missed & (toe[:, 1] < goal[:, 1] + GIRDLE_SLACK)
        if fitted is not None:
            above &= fitted
            short &= fitted
        down = plan.contacts[:, k]
        if not (short & down).any():
            continue
        edges = np.flatnonzero(np.diff(np.r_[False, down, False].astype(np.int8)) | cut)
        edges = np.unique(np.r_[edges, len(down)])
        for start, end in itertools.pairwise(edges):
            if not down[start]:
                continue
            # A foot on the ground that never quite reaches its goal (a leg at its limits
            # comes within about a pixel) still stands there; one held above it has not landed.
            away = above if short[start:end].all() else short
            first, last = start, end
            while first < last and away[first]:
                first += 1
            while last > first and away[last - 1]:
                last -= 1
            plan.contacts[start:first, k] = False
            plan.contacts[last:end, k] = False


#: Pixels a planted foot may be below its goal, or a leg joint below the ground line, before
#: the girdle it hangs from is lifted (:func:`_solve`).
GIRDLE_SLACK = 0.5
#: Share of its length at which a leg that misses its goal counts as stretched short of it.
STRETCHED = 0.9
#: Rounds of lifting the girdles and solving the legs again.
GIRDLE_ROUNDS = 6
#: How much more than the sinking it found each round lifts a girdle: a leg that cannot
#: fold comes up by less than its girdle does, as the other joints give.
GIRDLE_GAIN = 2.0
#: Seconds over which a girdle rises into such a lift and settles out of it.
GIRDLE_EASE = 0.06
_GIRDLES = (("fore_near", "fore_far"), ("rear_near", "rear_far"))
_LEG_JOINTS = np.array([NODE_INDEX[n] for _, chain, _, _ in LEG_CHAINS.values() for n in chain])


def _solve_once(
    skeleton: Skeleton,
    plan: MotionPlan,
    fps: float,
    previous: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One solve of the plan as it stands: ``(F, 32, 2)`` nodes and ``(F, 32)`` angles.

    ``previous`` (``(F,) bool`` frames that changed, ``(F, 32)`` angles solved before)
    keeps the legs solved before in the frames that did not change."""
    angles, roots = posed_angles(skeleton, plan)
    # Tail follow-through from the body's vertical speed, each joint a little later.
    # Only the past is looked at (backward differences, a trailing mean), so a frame
    # does not change when more segments are added after it (streaming).
    times = np.arange(len(angles)) / fps
    if len(times) > 1:
        speed = np.r_[0.0, np.diff(roots[:, 1])] * fps / max(skeleton.standing_height, 1e-6)
        kernel = np.ones(5) / 5.0
        speed = np.convolve(np.pad(speed, (4, 0), mode="edge"), kernel, mode="valid")
        for i, node in enumerate(_TAIL):
            angles[:, node] += np.clip(
                TAIL_GAIN * np.interp(times - TAIL_LAG * (i + 1), times, speed), -0.3, 0.3
            )
        angles[:] = skeleton.clip_angles(angles)

    # Body first: the legs' bases do not depend on the legs.
    nodes = skeleton.forward(roots, angles)
    absolute = skeleton.absolute_angles(angles)
    if previous is None:
        _solve_legs(skeleton, plan, angles, nodes, absolute)
    else:
        changed, solved = previous
        wanted = plan.solve
        plan.solve = wanted & changed[:, None]
        _solve_legs(skeleton, plan, angles, nodes, absolute)
        plan.solve = wanted
        angles[np.ix_(~changed, _LEG_JOINTS)] = solved[np.ix_(~changed, _LEG_JOINTS)]
    _place_toes(skeleton, plan, angles)
    nodes = skeleton.forward(roots, angles)
    _keep_toes_above_ground(skeleton, angles, nodes)
    _keep_tail_above_ground(skeleton, roots, angles)
    return skeleton.forward(roots, angles), angles


def _misfit(
    skeleton: Skeleton, plan: MotionPlan, nodes: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """How the solved legs fail the plan: ``(F, 2)`` how far (pixels) each girdle, fore then
    rear, should rise (positive) or sink (negative), and ``(F, 4)`` how far each swinging
    foot should be lifted.

    A girdle rises where a leg is sunk: a planted toe below its goal, or an elbow or knee,
    wrist or hock, or toe joint below the ground line (or the toes of a planted foot or of
    one stretched short of its goal). Otherwise it sinks where a planted leg, stretched as
    far as its joints let it, still falls short of its goal: by as much as brings the goal
    within that stretch. Sunk wins over short:
    nothing goes through the ground. A swinging foot whose toes' tip is below the ground
    line, the toes unable to turn up onto it within their limits, is lifted clear, or its
    girdle is where the leg is stretched short of its goal."""
    frames = len(nodes)
    sunk = np.zeros((frames, len(_GIRDLES)))
    short = np.zeros_like(sunk)
    feet = np.zeros((frames, len(LEG_NAMES)))
    ground = skeleton.ground_y
    for g, legs in enumerate(_GIRDLES):
        for leg in legs:
            k = LEG_NAMES.index(leg)
            base_name, chain, toe, toes_end = LEG_CHAINS[leg]
            planted = plan.contacts[:, k]
            base = nodes[:, NODE_INDEX[base_name]]
            foot = nodes[:, NODE_INDEX[toe]]
            goal = plan.goals[:, k]
            below = np.where(planted, foot[:, 1] - goal[:, 1], 0.0)
            joints = nodes[:, [NODE_INDEX[n] for n in chain], 1].max(axis=1) - ground
            tip = nodes[:, NODE_INDEX[toes_end], 1] - ground
            # A swinging foot that follows its goal is lifted; one stretched short of it
            # lifts with its girdle.
            following = ~planted & (np.hypot(*(goal - foot).T) <= GIRDLE_SLACK)
            joints = np.where(following, joints, np.maximum(joints, tip))
            feet[:, k] = np.where(following, np.maximum(tip, 0.0), 0.0)
            sunk[:, g] = np.maximum(sunk[:, g], np.maximum(below, joints))
            stretch = np.hypot(*(foot - base).T)
            missed = (
                planted
                & (np.hypot(*(goal - foot).T) > GIRDLE_SLACK)
                & (below <= 0.0)
                & (stretch >= STRETCHED * skeleton.leg_length(leg))
            )
            across = np.abs(goal[:, 0] - base[:, 0])
            drop = (goal[:, 1] - base[:, 1]) - np.sqrt(np.maximum(stretch**2 - across**2, 0.0))
            short[:, g] = np.maximum(short[:, g], np.where(missed, np.maximum(drop, 0.0), 0.0))
    girdles = np.where(sunk > GIRDLE_SLACK, sunk, np.where(short > GIRDLE_SLACK, -short, 0.0))
    return girdles, np.where(feet > GIRDLE_SLACK, feet, 0.0)


def _eased(need: np.ndarray, starts: Sequence[int], width: int) -> np.ndarray:
    """``need`` ``(F, n)`` spread to the ``width`` frames either side within each segment,
    fading linearly: at least ``need`` everywhere, and no step from one frame to the next
    (frames of one segment never depend on the next one's, for streaming)."""
    out = need.copy()
    bounds = [*starts[1:], len(need)]
    for start, end in zip(starts, bounds, strict=True):
        part = need[start:end]
        for lag in range(1, min(width, len(part) - 1) + 1):
            fade = 1.0 - lag / (width + 1)
            out[start + lag : end] = np.maximum(out[start + lag : end], part[:-lag] * fade)
            out[start : end - lag] = np.maximum(out[start : end - lag], part[lag:] * fade)
    return out


def _fit_girdles(
    plan: MotionPlan,
    nodes: np.ndarray,
    lift: np.ndarray,
    body: np.ndarray,
    pitch: np.ndarray,
) -> None:
    """Raise the shoulders by ``lift[:, 0]`` and the hips by ``lift[:, 1]`` (pixels, ``(F,)``
    each) from the planned body height ``body`` and ``pitch``: the body centre rises and
    the body pitches about it (a girdle ``x`` ahead of the centre moves ``x`` times the
    turn)."""
    centre = plan.body[:, 0]
    fore = nodes[:, NODE_INDEX[LEG_CHAINS["fore_near"][0]], 0] - centre
    rear = nodes[:, NODE_INDEX[LEG_CHAINS["rear_near"][0]], 0] - centre
    span = np.where(np.abs(fore - rear) > 1e-6, fore - rear, 1e-6)
    turn = (lift[:, 1] - lift[:, 0]) / span
    plan.pitch = pitch + turn
    plan.body[:, 1] = body - lift[:, 0] - turn * fore


def _solve_legs(
    skeleton: Skeleton,
    plan: MotionPlan,
    angles: np.ndarray,
    nodes: np.ndarray,
    absolute: np.ndarray,
) -> np.ndarray:
    """Solve every leg of every frame toward its goal; returns the ``(F, 4)`` remaining error.

    Each chain starts from a seed that puts the foot on the goal when no limit
    is in the way (the two long links by the law of cosines, the heel link
    tilted with the leg as in the rest pose); CCD then works off whatever the
    joint limits left over, for all frames and legs in one batch.
    """
    legs = list(LEG_CHAINS.items())
    frames = len(angles)
    errors = np.zeros((frames, len(legs)))
    for k, (leg_name, (base_name, chain, _, _)) in enumerate(legs):
        rows = np.flatnonzero(plan.solve[:, k])
        if len(rows) == 0:
            continue
        base_i = NODE_INDEX[base_name]
        chain_i = np.array([NODE_INDEX[n] for n in chain])
        upper_len, lower_len, heel_len = (float(skeleton.lengths[i]) for i in chain_i)
        base = nodes[rows, base_i]
        base_angle = absolute[rows, base_i]
        goal = plan.goals[rows, k]
        # The cat's elbow points back and its knee forward, whatever the drawing's bend.
        side = 1.0 if base_name.startswith("fore") else -1.0
        heel = skeleton.heel_seed(leg_name, base, goal, plan.toes_flex[rows, k])
        # Where the plan asks for a heel angle (a seated hock flat on the ground), blend to it.
        wanted, weight = (h[rows, k] for h in _heels(plan))
        named = np.isfinite(wanted) & (weight > 0.0)
        heel = np.where(named, heel + np.nan_to_num(wrap_angle(wanted - heel)) * weight, heel)
        wrist = goal - heel_len * np.c_[np.cos(heel), np.sin(heel)]
        first, knee_at = two_link(base, wrist, upper_len, lower_len, side)
        second = np.arctan2(wrist[:, 1] - knee_at[:, 1], wrist[:, 0] - knee_at[:, 0])
        seed = np.c_[
            wrap_angle(first - base_angle), wrap_angle(second - first), wrap_angle(heel - second)
        ]
        lower = np.tile(skeleton.lower[chain_i], (len(rows), 1))
        upper = np.tile(skeleton.upper[chain_i], (len(rows), 1))
        if plan.locked is not None and plan.locked[rows, k].any():
            # A locked carpus: the cannon stays in line with the forearm as drawn, and the
            # leg is a two-link chain from the shoulder to the toe.
            lock = plan.locked[rows, k]
            straight = skeleton.rest_angles[chain_i[2]]
            lower[lock, 2] = straight - 0.02
            upper[lock, 2] = straight + 0.02
            seed[lock] = _locked_seed(
                base[lock],
                base_angle[lock],
                goal[lock],
                upper_len,
                lower_len,
                heel_len,
                straight,
                side,
            )
        # Limits are ranges about the rest angle: bring each seed angle to its nearest turn.
        middle = (lower + upper) / 2.0
        seed = middle + wrap_angle(seed - middle)
        seed = np.clip(seed, lower, upper)
        solved, error = solve_ccd(
            base,
            base_angle,
            seed,
            np.array([upper_len, lower_len, heel_len]),
            goal,
            lower,
            upper,
            iterations=30,
            tolerance=0.05,
        )
        angles[np.ix_(rows, chain_i)] = solved
        errors[rows, k] = error
    return errors


def _locked_seed(
    base: np.ndarray,
    base_angle: np.ndarray,
    goal: np.ndarray,
    upper_len: float,
    lower_len: float,
    heel_len: float,
    straight: float,
    side: float,
) -> np.ndarray:
    """``(M, 3)`` leg angles reaching ``goal`` with the third joint held at ``straight``
    (forearm and cannon one rigid link: :func:`~kiosk.animation.skeleton.held_leg`)."""
    first, forearm = held_leg(base, goal, (upper_len, lower_len, heel_len), straight, side)
    return np.c_[
        wrap_angle(first - base_angle),
        wrap_angle(forearm - first),
        np.full(len(goal), straight),
    ]


def _place_toes(skeleton: Skeleton, plan: MotionPlan, angles: np.ndarray) -> None:
    """Planted toes lie at their rest angle to the ground; lifted ones fold by ``toes_flex``."""
    absolute = skeleton.absolute_angles(angles)
    for k, (_, chain, toe, toes_end) in enumerate(LEG_CHAINS.values()):
        end = NODE_INDEX[toes_end]
        parent = NODE_INDEX[toe]
        target = skeleton.rest_absolute[end] + plan.toes_flex[:, k]
        angles[:, end] = np.clip(
            target - absolute[:, parent], skeleton.lower[end], skeleton.upper[end]
        )
        del chain


def _onto_ground(current: np.ndarray, room: np.ndarray) -> np.ndarray:
    """Turns (radians) that bring links at absolute angles ``current``, whose far ends dip
    below the ground line, up onto it: ``room`` is the height of each link's base above the
    ground over the link's length. A link pointing forward turns up forward, one pointing
    back turns up backward, each no further than it must."""
    forward = np.cos(current) >= 0.0
    highest = np.arcsin(np.clip(room, -1.0, 1.0))
    behind = np.where(current > 0.0, np.maximum(current, np.pi - highest), current)
    return wrap_angle(np.where(forward, np.minimum(current, highest), behind) - current)


def _keep_toes_above_ground(skeleton: Skeleton, angles: np.ndarray, nodes: np.ndarray) -> None:
    """Turn any toes link whose end dips below the ground line up onto it."""
    ground = skeleton.ground_y
    absolute = skeleton.absolute_angles(angles)
    for _, _, toe, toes_end in LEG_CHAINS.values():
        end = NODE_INDEX[toes_end]
        length = skeleton.lengths[end]
        if length <= 0.0:
            continue
        low = nodes[:, end, 1] > ground
        if not low.any():
            continue
        room = (ground - nodes[low, NODE_INDEX[toe], 1]) / length
        angles[low, end] += _onto_ground(wrap_angle(absolute[low, end]), room)
    angles[:] = skeleton.clip_angles(angles)


def _keep_tail_above_ground(skeleton: Skeleton, roots: np.ndarray, angles: np.ndarray) -> None:
    """Turn the tail up, joint by joint from its base, wherever a tail bone's end would dip
    below the ground line, so that it lies along it: a body crouched low and pitched
    nose-up (a flicked gallop's landing) drags its tail on the ground, not through it.
    Each joint turns only as far as its limits allow (the bones beyond it turn with it)."""
    ground = skeleton.ground_y
    nodes = skeleton.forward(roots, angles)
    for node in _TAIL:
        low = nodes[:, node, 1] > ground
        length = skeleton.lengths[node]
        if length <= 0.0 or not low.any():
            continue
        room = (ground - nodes[low, skeleton.parents[node], 1]) / length
        absolute = skeleton.absolute_angles(angles[low])[:, node]
        turned = angles[low, node] + _onto_ground(wrap_angle(absolute), room)
        angles[low, node] = np.clip(turned, skeleton.lower[node], skeleton.upper[node])
        nodes[low] = skeleton.forward(roots[low], angles[low])
