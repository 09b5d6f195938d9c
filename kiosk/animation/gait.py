"""The locomotion planner shared by walk, trot and gallop: footfalls, footholds, body path.

A :class:`Gait` names when each foot lands within a cycle (its footfall
phase), how long it stays down (the duty factor) and how the body moves.
:func:`plan_gait` lays ``cycles`` whole gait cycles over a segment: every foot
lifts once per cycle, swings along an arc and lands where the body will be
over it half-way through its next stance; the first stance starts from the
standing pose and the last one ends in it, so segments chain. The body
centre speeds up and slows down over the first and last cycle. Footholds the
doodle asks for (trot, gallop) bend the body's progress so that the named
foot lands on them. The body is lowered wherever a stance or swing foot
would otherwise be out of the leg's reach, so inverse kinematics always has
a solution and planted feet never slide.

Pure: numpy/scipy only.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from kiosk.animation.plan import MotionPlan, SegmentContext, ease, posed_angles, smoothstep
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX
from kiosk.sketch.model import LEG_NAMES

__all__ = ["Gait", "plan_gait", "stride_limits"]

#: Fraction of a leg's full length a foot may be from its shoulder or hip.
REACH = 0.95


@dataclass(frozen=True)
class Gait:
    """One gait. Phases are fractions of a cycle; lengths are fractions of a leg or of H."""

    footfall: dict[str, float]  # phase at which each foot lands
    duty: float  # fraction of the cycle each foot is on the ground
    lift: float  # swing height, in leg lengths
    bob: float  # body dip at each footfall pair, in H
    bobs_per_cycle: int
    hop: float = 0.0  # body rise in the suspension, in H
    pitch_swing: float = 0.0  # radians
    spine_swing: float = 0.0  # radians per spine joint
    head_nod: float = 0.03  # radians
    tail_sway: float = 0.08  # radians per tail joint
    toes_flex: float = 0.9  # radians the toes fold while the foot swings
    min_period: float = 0.3  # seconds: a cycle is never faster than this
    preferred_stride: float = 1.0  # leg lengths per cycle
    lead: str = "fore_near"  # the foot a doodle's foothold is for
    touches_per_cycle: int = 1  # 2: the footholds alternate between the two fore feet


def stride_limits(context: SegmentContext, gait: Gait) -> tuple[float, float]:
    """(preferred, longest) stride per cycle in pixels for this character and gait."""
    legs = min(context.skeleton.leg_length(leg) for leg in LEG_NAMES)
    longest = 2.0 * 0.5 * legs / max(gait.duty, 0.2)
    return gait.preferred_stride * legs, max(longest, gait.preferred_stride * legs)


def count_arcs(context: SegmentContext) -> int:
    """How many up-and-down arcs the segment's doodle path makes (0 when it has no path)."""
    path = context.path
    if len(path) < 5:
        return 0
    height = -path[:, 1]
    prominence = 0.05 * context.skeleton.standing_height
    from scipy.signal import find_peaks

    peaks, _ = find_peaks(height, prominence=prominence)
    return len(peaks)


#: Largest horizontal distance of a foot goal from its shoulder or hip, in leg lengths,
#: before the planner takes more, shorter steps.
COMFORTABLE_REACH = 0.5


def plan_gait(context: SegmentContext, gait: Gait, cycles: int) -> MotionPlan:
    """The plan of ``cycles`` cycles of ``gait`` over the segment (see the module docstring).

    When a foot would have to reach further than :data:`COMFORTABLE_REACH`
    from its shoulder or hip, the segment is replanned with more, shorter
    cycles (a short segment with a long way to go gets quick steps).
    """
    cycles = max(1, int(cycles))
    most = max(cycles, math.ceil(context.duration / 0.15))
    plan = _plan_cycles(context, gait, cycles)
    best, best_reach = plan, _worst_reach(context, plan)
    while best_reach > COMFORTABLE_REACH and cycles < most:
        cycles += 1
        plan = _plan_cycles(context, gait, cycles)
        reach = _worst_reach(context, plan)
        if reach < best_reach:
            best, best_reach = plan, reach
    return best


def _worst_reach(context: SegmentContext, plan: MotionPlan) -> float:
    worst = 0.0
    for k, leg in enumerate(LEG_NAMES):
        base_x = plan.body[:, 0] + context.base_offset(leg)[0]
        reach = np.abs(plan.goals[:, k, 0] - base_x) / context.skeleton.leg_length(leg)
        worst = max(worst, float(reach.max(initial=0.0)))
    return worst


