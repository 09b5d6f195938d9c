"""The locomotion planner shared by walk, trot and gallop: footfalls, footholds, body path.

A :class:`Gait` names when each foot lands within a cycle (its footfall
phase), how long it stays down (the duty factor) and how the body moves.
:func:`plan_gait` lays ``cycles`` gait cycles over a segment, a fractional
count where the footfall pattern allows (a walk of five steps, a trot of
three diagonal pairs: :func:`cycle_step`), so that a big body can take fewer
steps than a small one however short the segment: each foot lifts once per
cycle, swings along an arc and lands where the body will be over it half-way
through its next stance, its strides centred near its shoulder or hip
(:func:`stance_centres`); the first stance starts from the standing pose and
the last one ends in it, so segments chain. The first and last cycle bring
the feet's lift-offs closer together, as an animal setting off or stopping
does, but never into one long leap (:func:`_squeeze`). The body
centre rides over its feet, speeding up and slowing down over the first and
last cycle. Footholds the doodle asks for (trot, gallop) bend the body's
progress so that the named foot lands on them. Where riding over the feet
would leave a planted foot far from its shoulder or hip (a short, fast walk
or trot: the last foot to lift is left behind while the others step, the
first to land waits ahead while the body comes), a briskly started and
stopped body is tried too (:data:`_SHAPES`), and taken where it keeps more
legs at their length (:func:`_kept_share`). The body is lowered wherever a
stance or swing foot would otherwise be out of the leg's reach, so inverse
kinematics always has a solution and planted feet never slide.

Pure: numpy/scipy only.
"""

from __future__ import annotations

import functools
import math
from dataclasses import replace
from typing import overload

import numpy as np
from scipy.ndimage import maximum_filter1d, minimum_filter1d

from kiosk.animation.body import GAIT_NAMES, Gait
from kiosk.animation.plan import (
    GRAVITY,
    MotionPlan,
    SegmentContext,
    ease,
    posed_angles,
    smoothstep,
)
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX, held_leg, two_link, wrap_angle
from kiosk.sketch.model import LEG_NAMES

__all__ = ["Gait", "gait_for", "plan_drawn", "plan_gait", "predicted_frequency"]

#: Fraction of a leg's full length a foot may be from its shoulder or hip.
REACH = 0.95


#: Largest horizontal distance of a foot goal from its shoulder or hip, in leg lengths,
#: before the planner takes more, shorter steps (a gait may allow more: ``Gait.reach``).
COMFORTABLE_REACH = 0.5
#: Shortest gallop or canter stride, in hip heights: a gallop reaches out whatever its speed.
GALLOP_STRIDE = 2.1
#: Longest gallop stride over dynamic similarity's prediction.
GALLOP_STRETCH = 1.55
#: How much quicker than the body's own period a gait may step to give each of the doodle's
#: ground touches a landing.
TOUCH_HURRY = 1.55
#: Fraction of a cycle the planner leaves standing at each end of a segment (at least).
PAD = 0.06
#: Most of a segment's time the planner may leave standing at its two ends together, so that
#: a whole number of cycles keeps the period the body's size asks for.
MOST_STANDING = 0.12


def predicted_frequency(context: SegmentContext) -> float:
    """Stride frequency (Hz) dynamic similarity predicts for the segment's speed and body size.

    Alexander & Jayes (1983): ``f = Fr**0.2 * sqrt(g / h) / 2.3`` with
    ``Fr = v**2 / (g h)``, ``h`` the hip height in metres
    (:attr:`SegmentContext.hip_height_m`) and ``v`` the segment's mean speed.
    """
    froude = max(context.froude, 1e-6)
    return float(froude**0.2 * math.sqrt(GRAVITY / context.hip_height_m) / 2.3)


def predicted_stride(context: SegmentContext, gait: Gait, gallop: bool = False) -> float:
    """The stride (pixels per cycle) the body takes at the segment's speed in ``gait``.

    Dynamic similarity's ``lambda / h = 2.3 * Fr**0.3`` times the gait's
    ``stride_scale``; a gallop or canter (``gallop``) strides at least
    :data:`GALLOP_STRIDE` hip heights, as long as that is no more than
    :data:`GALLOP_STRETCH` times dynamic similarity's stride (a gallop drawn
    very slowly for the body's size strides shorter rather than in slow
    motion).
    """
    h_px = context.hip_height_m / context.metres_per_pixel
    froude = max(context.froude, 1e-6)
    similar = 2.3 * froude**0.3 * h_px
    stride = gait.stride_scale * similar
    if gallop:
        stride = max(stride, min(GALLOP_STRIDE * h_px, GALLOP_STRETCH * similar))
    return float(stride)


#: How much the first and the last cycle may squeeze the feet's lift-offs together: an
#: animal setting off from standing (or coming to a stop) steps with all four feet sooner,
#: so that no foot is left planted far behind while the others move on. A gait is squeezed
#: only as far as keeps as many feet down as its steady cycles do (:func:`_squeeze`).
SQUEEZE = 0.5


def _liftoffs(gait: Gait) -> np.ndarray:
    """``(4,)`` lift-off phases, shifted so that the first foot lifts at phase 0."""
    liftoff = np.array([(gait.footfall[leg] - (1.0 - gait.duty)) % 1.0 for leg in LEG_NAMES])
    return liftoff - liftoff.min()


#: Longest flight (all feet off the ground) a squeezed first or last cycle may have, over
#: the steady cycles' flight.
FLIGHT_SLACK = 2.0

#: Phases (in cycles) at which :func:`_footing` samples three cycles.
_PHASES = np.linspace(0.0, 3.0 + 1.0, 801)


def _footing(gait: Gait, squeeze: float) -> tuple[int, float]:
    """Over three cycles whose first and last are squeezed: the fewest feet planted at
    once, and the longest stretch (in cycles) with no foot down."""
    starts = _unpadded_lifts(gait, 3, squeeze)
    phases = _PHASES
    swinging = np.zeros(len(phases))
    for k in range(len(LEG_NAMES)):
        for start in starts[k]:
            swinging += (phases >= start) & (phases < start + 1.0 - gait.duty)
    off = swinging == len(LEG_NAMES)
    edges = np.flatnonzero(np.diff(np.r_[0, off.astype(np.int8), 0]))
    longest = int((edges[1::2] - edges[::2]).max(initial=0))
    return int(len(LEG_NAMES) - swinging.max()), longest * float(_PHASES[1] - _PHASES[0])


def _squeeze(gait: Gait) -> float:
    """The strongest squeeze (down to :data:`SQUEEZE`) that keeps the gait's fewest feet down
    and, for a gait with a flight, a flight at most :data:`FLIGHT_SLACK` times its steady
    cycles' one."""
    return _squeeze_of(tuple(float(gait.footfall[leg]) for leg in LEG_NAMES), float(gait.duty))


@functools.cache
def _squeeze_of(footfall: tuple[float, ...], duty: float) -> float:
    gait = Gait(
        footfall=dict(zip(LEG_NAMES, footfall, strict=True)),
        duty=duty,
        lift=0.0,
        bob=0.0,
        bobs_per_cycle=1,
    )
    # Squeezing a gallop's lift-offs together would make its start and its stop one long
    # leap (all four feet swinging at once): a horse's trot started with a 0.55 s flight.
    steady, flight = _footing(gait, 1.0)
    for squeeze in np.linspace(SQUEEZE, 1.0, 11):
        down, longest = _footing(gait, float(squeeze))
        if down >= steady and longest <= FLIGHT_SLACK * flight + 0.01:
            return float(squeeze)
    return 1.0