def _plan_cycles(context: SegmentContext, gait: Gait, cycles: int) -> MotionPlan:
    plan = MotionPlan.standing(context)
    skeleton = context.skeleton
    times = context.times
    duration = max(context.duration, 1e-6)
    distance = context.distance
    cycles = max(1, int(cycles))
    legs = len(LEG_NAMES)

    # Lift-off phases, shifted so that the first foot lifts at phase 0.
    liftoff = np.array([(gait.footfall[leg] - (1.0 - gait.duty)) % 1.0 for leg in LEG_NAMES])
    liftoff -= liftoff.min()
    swing = 1.0 - gait.duty
    pad = 0.06
    period = duration / (cycles - 1 + float(liftoff.max()) + swing + 2.0 * pad)
    start_time = pad * period
    starts = start_time + (np.arange(cycles)[None, :] + liftoff[:, None]) * period  # (4, n)
    ends = starts + swing * period

    grid = np.linspace(0.0, duration, 257)
    offsets = np.array([context.foot_offset(leg) for leg in LEG_NAMES])
    stance_mid = np.empty((legs, cycles))
    stance_mid[:, :-1] = (ends[:, :-1] + starts[:, 1:]) / 2.0
    stance_mid[:, -1] = duration
    anchored: dict[tuple[int, int], float] = {}

    # The body centre rides over the centroid of its feet: start from an eased
    # progress, place the footholds under it, move the body to their smoothed
    # centroid and place them again. Footholds a doodle names stay where it says.
    body_grid = distance * ease(grid, duration, min(period, duration / 3.0))
    drawn = _drawn_progress(context, grid)
    if drawn is not None:
        # Half the pace of the pen: where the visitor slowed down, so does the animal.
        body_grid = 0.5 * body_grid + 0.5 * drawn
    footholds = np.empty((legs, cycles + 1))
    for round_ in range(4):
        if round_ == 1:
            anchored = _anchors(context, gait, ends, footholds - offsets[:, None])
        footholds[:, 0] = offsets
        footholds[:, 1:] = np.interp(stance_mid, grid, body_grid) + offsets[:, None]
        footholds[:, -1] = distance + offsets
        for (k, j), x in anchored.items():
            footholds[k, j + 1] = x
        feet = np.stack(
            [_foot_x(grid, starts[k], ends[k], footholds[k]) - offsets[k] for k in range(legs)]
        )
        body_grid = _smooth(feet.mean(axis=0), grid, period)
        # Smoothing pulls the ends in: put them back where the feet stand at rest.
        weight = grid / duration
        body_grid = body_grid - body_grid[0] * (1.0 - weight)
        body_grid = body_grid + (distance - body_grid[-1]) * weight
        body_grid = np.clip(np.maximum.accumulate(body_grid), 0.0, distance)

    def body_x_of(t: np.ndarray) -> np.ndarray:
        return np.interp(np.asarray(t, dtype=np.float64), grid, body_grid)

    progress = body_x_of(times)

    toe_y = np.array([context.toe_y(leg) for leg in LEG_NAMES])
    leg_lengths = np.array([skeleton.leg_length(leg) for leg in LEG_NAMES])
    lift = gait.lift * leg_lengths
    swing_phase = np.zeros((len(times), legs))
    for k in range(legs):
        last = np.searchsorted(starts[k], times, side="right") - 1
        started = last >= 0
        safe = np.maximum(last, 0)
        in_swing = started & (times < ends[k, safe])
        s = np.where(in_swing, (times - starts[k, safe]) / (swing * period), 0.0)
        before = footholds[k, safe]
        after = footholds[k, safe + 1]
        planted = np.where(started, after, footholds[k, 0])
        plan.goals[:, k, 0] = np.where(in_swing, before + (after - before) * smoothstep(s), planted)
        plan.goals[:, k, 1] = toe_y[k] - np.where(in_swing, lift[k] * np.sin(np.pi * s), 0.0)
        plan.contacts[:, k] = ~in_swing
        plan.toes_flex[:, k] = np.where(in_swing, gait.toes_flex * np.sin(np.pi * s), 0.0)
        swing_phase[:, k] = s

    # The body: dips and hops, pitch and spine waves, all faded in and out with the gait.
    phase = (times - start_time) / period
    fade = smoothstep(times / (0.5 * period)) * smoothstep((duration - times) / (0.5 * period))
    height = skeleton.standing_height
    dip = gait.bob * height * 0.5 * (1.0 - np.cos(2.0 * np.pi * gait.bobs_per_cycle * phase))
    rise = np.zeros_like(times)
    if gait.hop > 0.0:
        quiet = _suspension_phase(gait)
        rise = gait.hop * height * np.maximum(0.0, np.cos(2.0 * np.pi * (phase - quiet))) ** 3
    plan.pitch[:] = gait.pitch_swing * np.sin(2.0 * np.pi * phase) * fade
    plan.spine_bend[:] = gait.spine_swing * np.sin(2.0 * np.pi * (phase + 0.25)) * fade
    crouch = _crouch_needed(context, plan, gait, grid, body_x_of, period)
    body_y = skeleton.body_centre[1] + (crouch + dip - rise) * fade
    plan.body[:, 0] = progress
    plan.body[:, 1] = body_y
    _lower_to_reach(context, plan)

    plan.add_angle("neck", gait.head_nod * np.sin(2.0 * np.pi * gait.bobs_per_cycle * phase) * fade)
    plan.add_angle("head", -plan.pitch * 0.6)
    for i, node in enumerate(("tail_2", "tail_3", "tail_4", "tail_end")):
        plan.add_angle(node, gait.tail_sway * np.sin(2.0 * np.pi * phase - 0.6 * i) * fade)
    plan.end_body_x = float(body_x_of(np.array([duration]))[0])
    plan.notes.update(period=period, stride=distance / cycles, cycles=float(cycles))
    return plan


def _anchors(
    context: SegmentContext, gait: Gait, ends: np.ndarray, planned: np.ndarray
) -> dict[tuple[int, int], float]:
    """Footholds the doodle names, as {(leg, swing): x}.

    A foothold is where the doodle touched the ground, that is where the body
    centre comes down: a landing of the lead foot (and of a partner landing
    with it, trot's diagonal) is moved so that the foot lands there plus its
    rest distance from the body centre. Each foothold takes the landing
    planned nearest to it (``planned`` ``(4, n + 1)``: each landing's x minus
    the foot's rest offset); the last landing of each foot, which brings the
    animal back to standing, takes none.
    """
    if len(context.footholds) == 0:
        return {}
    leads = [gait.lead]
    if gait.touches_per_cycle == 2:
        leads.append("fore_far" if gait.lead == "fore_near" else "fore_near")
    free = [(LEG_NAMES.index(leg), j) for leg in leads for j in range(ends.shape[1] - 1)]
    out: dict[tuple[int, int], float] = {}
    offsets = np.array([context.foot_offset(leg) for leg in LEG_NAMES])
    for foothold in np.sort(context.footholds):
        if not free:
            break
        lead, j = min(free, key=lambda kj: abs(planned[kj[0], kj[1] + 1] - foothold))
        free.remove((lead, j))
        for k, leg in enumerate(LEG_NAMES):
            if abs(gait.footfall[leg] - gait.footfall[LEG_NAMES[lead]]) < 1e-9:
                out[(k, j)] = float(foothold) + offsets[k]
    return out


def _drawn_progress(context: SegmentContext, grid: np.ndarray) -> np.ndarray | None:
    """How far along the doodle's path the pen was at the ``grid`` times, scaled to the distance.

    ``None`` when the segment carries no usable path.
    """
    path, times = context.path, context.path_times
    if len(path) < 3 or len(times) != len(path) or context.distance <= 0.0:
        return None
    span = float(times[-1] - times[0])
    if span <= 1e-6:
        return None
    along = np.maximum.accumulate(np.clip(path[:, 0] - path[0, 0], 0.0, None))
    if along[-1] <= 1e-6:
        return None
    moment = (times - times[0]) / span * context.duration
    return context.distance * np.interp(grid, moment, along / along[-1])


def _foot_x(
    grid: np.ndarray, starts: np.ndarray, ends: np.ndarray, holds: np.ndarray
) -> np.ndarray:
    """x of one foot at the ``grid`` times: planted at ``holds[j]``, swinging between them."""
    last = np.searchsorted(starts, grid, side="right") - 1
    safe = np.maximum(last, 0)
    in_swing = (last >= 0) & (grid < ends[safe])
    s = np.where(in_swing, (grid - starts[safe]) / (ends[safe] - starts[safe]), 0.0)
    before = holds[safe]
    after = holds[safe + 1]
    planted = np.where(last >= 0, after, holds[0])
    return np.where(in_swing, before + (after - before) * smoothstep(s), planted)