def _unpadded_lifts(gait: Gait, cycles: float, squeeze: float) -> np.ndarray:
    """``(4, m)`` lift-off phases (in periods) of ``cycles`` cycles, ``inf`` past a foot's last.

    The cycles' footfalls in order make ``4 * cycles`` steps (``cycles`` may be
    fractional in steps of :func:`cycle_step`: a walk of 1.25 cycles is five
    steps, the first foot stepping twice); each foot lifts on its steps. The
    first four steps (one of each foot) are squeezed together toward the first
    lift, and the last four toward the first of them, by ``squeeze``
    (:data:`SQUEEZE`); with whole cycles that is the first and the last cycle.
    """
    liftoff = tuple(float(x) for x in _liftoffs(gait))
    return _unpadded_lifts_of(liftoff, float(cycles), float(squeeze))


@functools.lru_cache(maxsize=1024)
def _unpadded_lifts_of(liftoffs: tuple[float, ...], cycles: float, squeeze: float) -> np.ndarray:
    # The planner asks again for the same counts while it times a segment (read-only).
    liftoff = np.array(liftoffs)
    order = np.argsort(liftoff, kind="stable")
    steps = max(len(LEG_NAMES), round(len(LEG_NAMES) * cycles))
    legs = len(LEG_NAMES)
    j = np.arange(steps)
    phase = (j // legs) + liftoff[order][j % legs]
    squeezed = phase.copy()
    squeezed[:legs] = phase[:legs] * squeeze
    last = steps - legs
    squeezed[last:] = squeezed[last] + (phase[last:] - phase[last]) * squeeze
    feet = order[j % legs]
    counts = np.bincount(feet, minlength=legs)
    out = np.full((legs, int(counts.max())), np.inf)
    for k in range(legs):
        out[k, : counts[k]] = squeezed[feet == k]
    out.setflags(write=False)
    return out


def cycle_step(gait: Gait) -> float:
    """The smallest share of a cycle the planner adds or drops: ``1/4`` when every footfall
    starts the same pattern (a walk: any number of steps), ``1/2`` when every other one does
    (a trot's diagonal pairs), else ``1`` (a gallop's or canter's cycle is whole)."""
    return _cycle_step_of(tuple(float(x) for x in _liftoffs(gait)))


@functools.cache
def _cycle_step_of(liftoff: tuple[float, ...]) -> float:
    phases = np.sort(np.asarray(liftoff))
    legs = len(phases)
    for shift in (1, 2):
        moved = np.sort(np.r_[phases[shift:], phases[:shift] + 1.0] - phases[shift])
        if np.allclose(moved, phases - phases[0], atol=1e-6):
            return shift / legs
    return 1.0


def _lift_span(gait: Gait, cycles: float = 1.0) -> float:
    """Periods from the first foot's lift-off to the last foot's landing over ``cycles``."""
    lifts = _unpadded_lifts(gait, cycles, _squeeze(gait))
    return float(lifts[np.isfinite(lifts)].max()) + (1.0 - gait.duty)


def period_of(duration: float, gait: Gait, cycles: float, pad: float = PAD) -> float:
    """The cycle period of ``cycles`` cycles of ``gait`` laid over ``duration`` seconds, with
    ``pad`` periods standing at each end."""
    return duration / (_lift_span(gait, cycles) + 2.0 * pad)


def pad_for(duration: float, gait: Gait, cycles: float, period: float) -> float:
    """The standing time at each end (in periods) that brings the period of ``cycles`` cycles
    nearest ``period``: at least :data:`PAD`, at most :data:`MOST_STANDING` of the segment."""
    steps = _lift_span(gait, cycles)
    wanted = (duration / max(period, 1e-6) - steps) / 2.0
    pad = max(PAD, wanted)
    # The two ends together stand at most MOST_STANDING of the segment.
    most = MOST_STANDING * steps / (2.0 * (1.0 - MOST_STANDING))
    return float(min(pad, max(PAD, most)))


def _lift_times(gait: Gait, cycles: float, period: float, pad: float = PAD) -> np.ndarray:
    """``(4, m)`` lift-off times (``inf`` past a foot's last, see :func:`_unpadded_lifts`)."""
    return pad * period + _unpadded_lifts(gait, cycles, _squeeze(gait)) * period


#: Largest rise and fall (in H) of the body's ends from the gait's pitch swing.
PITCH_ROCK = 0.04

#: Share of a swing's forward travel at constant speed (the rest eases in and out).
SWING_LAUNCH = 0.3

#: Shortest swing of a foot, seconds: at 60 frames a second a quicker one turns the leg's
#: bones more than 30 degrees a frame. (Cats swing a foot in about 0.2-0.3 s.)
MIN_SWING = 0.12


def wanted_period(context: SegmentContext, gait: Gait, gallop: bool = False) -> float:
    """The cycle period the body takes at the segment's speed: its stride over the speed."""
    speed = context.distance / max(context.duration, 1e-6)
    return predicted_stride(context, gait, gallop) / max(speed, 1e-6)


def timed_cycles(context: SegmentContext, gait: Gait, gallop: bool = False) -> float:
    """How many cycles the body takes over the segment (in steps of :func:`cycle_step`).

    Every foot steps once per cycle, so ``n`` cycles make strides of
    ``distance / n``; the first foot lifts at the start and the last lands at
    the end, so they take about ``n - 1`` periods plus one cycle's footfall span
    (and a little standing at each end, :func:`pad_for`). A fractional count
    (a walk's five steps, a trot's three diagonal pairs) lets a big body that
    wants less than two cycles take fewer steps than a small one. The count is the
    one whose stride and period are together nearest (in ratio) to the
    stride the body takes at that speed (:func:`predicted_stride`) and the
    period that stride gives; never quicker than the gait's ``min_period``
    when a slower count exists. A gallop's stretched stride (drawn slowly for
    the body's size) keeps its period within :data:`GALLOP_STRETCH` of
    dynamic similarity's when a count does: a whole cycle fewer would often
    stride in slow motion.
    """
    if context.distance <= 1e-6 or context.duration <= 1e-6:
        return 1.0
    stride = predicted_stride(context, gait, gallop)
    period = wanted_period(context, gait, gallop)
    step = cycle_step(gait)
    # Counts whose period is slower than GALLOP_STRETCH times dynamic similarity's come last.
    slowest = GALLOP_STRETCH / max(predicted_frequency(context), 1e-6) if gallop else math.inf
    best, best_error, best_slow = 1.0, math.inf, True
    for n in range(
        round(1.0 / step), round(max(2, math.ceil(3.0 * context.distance / stride) + 3) / step)
    ):
        cycles = n * step
        pad = pad_for(context.duration, gait, cycles, period)
        planned = period_of(context.duration, gait, cycles, pad)
        if (planned < gait.min_period or planned * (1.0 - gait.duty) < MIN_SWING) and cycles > 1:
            break
        error = abs(math.log(planned / period)) + abs(math.log(context.distance / cycles / stride))
        slow = planned > slowest
        if (not slow and best_slow) or (slow == best_slow and error < best_error):
            best, best_error, best_slow = cycles, error, slow
    return best


def gait_for(context: SegmentContext, name: str) -> tuple[Gait, str]:
    """The body plan's gait for a ``walk``, ``trot`` or ``gallop`` segment, and its name.

    A walk faster than the plan's ``trot_above_froude`` is its trot, a trot
    faster than ``gallop_above_froude`` its gallop (a walk flicked far faster
    than any animal walks is run, as no leg could carry it), and a gallop
    slower than ``canter_below_froude`` its canter (0 turns each off).
    The duty factor is the one the gait has at the segment's Froude number
    (:meth:`Gait.duty_at`): the faster, the shorter each foot is down.
    """
    body = context.body
    froude = context.froude
    if name == "walk" and 0.0 < body.trot_above_froude < froude:
        name = "trot"
    if name == "trot" and 0.0 < body.gallop_above_froude < froude:
        name = "gallop"
    if name == "gallop" and "canter" in body.gaits and froude < body.canter_below_froude:
        name = "canter"
    return _at_speed(context, name), name


def _at_speed(context: SegmentContext, name: str) -> Gait:
    """The body plan's gait ``name`` with the duty factor it has at the segment's Froude
    number (:meth:`Gait.duty_at`)."""
    gait = context.body.gait(name)
    return replace(gait, duty=gait.duty_at(context.froude))


#: How much quicker than dynamic similarity's rate (:func:`predicted_frequency`) a walk may
#: step to keep its planted feet within the legs' reach before the body trots instead (the
#: issue's own tolerance for a believable stride rate): legs short for the pace drawn (a
#: dachshund's walking six hip heights a second) would otherwise scurry.
SCURRY = 1.6


def plan_drawn(context: SegmentContext, drawn: str) -> MotionPlan:
    """The plan of a drawn ``walk``, ``trot`` or ``gallop`` segment in the gait the body takes
    for it (:func:`gait_for`); its notes say which (``gait``: the index in
    :data:`~kiosk.animation.body.GAIT_NAMES`).

    A walk the legs could keep within their reach only by stepping more than
    :data:`SCURRY` times the body's own rate (:func:`predicted_frequency`) is
    trotted instead, where the trot steps nearer that rate: a horse walking
    2.6 hip heights a second for 1.2 s, a dachshund six hip heights a second.
    """
    gait, name = gait_for(context, drawn)
    plan = plan_gait(context, gait, gallop=name in ("gallop", "canter"))
    if name == "walk" and "trot" in context.body.gaits and _hurry(plan) > SCURRY:
        trotted = plan_gait(context, _at_speed(context, "trot"))
        if _hurry(trotted) < _hurry(plan):
            plan, name = trotted, "trot"
    plan.notes["gait"] = float(GAIT_NAMES.index(name))
    return plan


def _hurry(plan: MotionPlan) -> float:
    """How many times dynamic similarity's stride rate the plan steps at."""
    return 1.0 / max(plan.notes["period"] * plan.notes["predicted_frequency"], 1e-9)


def plan_gait(
    context: SegmentContext, gait: Gait, cycles: float | None = None, *, gallop: bool = False
) -> MotionPlan:
    """The plan of ``cycles`` cycles of ``gait`` over the segment (see the module docstring).

    ``cycles`` ``None`` takes the count the body's size and speed ask for
    (:func:`timed_cycles`; ``gallop`` for a gallop or canter), or a few more
    so that each of the doodle's ground touches gets a landing (at most
    :data:`TOUCH_HURRY` quicker, and never so many that a gallop's stride
    falls below :data:`GALLOP_STRIDE` hip heights). When a planted foot would
    have to reach further than the gait's ``reach`` from where it stands
    (:func:`_worst_reach`), and no shaped body progress (:data:`_SHAPES`)
    keeps it within reach with :data:`KEPT_SHARE` of the planted legs at
    their length, the segment is replanned with more, shorter cycles (a short
    segment with a long way to go gets quick steps), one :func:`cycle_step`
    at a time. The plan's ``notes`` say why it took its count:
    ``timed_cycles`` (what the body's timing asked), ``touch_cycles`` (with
    landings for the doodle's touches), ``touch_reach`` and ``reach_limit``.
    """
    period = wanted_period(context, gait, gallop)
    step = cycle_step(gait)
    timed = math.nan  # a count given by the caller: no timing asked
    if cycles is None:
        cycles = timed = timed_cycles(context, gait, gallop)
        # Enough landings for the doodle's ground touches, unless that would stride much
        # faster than the body does.
        # (Fractional counts too: a trot of 2.5 cycles lands its fore feet five times, and
        # the last landing of each, back to standing, takes no touch.)
        wanted = len(context.footholds) / max(1, gait.touches_per_cycle) + 1.0
        needed = step * math.ceil(wanted / step - 1e-9)
        while cycles < needed:
            quicker = period_of(
                context.duration,
                gait,
                cycles + step,
                pad_for(context.duration, gait, cycles + step, period),
            )
            if quicker < period / TOUCH_HURRY:
                break
            # A gallop keeps its two-hip-height stride rather than take one more touch, as
            # long as its timing stays within 1.5 times dynamic similarity's.
            shortest = GALLOP_STRIDE * context.hip_height_m / context.metres_per_pixel
            now = period_of(
                context.duration, gait, cycles, pad_for(context.duration, gait, cycles, period)
            )
            if (
                gallop
                and context.distance / (cycles + step) < shortest <= context.distance / cycles
                and now * predicted_frequency(context) <= 1.5
            ):
                break
            cycles += step
    cycles = max(1.0, round(cycles / step) * step)
    most = max(cycles, math.ceil(context.duration / 0.15))
    limit = max(gait.reach, COMFORTABLE_REACH)

    def planned(count: float) -> tuple[MotionPlan, float]:
        """The plan of ``count`` cycles and its worst reach: the body riding over its feet,
        or a shaped progress (:data:`_SHAPES`) where that keeps more legs their length
        within the reach, or, for a plan out of reach, keeps :data:`KEPT_SHARE` of them."""
        pad = pad_for(context.duration, gait, count, period)
        plan = _plan_cycles(context, gait, count, gallop, pad)
        reach = _worst_reach(context, plan, gallop)
        if reach <= COMFORTABLE_REACH or gallop:
            return plan, reach
        kept = _kept_share(context, plan)
        if reach <= limit and kept >= 1.0:
            return plan, reach
        rough = _shape_reaches(context, gait, count, pad)
        for shape in _SHAPES[rough <= limit + ROUGH_SLACK]:
            shaped = _plan_cycles(context, gait, count, gallop, pad, shape, within=limit)
            if shaped is None:  # out of reach
                continue
            shaped_reach = _worst_reach(context, shaped, gallop)
            shaped_kept = _kept_share(context, shaped)
            if shaped_kept > kept if reach <= limit else shaped_kept >= max(kept, KEPT_SHARE):
                plan, reach, kept = shaped, shaped_reach, shaped_kept
        return plan, reach

    best, best_reach = planned(cycles)
    # Why the plan took the count it did: what the body's timing asked, what the doodle's
    # touches asked, and how far a planted foot would have reached at that count.
    why = {"timed_cycles": timed, "touch_cycles": cycles, "touch_reach": best_reach}
    while best_reach > limit and cycles < most:
        cycles += step
        plan, reach = planned(cycles)
        if reach < best_reach:
            best, best_reach = plan, reach
    best.notes.update(
        why,
        predicted_frequency=predicted_frequency(context),
        froude=context.froude,
        reach_limit=limit,
    )
    _smooth_legs(context, best)
    return best


#: Share of the drawn foot's distance fore or aft of its shoulder or hip that the middle of
#: its stride keeps (:func:`stance_centres`).
DRAWN_STANCE = 0.15


def stance_centres(context: SegmentContext, gallop: bool = False) -> np.ndarray:
    """``(4,)`` x of each foot's stride middle from the body centre, in the local frame.

    A stepping foot sweeps back under its shoulder or hip, landing ahead of it
    and lifting behind; a drawing may stand with its feet well fore or aft (a
    walking pose, a dachshund's forefeet ahead of its chest), and a stride
    centred there would reach far ahead or behind and crouch the body. So the
    footholds between the first and last step are centred on the shoulder or
    hip, moved :data:`DRAWN_STANCE` of the way toward where the foot is drawn;
    the first and last stance stand where the drawing does. A gallop's or
    canter's feet reach well fore and aft anyway: theirs stay where they are
    drawn (``gallop``).
    """
    if gallop:
        return np.array([context.foot_offset(leg) for leg in LEG_NAMES])
    out = np.empty(len(LEG_NAMES))
    for k, leg in enumerate(LEG_NAMES):
        base = float(context.base_offset(leg)[0])
        out[k] = base + DRAWN_STANCE * (context.foot_offset(leg) - base)
    return out


def _worst_reach(context: SegmentContext, plan: MotionPlan, gallop: bool = False) -> float:
    """Farthest a planted foot is fore or aft of where it stands, in leg lengths: from the
    drawn foot in the first and last stance, from the stride's middle
    (:func:`stance_centres`) in between."""
    worst = 0.0
    centres = stance_centres(context, gallop)
    for k, leg in enumerate(LEG_NAMES):
        planted = plan.contacts[:, k]
        swings = np.cumsum(~planted)
        standing = (swings == 0) | (swings == swings[-1])
        centre = np.where(standing, context.foot_offset(leg), centres[k])
        base_x = plan.body[:, 0] + centre
        reach = np.abs(plan.goals[:, k, 0] - base_x)[planted] / context.skeleton.leg_length(leg)
        worst = max(worst, float(reach.max(initial=0.0)))
    return worst


#: The body progresses :func:`plan_gait` tries where the body riding over its feet leaves a
#: planted foot far from its shoulder or hip: (start delay, early arrival, ramp) in periods
#: (:func:`_shaped_progress`). Short ramps start and stop the body briskly, where a long
#: ease leaves the last foot to lift far behind and the first to land far ahead.
_SHAPES = np.array(
    [(delay, early, ramp) for delay in (0.0, 0.1) for early in (0.0, 0.1) for ramp in (0.25, 0.5)]
)
#: How much further (leg lengths) than the gait's reach :func:`_shape_reaches` may put a
#: shape's feet and still have it planned in full (its estimate runs a little high).
ROUGH_SLACK = 0.05
#: Share of planted leg-frames a shaped plan must keep at :data:`KEPT_LENGTH` of their drawn
#: length to be taken instead of one more step.
KEPT_SHARE = 0.95
#: A planted leg's shoulder- or hip-to-toe distance over the drawn one that counts as kept.
KEPT_LENGTH = 0.85


def _stance_windows(
    starts: np.ndarray, ends: np.ndarray, duration: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each foot's stances from its ``(4, m)`` lift-off and landing times (``inf`` past its
    last step, :func:`_lift_times`): ``(4, m + 1)`` landing and lift-off times (the first
    stance lands at 0, the last lifts at ``duration``; past a foot's last, empty stances at
    ``duration``) and ``(4,)`` each foot's count of steps."""
    counts = np.isfinite(starts).sum(axis=1)
    legs, most = starts.shape
    lands = np.full((legs, most + 1), duration)
    lifts = np.full((legs, most + 1), duration)
    lands[:, 0] = 0.0
    for k in range(legs):
        n = int(counts[k])
        lands[k, 1 : n + 1] = np.minimum(ends[k, :n], duration)
        lifts[k, :n] = np.minimum(starts[k, :n], duration)
    return lands, lifts, counts


def _shaped_progress(
    grid: np.ndarray, duration: float, distance: float, period: float, shape: np.ndarray
) -> np.ndarray:
    """``(len(grid),)`` body progress 0 -> ``distance`` that waits ``shape[0]`` periods, speeds
    up and slows down over ramps of ``shape[2]`` periods (:func:`ease`) and arrives
    ``shape[1]`` periods before ``duration``."""
    delay, early, ramp = (float(x) * period for x in shape)
    span = max(duration - delay - early, 1e-6)
    return distance * ease(np.clip(grid - delay, 0.0, span), span, ramp)


def _shape_reaches(context: SegmentContext, gait: Gait, cycles: float, pad: float) -> np.ndarray:
    """``(len(_SHAPES),)`` about how far a planted foot reaches (leg lengths) with each of
    :data:`_SHAPES`, without planning it: a foot in a middle stance stands under the middle
    of the body's travel over it and so reaches half of it; in its first stance it stands
    where it is drawn until it lifts, in its last where it stands at the end from its
    landing on."""
    duration = max(context.duration, 1e-6)
    period = period_of(duration, gait, cycles, pad)
    starts = _lift_times(gait, cycles, period, pad)
    ends = starts + (1.0 - gait.duty) * period
    lands, lifts, counts = _stance_windows(starts, ends, duration)
    legs = np.array([context.skeleton.leg_length(leg) for leg in LEG_NAMES])
    grid = np.linspace(0.0, duration, 129)
    middle = np.zeros(lands.shape, dtype=bool)
    for k, n in enumerate(counts):
        middle[k, 1 : int(n)] = True
    rows = np.arange(len(counts))
    out = np.empty(len(_SHAPES))
    drawn = _drawn_progress(context, grid)
    for i, shape in enumerate(_SHAPES):
        progress = _shaped_progress(grid, duration, context.distance, period, shape)
        if drawn is not None:  # half the pace of the pen, as planned
            progress = 0.5 * progress + 0.5 * drawn
        at_land = np.interp(lands, grid, progress)
        at_lift = np.interp(lifts, grid, progress)
        first = at_lift[:, 0] / legs
        last = (context.distance - at_land[rows, counts]) / legs
        moved = np.where(middle, 0.5 * (at_lift - at_land) / legs[:, None], 0.0)
        out[i] = max(float(first.max()), float(last.max()), float(moved.max()))
    return out


def girdle_gaps(context: SegmentContext, plan: MotionPlan) -> np.ndarray:
    """``(F, 4)`` how far each foot goal is from its shoulder or hip, in pixels, as the plan
    poses the body."""
    skeleton = context.skeleton
    angles, roots = posed_angles(skeleton, plan)
    nodes = skeleton.forward(roots, angles)
    out = np.empty((len(plan.body), len(LEG_NAMES)))
    for k, leg in enumerate(LEG_NAMES):
        base = nodes[:, NODE_INDEX[LEG_CHAINS[leg][0]]]
        out[:, k] = np.hypot(*(plan.goals[:, k] - base).T)
    return out


def _kept_share(context: SegmentContext, plan: MotionPlan) -> float:
    """Share of the plan's planted leg-frames whose shoulder or hip stays at least
    :data:`KEPT_LENGTH` of the drawn leg from the foot. A foot far ahead or behind lowers
    its girdle, which folds the other leg of the pair; a plan that reaches less far but
    over more of its stances can fold more legs."""
    skeleton = context.skeleton
    drawn = np.array(
        [
            np.linalg.norm(skeleton.node(LEG_CHAINS[leg][2]) - skeleton.node(LEG_CHAINS[leg][0]))
            for leg in LEG_NAMES
        ]
    )
    kept = girdle_gaps(context, plan) >= KEPT_LENGTH * drawn
    return float(kept[plan.contacts].mean()) if plan.contacts.any() else 1.0


@overload
def _plan_cycles(
    context: SegmentContext,
    gait: Gait,
    cycles: float,
    gallop: bool = False,
    pad: float = PAD,
    shape: np.ndarray | None = None,
    within: None = None,
) -> MotionPlan: ...


@overload
def _plan_cycles(
    context: SegmentContext,
    gait: Gait,
    cycles: float,
    gallop: bool = False,
    pad: float = PAD,
    shape: np.ndarray | None = None,
    *,
    within: float,
) -> MotionPlan | None: ...


def _plan_cycles(
    context: SegmentContext,
    gait: Gait,
    cycles: float,
    gallop: bool = False,
    pad: float = PAD,
    shape: np.ndarray | None = None,
    within: float | None = None,
) -> MotionPlan | None:
    """``cycles`` cycles of ``gait`` standing ``pad`` periods at each end; the body rides
    over its feet, or (``shape``, one of :data:`_SHAPES`) follows that progress (and half
    the pace of the pen, as the body riding over its feet starts from) with each foot
    under the middle of the body's travel over its stance. ``None`` (before the body's
    height, bend and key frames are worked out) when a planted foot would reach further
    than ``within`` leg lengths (:func:`_worst_reach`, which they do not change)."""
    plan = MotionPlan.standing(context)
    skeleton = context.skeleton
    times = context.times
    duration = max(context.duration, 1e-6)
    distance = context.distance
    cycles = max(1.0, float(cycles))
    legs = len(LEG_NAMES)

    # Lift-off phases, shifted so that the first foot lifts at phase 0.
    swing = 1.0 - gait.duty
    period = period_of(duration, gait, cycles, pad)
    start_time = pad * period
    starts = _lift_times(gait, cycles, period, pad)  # (4, m), inf past a foot's last step
    ends = starts + swing * period
    counts = np.isfinite(starts).sum(axis=1)  # (4,) steps of each foot
    most_steps = starts.shape[1]

    grid = np.linspace(0.0, duration, 257)
    offsets = np.array([context.foot_offset(leg) for leg in LEG_NAMES])
    centres = stance_centres(context, gallop)
    stance_mid = np.full((legs, most_steps), duration)
    stance_mid[:, :-1] = np.minimum((ends[:, :-1] + starts[:, 1:]) / 2.0, duration)
    for k in range(legs):
        stance_mid[k, counts[k] - 1 :] = duration
    anchored: dict[tuple[int, int], float] = {}

    # The body centre rides over the centroid of its feet: start from an eased
    # progress, place the footholds under it, move the body to their smoothed
    # centroid and place them again. Footholds a doodle names stay where it says.
    if shape is None:
        body_grid = distance * ease(grid, duration, min(period, duration / 3.0))
    else:
        body_grid = _shaped_progress(grid, duration, distance, period, shape)
    drawn = _drawn_progress(context, grid)
    if drawn is not None:
        # Half the pace of the pen: where the visitor slowed down, so does the animal.
        body_grid = 0.5 * body_grid + 0.5 * drawn
    if shape is not None:
        lands, lifts, _ = _stance_windows(starts, ends, duration)
        lands, lifts = lands[:, 1:], lifts[:, 1:]
    footholds = np.empty((legs, most_steps + 1))
    # A shaped progress does not follow the feet: its footholds are final once the doodle's
    # ones are anchored (the second round).
    for round_ in range(2 if shape is not None else 4):
        if round_ == 1:
            anchored = _anchors(
                context, gait, counts, footholds - centres[:, None], cycles, centres
            )
        footholds[:, 0] = offsets
        if shape is not None:
            # Each foot stands under the middle of the body's travel over its stance.
            footholds[:, 1:] = (
                0.5 * (np.interp(lands, grid, body_grid) + np.interp(lifts, grid, body_grid))
                + centres[:, None]
            )
        else:
            footholds[:, 1:] = np.interp(stance_mid, grid, body_grid) + centres[:, None]
        for k in range(legs):
            footholds[k, counts[k] :] = distance + offsets[k]
        for (k, j), x in anchored.items():
            footholds[k, j + 1] = x
        if shape is not None:
            continue
        feet = np.stack(
            [_foot_x(grid, starts[k], ends[k], footholds[k]) - centres[k] for k in range(legs)]
        )
        body_grid = _smooth(feet.mean(axis=0), grid, 0.75 * period)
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
        # A galloping fore foot reaches out ahead of its landing late in the swing and
        # comes back to it; a hind foot stays stretched back a while after it lifts.
        if k < 2:
            reach_out = gait.retraction * leg_lengths[k] * np.sin(np.pi * s) ** 2 * s
        else:
            reach_out = -gait.retraction * leg_lengths[k] * np.sin(np.pi * s) ** 2 * (1.0 - s)
        # The foot leaves and lands with a little speed (as feet do), which keeps the
        # swing's peak speed, and so the leg's fastest turn, lower than an ease in and out.
        along = SWING_LAUNCH * s + (1.0 - SWING_LAUNCH) * smoothstep(s)
        swung = before + (after - before) * along + reach_out
        plan.goals[:, k, 0] = np.where(in_swing, swung, planted)
        plan.goals[:, k, 1] = toe_y[k] - np.where(in_swing, lift[k] * np.sin(np.pi * s), 0.0)
        plan.contacts[:, k] = ~in_swing
        plan.toes_flex[:, k] = np.where(in_swing, gait.toes_flex * np.sin(np.pi * s), 0.0)
        swing_phase[:, k] = s
    plan.body[:, 0] = progress
    if within is not None and _worst_reach(context, plan, gallop) > within:
        return None

    # The body: dips and hops, pitch and spine waves, all faded in and out with the gait.
    body = context.body
    phase = (times - start_time) / period
    fade = smoothstep(times / (0.5 * period)) * smoothstep((duration - times) / (0.5 * period))
    height = skeleton.standing_height
    dip = gait.bob * height * 0.5 * (1.0 - np.cos(2.0 * np.pi * gait.bobs_per_cycle * phase))
    rise = np.zeros_like(times)
    if gait.hop > 0.0:
        quiet = _suspension_phase(gait)
        rise = gait.hop * height * np.maximum(0.0, np.cos(2.0 * np.pi * (phase - quiet))) ** 3
    # The pitch rocks the withers and the head by about half the body's length times the
    # angle: a long body (a dachshund's) rocks by a smaller angle, at most PITCH_ROCK H.
    pitch = min(gait.pitch_swing, PITCH_ROCK * height / max(0.5 * skeleton.body_length, 1e-6))
    plan.pitch[:] = pitch * np.sin(2.0 * np.pi * phase) * fade
    plan.spine_bend[:] = _spine_wave(plan, offsets, gait.spine_swing * (1.0 - body.spine_stiffness))
    plan.spine_bend *= fade
    body_y = skeleton.body_centre[1] + (dip - rise) * fade
    plan.body[:, 1] = body_y
    _lower_smoothly(context, plan, period)

    plan.add_angle("neck", gait.head_nod * np.sin(2.0 * np.pi * gait.bobs_per_cycle * phase) * fade)
    plan.add_angle("neck", body.head_carriage * fade)
    plan.add_angle("head", -plan.pitch * 0.6)
    if gallop:
        _steady_head(context, plan, body.head_steadiness, period, fade)
    plan.add_angle("tail_1", body.tail_carriage * fade)
    for i, node in enumerate(("tail_2", "tail_3", "tail_4", "tail_end")):
        sway = gait.tail_sway * body.tail_sway
        plan.add_angle(node, sway * np.sin(2.0 * np.pi * phase - 0.6 * i) * fade)
    if body.locks_carpus:
        plan.locked = plan.contacts.copy()
        plan.locked[:, 2:] = False
    plan.end_body_x = float(body_x_of(np.array([duration]))[0])
    plan.notes.update(period=period, stride=distance / cycles, cycles=float(cycles))
    return plan


def _lower_smoothly(context: SegmentContext, plan: MotionPlan, period: float) -> None:
    """Lower (or raise) the shoulders and the hips where their own legs need it, smoothly.

    Each girdle's need is what its planted legs ask to reach their feet (and
    what any leg asks to fold); it jumps whenever a foot lifts or lands, so
    it is spread with a running maximum and a moving average over a fifth
    of a cycle (which never gives less than the need) and faded in and out
    over the segment's first and last frames. The body drops by the mean of the two needs and
    pitches by their difference, so a far hind foot does not crouch the
    forelegs; what is still out of reach is taken last
    (:func:`_lower_to_reach`).
    """
    skeleton = context.skeleton
    if len(plan.body) > 2:
        angles, roots = posed_angles(skeleton, plan)
        nodes = skeleton.forward(roots, angles)
        dt = max(float(context.times[1] - context.times[0]), 1e-6)
        width = max(1, round(0.1 * period / dt))
        frame = np.arange(len(plan.body), dtype=np.float64)
        ends = smoothstep(frame / (2 * width)) * smoothstep((frame[-1] - frame) / (2 * width))
        needs = []
        for legs in (LEG_NAMES[:2], LEG_NAMES[2:]):
            down = np.zeros(len(plan.body))
            up = np.zeros(len(plan.body))
            for leg in legs:
                k = LEG_NAMES.index(leg)
                base = nodes[:, NODE_INDEX[LEG_CHAINS[leg][0]]]
                length = skeleton.leg_length(leg)
                horizontal = np.abs(plan.goals[:, k, 0] - base[:, 0])
                vertical = np.sqrt(np.maximum((REACH * length) ** 2 - horizontal**2, 0.0))
                folded = np.sqrt(np.maximum((FOLD * length) ** 2 - horizontal**2, 0.0))
                reach_need = (plan.goals[:, k, 1] - vertical) - base[:, 1]
                fold_need = (plan.goals[:, k, 1] - folded) - base[:, 1]
                down = np.maximum(down, np.where(plan.contacts[:, k], reach_need, 0.0))
                up = np.minimum(up, np.minimum(fold_need, 0.0))
            window = 2 * width + 1
            smooth_down = _box(maximum_filter1d(down, window, mode="nearest"), width)
            smooth_up = _box(minimum_filter1d(up, window, mode="nearest"), width)
            needs.append((smooth_down + smooth_up) * ends)
        front, rear = needs
        chord = max(
            float(context.base_offset("fore_near")[0] - context.base_offset("rear_near")[0]), 1e-6
        )
        plan.body[:, 1] += (front + rear) / 2.0
        plan.pitch += np.arctan2(front - rear, chord)
    _lower_to_reach(context, plan, anticipate=True)


def _box(values: np.ndarray, width: int) -> np.ndarray:
    """Mean over a window ``2 * width + 1`` frames wide (ends held)."""
    padded = np.pad(values, (width, width), mode="edge")
    kernel = np.ones(2 * width + 1) / (2 * width + 1)
    return np.convolve(padded, kernel, mode="valid")


def _spine_wave(plan: MotionPlan, offsets: np.ndarray, amplitude: float) -> np.ndarray:
    """``(F,)`` spine bend that flexes (arches) the back as the feet gather under the body
    and extends it as they reach out: minus the fore-to-hind foot spread about its rest
    value, scaled so the spread's usual extremes give ``amplitude``."""
    if amplitude <= 0.0:
        return np.zeros(len(plan.body))
    spread = plan.goals[:, :2, 0].mean(axis=1) - plan.goals[:, 2:, 0].mean(axis=1)
    rest = float(offsets[:2].mean() - offsets[2:].mean())
    deviation = spread - rest
    scale = float(np.percentile(np.abs(deviation), 95)) if len(deviation) else 0.0
    if scale <= 1e-6:
        return np.zeros(len(plan.body))
    return amplitude * np.clip(-deviation / scale, -1.0, 1.0)


def _steady_head(
    context: SegmentContext, plan: MotionPlan, amount: float, period: float, fade: np.ndarray
) -> None:
    """Turn the neck about the withers so the head joint cancels ``amount`` of its bob.

    The bob is the head's height minus its average over a cycle; the head
    keeps its own angle to the ground.
    """
    if amount <= 0.0 or len(plan.body) < 3:
        return
    skeleton = context.skeleton
    head, withers = NODE_INDEX["head"], NODE_INDEX["spine_3"]
    dt = max(float(context.times[1] - context.times[0]), 1e-6)
    for _ in range(3):
        angles, roots = posed_angles(skeleton, plan)
        nodes = skeleton.forward(roots, angles)
        y = nodes[:, head, 1]
        width = max(1, round(period / dt))
        padded = np.pad(y, (width, width), mode="edge")
        target = np.convolve(padded, np.ones(width) / width, mode="same")[width:-width]
        lever = nodes[:, head, 0] - nodes[:, withers, 0]
        # Turning the neck by a small angle raises the head by about the lever times the
        # angle; a short lever (a head held high over the withers) can do little, so the
        # turn is damped there rather than thrown from one side to the other.
        reach = 0.15 * skeleton.standing_height
        turn = -amount * (y - target) * lever / (lever**2 + reach**2)
        turn = _box(np.clip(turn, -0.3, 0.3), max(1, round(0.05 / dt))) * fade
        plan.add_angle("neck", turn)
        plan.add_angle("head_end", -turn)


def _anchors(
    context: SegmentContext,
    gait: Gait,
    counts: np.ndarray,
    planned: np.ndarray,
    cycles: float,
    centres: np.ndarray,
) -> dict[tuple[int, int], float]:
    """Footholds the doodle names, as {(leg, swing): x}.

    A foothold is where the doodle touched the ground, that is where the body
    centre comes down: a landing of the lead foot (and of a partner landing
    with it, trot's diagonal) is moved so that the foot lands there plus its
    stride middle's distance from the body centre (``centres`` ``(4,)``,
    :func:`stance_centres`). Each foothold takes the landing planned nearest
    to it (``planned`` ``(4, m + 1)``: each landing's x minus the foot's
    stride middle; ``counts`` ``(4,)`` the steps of each foot over the
    segment's ``cycles``); the last landing of each foot, which brings the
    animal back to standing, takes none. A foothold further than the gait's
    ``anchor_shift`` (in strides) from every free landing is left to the
    body's own timing (a horse takes fewer strides than a cat drew touches).
    """
    if len(context.footholds) == 0:
        return {}
    stride = context.distance / max(1.0, cycles)
    leads = [gait.lead]
    if gait.touches_per_cycle == 2:
        leads.append("fore_far" if gait.lead == "fore_near" else "fore_near")
    candidates = sorted(
        (
            (float(planned[LEG_NAMES.index(leg), j + 1]), LEG_NAMES.index(leg), j)
            for leg in leads
            for j in range(int(counts[LEG_NAMES.index(leg)]) - 1)
        ),
    )
    limit = gait.anchor_shift * stride
    out: dict[tuple[int, int], float] = {}
    for foothold, (_, lead, j) in _match_in_order(np.sort(context.footholds), candidates, limit):
        for k, leg in enumerate(LEG_NAMES):
            if abs(gait.footfall[leg] - gait.footfall[LEG_NAMES[lead]]) < 1e-9:
                out[(k, j)] = float(foothold) + centres[k]
    return out


def _match_in_order(
    footholds: np.ndarray, candidates: list[tuple[float, int, int]], limit: float
) -> list[tuple[float, tuple[float, int, int]]]:
    """Footholds paired with landings in the same order along the way, each landing at most
    ``limit`` from its foothold: as many pairs as possible, then the least total move."""
    m, n = len(footholds), len(candidates)
    miss = 1e9  # a foothold left out costs more than any move
    cost = np.full((m + 1, n + 1), np.inf)
    cost[0, :] = 0.0
    choice = np.zeros((m + 1, n + 1), dtype=np.int8)  # 0 skip landing, 1 skip foothold, 2 pair
    for i in range(1, m + 1):
        cost[i, 0] = cost[i - 1, 0] + miss
        choice[i, 0] = 1
        for p in range(1, n + 1):
            best, how = cost[i, p - 1], 0
            if cost[i - 1, p] + miss < best:
                best, how = cost[i - 1, p] + miss, 1
            move = abs(candidates[p - 1][0] - footholds[i - 1])
            if move <= limit and cost[i - 1, p - 1] + move < best:
                best, how = cost[i - 1, p - 1] + move, 2
            cost[i, p], choice[i, p] = best, how
    pairs = []
    i, p = m, n
    while i > 0:
        how = choice[i, p]
        if how == 2:
            pairs.append((float(footholds[i - 1]), candidates[p - 1]))
            i, p = i - 1, p - 1
        elif how == 1 or p == 0:
            i -= 1
        else:
            p -= 1
    return pairs[::-1]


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


#: Seconds either side over which a change in how low the body must be is spread.
SETTLE = 0.06

#: Nearest a foot goal may come to its shoulder or hip, in leg lengths (how far a leg
#: folds within its joint limits).
FOLD = 0.6


def _lower_to_reach(
    context: SegmentContext,
    plan: MotionPlan,
    only: np.ndarray | None = None,
    *,
    anticipate: bool = False,
) -> None:
    """Move the body up or down in any frame where a foot goal would be out of its leg's range.

    Lowered where a planted foot is too far for its leg (a swinging foot that
    cannot quite reach its goal just stretches toward it), raised where any
    foot is too close for its leg to fold; when both cannot hold (a very long
    stride for short legs), reaching wins. ``only`` ``(F, 4) bool`` are the feet
    that count (default: the planted ones for reaching, all for folding).
    ``anticipate`` also starts each drop :data:`SETTLE` seconds early (a gait's
    body goes down into a landing rather than in the frame the foot lands).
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
    before = plan.body[:, 1].copy()
    lowered = np.maximum(np.minimum(before, highest), lowest)
    # Which feet are down changes from one frame to the next, so the lowering can step: a
    # foot lifting would let the body spring up in one frame. Let the body rise back over
    # SETTLE seconds instead (each frame at least as low as a linearly fading copy of the
    # frames before it; never less low than the frame needs).
    times = context.times
    if len(times) > 2:
        step = max(float(times[1] - times[0]), 1e-6)
        width = max(1, round(SETTLE / step))
        down = np.maximum(lowered - before, 0.0)
        held = down.copy()
        # (A segment shorter than SETTLE, a 40 ms flick of the pen, fades over what it has.)
        for lag in range(1, min(width, len(down) - 1) + 1):
            fading = np.r_[np.zeros(lag), down[:-lag]] * (1.0 - lag / (width + 1))
            held = np.maximum(held, fading)
            if anticipate:
                early = np.r_[down[lag:], np.zeros(lag)] * (1.0 - lag / (width + 1))
                early[0] = 0.0  # the first frame stands as planned
                held = np.maximum(held, early)
        settled = np.maximum(np.minimum(before + held, np.maximum(highest, lowest)), lowest)
        lowered = np.where(lowered < before, lowered, settled)
    plan.body[:, 1] = lowered


#: Heel-link angles (radians about the seed the solver would take) the leg smoothing tries.
HEEL_CHOICES = np.linspace(-1.2, 1.2, 17)
#: Most heel candidates the leg smoothing moves by from one frame to the next.
BAND = 3
#: Turn of a leg bone between two frames (radians) above which the leg smoothing pays
#: steeply: a bone should never turn 30 degrees in a frame.
EASY_TURN = 0.22
#: Shoulder- or hip-to-wrist distance, over the two long links' length, above which a leg is
#: near its straight-knee singularity (where its angles change fastest).
NEAR_STRAIGHT = 0.96


def _smooth_legs(context: SegmentContext, plan: MotionPlan) -> None:
    """Choose each leg's heel-link angle (cannon, metatarsus) frame by frame so that the legs
    move smoothly, and hand it to inverse kinematics (``plan.heel``, weight 1).

    Given the heel link, the two long links follow from the law of cosines, so the choice
    fixes the whole leg. Per frame the candidates are the solver's own seed (the rest
    angle tilted with the leg, folded with a lifted foot) turned by :data:`HEEL_CHOICES`;
    a candidate costs its distance from the seed, more where the knee comes near straight
    (:data:`NEAR_STRAIGHT`), and is ruled out outside the joint limits (the toes joint's
    too, for a planted foot: its toes lie at their angle to the ground, and past the joint's
    range they would stop at the limit and their tip turn on the ground); a leg whose carpus is
    locked (``plan.locked``) has the one candidate the locked leg gives. Dynamic programming
    then picks the sequence with the least total cost plus a price on how far each of the
    three bones turns from one frame to the next (steep above :data:`EASY_TURN`), so a leg
    neither flips between two solutions nor snaps straight when a foot lands.
    """
    skeleton = context.skeleton
    frames = len(plan.body)
    if frames < 2:
        return
    angles, roots = posed_angles(skeleton, plan)
    nodes = skeleton.forward(roots, angles)
    absolute = skeleton.absolute_angles(angles)
    heel_out = np.full((frames, len(LEG_NAMES)), np.nan) if plan.heel is None else plan.heel
    weight_out = (
        np.zeros((frames, len(LEG_NAMES))) if plan.heel_weight is None else plan.heel_weight
    )
    legs: list[tuple[int, np.ndarray, np.ndarray, np.ndarray]] = []
    for k, (leg_name, (base_name, chain, _, _)) in enumerate(LEG_CHAINS.items()):
        if np.any(weight_out[:, k] > 0.0):
            continue  # the plan already names this leg's heel (a sit's flat hock)
        base_i = NODE_INDEX[base_name]
        chain_i = [NODE_INDEX[n] for n in chain]
        upper, lower, heel_len = (float(skeleton.lengths[i]) for i in chain_i)
        base = nodes[:, base_i]
        base_angle = absolute[:, base_i]
        goal = _within_reach(plan.goals[:, k], base, ~plan.contacts[:, k], upper + lower + heel_len)
        plan.goals[:, k] = goal
        side = 1.0 if base_name.startswith("fore") else -1.0
        seed = skeleton.heel_seed(leg_name, base, goal, plan.toes_flex[:, k])
        heel = seed[:, None] + HEEL_CHOICES[None, :]  # (F, C)
        if plan.locked is not None and plan.locked[:, k].any():
            locked = plan.locked[:, k]
            straight = float(skeleton.rest_angles[chain_i[2]])
            _, forearm = held_leg(
                base[locked], goal[locked], (upper, lower, heel_len), straight, side
            )
            heel[locked] = (forearm + straight)[:, None]
        wrist = goal[:, None, :] - heel_len * np.stack([np.cos(heel), np.sin(heel)], axis=-1)
        first, knee = two_link(base[:, None, :], wrist, upper, lower, side)
        to_wrist = wrist - base[:, None, :]
        distance = np.hypot(to_wrist[..., 0], to_wrist[..., 1])
        shortest, longest = abs(upper - lower) + 1e-3, upper + lower - 1e-3
        second = np.arctan2(wrist[..., 1] - knee[..., 1], wrist[..., 0] - knee[..., 0])
        relative = np.stack(
            [
                wrap_angle(first - base_angle[:, None]),
                wrap_angle(second - first),
                wrap_angle(heel - second),
            ],
            axis=-1,
        )
        low = skeleton.lower[chain_i]
        high = skeleton.upper[chain_i]
        middle = (low + high) / 2.0
        relative = middle + wrap_angle(relative - middle)
        outside = np.maximum(low - relative, 0.0) + np.maximum(relative - high, 0.0)
        # The toes joint too: a planted foot's toes lie at their angle to the ground (lifted
        # ones fold by toes_flex, :func:`~kiosk.animation.animate._place_toes`), and past its
        # range they would stop at the limit and their tip turn on the ground.
        end = NODE_INDEX[LEG_CHAINS[leg_name][3]]
        toes_low, toes_high = float(skeleton.lower[end]), float(skeleton.upper[end])
        toes_middle = (toes_low + toes_high) / 2.0
        lie = skeleton.rest_absolute[end] + plan.toes_flex[:, k]
        toes = toes_middle + wrap_angle(lie[:, None] - heel - toes_middle)
        toes_out = np.maximum(toes_low - toes, 0.0) + np.maximum(toes - toes_high, 0.0)
        outside = outside.sum(axis=-1) + np.where(plan.contacts[:, k, None], toes_out, 0.0)
        straightness = np.maximum(distance / (upper + lower) - NEAR_STRAIGHT, 0.0)
        unreachable = np.maximum(distance - longest, 0.0) + np.maximum(shortest - distance, 0.0)
        cost = (
            wrap_angle(heel - seed[:, None]) ** 2
            + 400.0 * straightness**2
            + 100.0 * outside**2
            + 100.0 * (unreachable / upper) ** 2
        )
        # The first and the last frame stand as the solver would put them (the standing
        # pose is the same whatever the segment: segments chain, and a live animation's
        # first frame is the final one's).
        for f in (0, frames - 1):
            cost[f] = np.where(HEEL_CHOICES == 0.0, cost[f], np.inf)
        links = np.stack([first, second, heel], axis=-1)  # (F, C, 3) absolute
        legs.append((k, heel, cost, links))
    if legs:
        chosen = _cheapest_paths(
            np.stack([c for _, _, c, _ in legs]), np.stack([w for _, _, _, w in legs])
        )
        for (k, heel, _, _), path in zip(legs, chosen, strict=True):
            heel_out[:, k] = heel[np.arange(frames), path]
            weight_out[1:-1, k] = 1.0
    plan.heel, plan.heel_weight = heel_out, weight_out


#: A swinging foot's goal is drawn in toward its shoulder or hip beyond this share of the
#: leg's full length (never beyond :data:`SWING_REACH`): a lifted leg is not thrown straight.
SWING_EASE = 0.8
SWING_REACH = 0.92


def _within_reach(
    goal: np.ndarray, base: np.ndarray, swinging: np.ndarray, length: float
) -> np.ndarray:
    """``(F, 2)`` foot goals with the swinging ones pulled softly within :data:`SWING_REACH`
    of the leg's full ``length`` from ``base`` ``(F, 2)``."""
    out = goal.copy()
    offset = goal - base
    distance = np.hypot(offset[:, 0], offset[:, 1])
    knee, cap = SWING_EASE * length, SWING_REACH * length
    far = swinging & (distance > knee)
    eased = knee + (cap - knee) * np.tanh((distance[far] - knee) / (cap - knee))
    out[far] = base[far] + offset[far] * (eased / distance[far])[:, None]
    return out