def _smooth(values: np.ndarray, grid: np.ndarray, window: float) -> np.ndarray:
    """A moving average over ``window`` seconds (ends held)."""
    step = grid[1] - grid[0] if len(grid) > 1 else 1.0
    width = max(1, round(window / step))
    if width < 2:
        return values
    kernel = np.ones(width) / width
    padded = np.pad(values, (width, width), mode="edge")
    return np.convolve(padded, kernel, mode="same")[width:-width]


def _suspension_phase(gait: Gait) -> float:
    """The cycle phase with the fewest feet down (the middle of a gallop's suspension)."""
    phases = np.linspace(0.0, 1.0, 400, endpoint=False)
    down = np.zeros_like(phases)
    for leg in LEG_NAMES:
        since_landing = (phases - gait.footfall[leg]) % 1.0
        down += since_landing < gait.duty
    quiet = phases[down == down.min()]
    # The middle of the longest run of quiet phases, in footfall-phase units.
    return float(np.angle(np.exp(2j * np.pi * quiet).mean()) / (2.0 * np.pi) % 1.0) - float(
        min((gait.footfall[leg] - (1.0 - gait.duty)) % 1.0 for leg in LEG_NAMES)
    )


def _crouch_needed(
    context: SegmentContext,
    plan: MotionPlan,
    gait: Gait,
    grid: np.ndarray,
    body_x_of: Callable[[np.ndarray], np.ndarray],
    period: float,
) -> float:
    """How far to lower the body for the whole gait so that the longest reach is comfortable."""
    skeleton = context.skeleton
    worst = 0.0
    times = context.times
    body_x = body_x_of(times)
    for k, leg in enumerate(LEG_NAMES):
        base = context.base_offset(leg)
        reach = REACH * skeleton.leg_length(leg) * 0.97
        # Only planted feet ask the body down: a swinging foot may stretch toward its goal.
        planted = plan.contacts[:, k]
        horizontal = np.abs(plan.goals[planted, k, 0] - (body_x[planted] + base[0]))
        vertical = np.sqrt(np.maximum(reach**2 - horizontal**2, 0.0))
        rest_vertical = context.toe_y(leg) - (skeleton.body_centre[1] + base[1])
        worst = max(worst, float(np.max(rest_vertical - vertical, initial=0.0)))
    # Never so low that a leg cannot fold under the body.
    for leg in LEG_NAMES:
        rest_vertical = context.toe_y(leg) - (skeleton.body_centre[1] + context.base_offset(leg)[1])
        worst = min(worst, max(0.0, rest_vertical - FOLD * skeleton.leg_length(leg)))
    return worst


#: Nearest a foot goal may come to its shoulder or hip, in leg lengths (how far a leg
#: folds within its joint limits).
FOLD = 0.6


def _lower_to_reach(
    context: SegmentContext, plan: MotionPlan, only: np.ndarray | None = None
) -> None:
    """Move the body up or down in any frame where a foot goal would be out of its leg's range.

    Lowered where a planted foot is too far for its leg (a swinging foot that
    cannot quite reach its goal just stretches toward it), raised where any
    foot is too close for its leg to fold; when both cannot hold (a very long
    stride for short legs), reaching wins. ``only`` ``(F, 4) bool`` are the feet
    that count (default: the planted ones for reaching, all for folding).
    """
    skeleton = context.skeleton
    angles, roots = posed_angles(skeleton, plan)
    nodes = skeleton.forward(roots, angles)
    lowest = np.full(len(plan.body), -math.inf)
    highest = np.full(len(plan.body), math.inf)
    for k, leg in enumerate(LEG_NAMES):
        base = nodes[:, NODE_INDEX[LEG_CHAINS[leg][0]]]
        length = skeleton.leg_length(leg)
        horizontal = np.abs(plan.goals[:, k, 0] - base[:, 0])
        vertical = np.sqrt(np.maximum((REACH * length) ** 2 - horizontal**2, 0.0))
        folded = np.sqrt(np.maximum((FOLD * length) ** 2 - horizontal**2, 0.0))
        drop = base[:, 1] - plan.body[:, 1]
        reaching = plan.contacts[:, k] if only is None else only[:, k]
        folding = np.ones(len(drop), dtype=bool) if only is None else only[:, k]
        lowest = np.where(
            reaching, np.maximum(lowest, plan.goals[:, k, 1] - vertical - drop), lowest
        )
        highest = np.where(
            folding, np.minimum(highest, plan.goals[:, k, 1] - folded - drop), highest
        )
    plan.body[:, 1] = np.maximum(np.minimum(plan.body[:, 1], highest), lowest)