def _cheapest_paths(cost: np.ndarray, links: np.ndarray) -> np.ndarray:
    """``(L, F)`` candidate per frame for each of ``L`` legs, minimising ``cost`` ``(L, F, C)``
    plus the price of each step's bone turns (``links`` ``(L, F, C, 3)`` absolute angles;
    see :func:`_smooth_legs`)."""
    legs, frames, count = cost.shape
    # Angles within half a turn of the middle candidate's, which is unwrapped over time, so
    # that plain differences are turns.
    reference = np.unwrap(links[:, :, count // 2, :], axis=1)
    links = reference[:, :, None, :] + wrap_angle(links - reference[:, :, None, :])
    # A step moves at most BAND candidates (0.45 rad of heel) from the last frame's.
    band = np.arange(-BAND, BAND + 1)
    before = np.arange(count)[:, None] + band[None, :]  # (C, B)
    outside = (before < 0) | (before >= count)
    before = np.clip(before, 0, count - 1)
    # Every step's price at once: (L, F - 1, C, B), in place (this is the hot part).
    turn = np.take(links[:, :-1], before.ravel(), axis=2).reshape(
        legs, frames - 1, count, before.shape[1], 3
    )
    np.subtract(links[:, 1:, :, None, :], turn, out=turn)
    np.abs(turn, out=turn)
    over = np.maximum(turn - EASY_TURN, 0.0)
    over *= over
    over *= 200.0
    turn *= turn
    turn += over
    steps = turn[..., 0] + turn[..., 1] + turn[..., 2]
    steps[:, :, outside] = np.inf
    total = cost[:, 0].copy()
    back = np.zeros((legs, frames, count), dtype=np.int64)
    columns = np.arange(count)[None, :]
    for f in range(1, frames):
        options = total[:, before] + steps[:, f - 1]  # (L, C, B)
        best = np.argmin(options, axis=2)
        back[:, f] = before[columns, best]
        total = options.min(axis=2) + cost[:, f]
    chosen = np.empty((legs, frames), dtype=np.int64)
    chosen[:, -1] = np.argmin(total, axis=1)
    for f in range(frames - 1, 0, -1):
        chosen[:, f - 1] = back[np.arange(legs), f, chosen[:, f]]
    return chosen
