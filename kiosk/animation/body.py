"""Body plans: what a species brings to the animation, as plain data, and mixes of them.

A :class:`BodyPlan` says how big the animal typically is (its standing
height in metres, which fixes the drawing's scale, and its mass), which gaits
it uses (:class:`Gait`: footfall pattern and duty factor, swing height, body
bob, spine and head motion), how stiff its back is, how it carries its head
and tail, whether its carpus locks straight in stance, and the joint limits
that differ from the skeleton's defaults. The controllers read it from
``SegmentContext.body``.

The plans themselves are data, one file per species
(``config/species/*.toml``, read by :mod:`kiosk.bodyplans` outside this
pure core); :data:`DEFAULT_BODY` is the cat the animation falls back on when
no plan is given. :func:`blend` mixes plans by weight: sizes, timings,
stiffness and carriage are weighted means; a footfall pattern (the order of
the feet) cannot be averaged, so each gait takes the pattern of the heaviest
plan that has that gait.

Pure: no file access.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from typing import Any

__all__ = ["DEFAULT_BODY", "GAIT_NAMES", "BodyPlan", "Gait", "blend"]

#: The gaits a body plan may name (``canter`` is optional: used for slow gallops).
GAIT_NAMES: tuple[str, ...] = ("walk", "trot", "canter", "gallop")


@dataclass(frozen=True)
class Gait:
    """One gait. Phases are fractions of a cycle; lengths are fractions of a leg or of H."""

    footfall: Mapping[str, float]  # phase at which each foot lands
    duty: float  # fraction of the cycle each foot is on the ground
    lift: float  # swing height, in leg lengths
    bob: float  # body dip at each footfall pair, in H
    bobs_per_cycle: int
    hop: float = 0.0  # body rise in the suspension, in H
    pitch_swing: float = 0.0  # radians
    spine_swing: float = 0.0  # radians per spine joint, for a fully flexible back
    head_nod: float = 0.03  # radians
    tail_sway: float = 0.08  # radians per tail joint
    toes_flex: float = 0.9  # radians the toes fold while the foot swings
    min_period: float = 0.3  # seconds: a cycle is never faster than this
    preferred_stride: float = 1.0  # leg lengths per cycle (when no body scale is known)
    lead: str = "fore_near"  # the foot a doodle's foothold is for
    touches_per_cycle: int = 1  # 2: the footholds alternate between the two fore feet
    stride_scale: float = 1.0  # stride length over dynamic similarity's prediction
    reach: float = 0.5  # largest fore-aft reach of a foot from its hip, in leg lengths
    retraction: float = 0.0  # how far a swinging foot reaches past its path, in leg lengths
    anchor_shift: float = 0.6  # largest move of a landing onto a doodle's foothold, in strides
    # Duty factor falls as speed rises: ``duty`` holds at Froude number ``duty_froude``, and
    # changes by ``duty_per_decade`` for every tenfold Froude number, within
    # ``duty_min``..``duty_max`` (:meth:`duty_at`).
    duty_froude: float = 0.0  # 0: the duty factor does not follow speed
    duty_per_decade: float = 0.0
    duty_min: float = 0.05
    duty_max: float = 0.95

    def duty_at(self, froude: float) -> float:
        """The duty factor at Froude number ``froude`` (see the fields above)."""
        if self.duty_froude <= 0.0 or self.duty_per_decade == 0.0 or not froude > 0.0:
            return self.duty
        duty = self.duty + self.duty_per_decade * math.log10(froude / self.duty_froude)
        return min(max(duty, self.duty_min), self.duty_max)


@dataclass(frozen=True)
class BodyPlan:
    """A species (or a mix of species) as the animation needs it.

    ``species`` is the species' name (``cat``); ``form`` the drawn form it
    was sized for (``kitten``); ``mix`` the weights of a blend (one entry for
    a pure plan). ``spine_stiffness`` 0..1 scales every gait's spine motion
    by ``1 - spine_stiffness``. ``head_carriage`` (radians, negative raises
    the head) turns the neck in every gait; ``head_steadiness`` 0..1 is how
    much of the body's pitch the head cancels. ``tail_carriage`` (radians,
    negative lifts it) turns the tail base in moving gaits; ``tail_sway``
    scales the gaits' tail motion. ``carpus_locked`` 0..1: at 0.5 or more the
    carpus (fore wrist) stays straight while the foot is planted.
    ``canter_below_froude``: a gallop slower than this Froude number is
    played as the plan's ``canter`` (0: never). ``trot_above_froude``: a walk
    faster than this is played as the trot, and ``gallop_above_froude``: a
    trot faster than this as the gallop (0: never). No animal walks above
    Froude number 1, where the body vaulting over a straight leg would leave
    the ground (Alexander 1989), and quadrupeds change from trot to gallop by
    about 2.5 (Alexander & Jayes 1983): a walk flicked faster than a walk can
    go, which no leg could carry, runs instead. Horses change from walk to trot
    at Froude number 0.35 whatever their size (Griffin et al. 2004), so a
    horse's file says 0.35: a walk drawn faster than a horse walks is trotted
    as a horse, walked as a cat. ``joint_limits`` maps a joint
    key of :mod:`kiosk.animation.skeleton` (``fore_toe``, ``spine_1``, ...)
    to a (low, high) range in degrees about the rest angle.
    """

    species: str
    form: str
    standing_height_m: float
    mass_kg: float
    gaits: Mapping[str, Gait]
    spine_stiffness: float = 0.0
    head_carriage: float = 0.0
    head_steadiness: float = 0.6
    tail_carriage: float = 0.0
    tail_sway: float = 1.0
    carpus_locked: float = 0.0
    canter_below_froude: float = 0.0
    trot_above_froude: float = 1.0
    gallop_above_froude: float = 2.5
    joint_limits: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    mix: Mapping[str, float] = field(default_factory=dict)

    def gait(self, name: str) -> Gait:
        """The plan's ``name`` gait (a canter falls back on the gallop)."""
        if name in self.gaits:
            return self.gaits[name]
        if name == "canter":
            return self.gaits["gallop"]
        raise KeyError(f"the {self.species} body plan has no {name!r} gait")

    @property
    def label(self) -> str:
        """``cat``, ``kitten`` (a form), or ``30% cat, 70% horse`` for a mix."""
        if len(self.mix) > 1:
            return ", ".join(f"{round(100 * w)}% {n}" for n, w in self.mix.items())
        return self.form

    @property
    def locks_carpus(self) -> bool:
        return self.carpus_locked >= 0.5


_CAT_WALK = Gait(
    footfall={"rear_near": 0.0, "fore_near": 0.25, "rear_far": 0.5, "fore_far": 0.75},
    duty=0.65,
    duty_froude=0.12,
    duty_per_decade=-0.12,
    duty_min=0.55,
    duty_max=0.75,
    lift=0.10,
    bob=0.012,
    bobs_per_cycle=2,
    head_nod=0.04,
    tail_sway=0.07,
    toes_flex=0.8,
    min_period=0.3,
    preferred_stride=0.9,
    reach=0.7,
)
_CAT_TROT = Gait(
    footfall={"fore_near": 0.0, "rear_far": 0.0, "fore_far": 0.5, "rear_near": 0.5},
    duty=0.5,
    duty_froude=0.3,
    duty_per_decade=-0.12,
    duty_min=0.36,
    duty_max=0.5,
    lift=0.14,
    bob=0.015,
    bobs_per_cycle=2,
    head_nod=0.03,
    tail_sway=0.06,
    toes_flex=1.0,
    min_period=0.2,
    preferred_stride=1.1,
    reach=0.7,
    touches_per_cycle=2,
)
_CAT_GALLOP = Gait(
    footfall={"rear_near": 0.0, "rear_far": 0.1, "fore_far": 0.4, "fore_near": 0.5},
    duty=0.3,
    duty_froude=1.0,
    duty_per_decade=-0.1,
    duty_min=0.2,
    duty_max=0.4,
    lift=0.2,
    bob=0.0,
    bobs_per_cycle=1,
    hop=0.05,
    pitch_swing=0.06,
    spine_swing=0.17,
    head_nod=0.0,
    tail_sway=0.1,
    toes_flex=1.1,
    min_period=0.2,
    preferred_stride=1.8,
    stride_scale=1.3,
    reach=0.8,
    retraction=0.25,
    anchor_shift=0.12,
    touches_per_cycle=2,
)

#: A cat at 0.30 m: what the animation assumes when no body plan is given.
DEFAULT_BODY = BodyPlan(
    species="cat",
    form="cat",
    standing_height_m=0.30,
    mass_kg=4.0,
    gaits={"walk": _CAT_WALK, "trot": _CAT_TROT, "gallop": _CAT_GALLOP},
    head_steadiness=0.7,
    tail_carriage=-0.12,
    mix={"cat": 1.0},
)


def _mean(values: Sequence[float], weights: Sequence[float]) -> float:
    total = sum(weights)
    return sum(v * w for v, w in zip(values, weights, strict=True)) / total


def _blend_gaits(gaits: Sequence[Gait], weights: Sequence[float]) -> Gait:
    heaviest = gaits[max(range(len(gaits)), key=lambda i: weights[i])]
    numeric: dict[str, Any] = {}
    for f in fields(Gait):
        value = getattr(heaviest, f.name)
        if isinstance(value, float) and not isinstance(value, bool):
            numeric[f.name] = _mean([float(getattr(g, f.name)) for g in gaits], weights)
    return replace(heaviest, **numeric)


def blend(plans: Sequence[tuple[BodyPlan, float]]) -> BodyPlan:
    """The weighted mix of ``plans`` (weights > 0, normalised here; see the module docstring).

    Raises ``ValueError`` for no plans or a weight that is not positive.
    """
    if not plans:
        raise ValueError("a mix needs at least one body plan")
    if any(not (w > 0.0) for _, w in plans):
        raise ValueError("mix weights must be positive")
    total = sum(w for _, w in plans)
    weights = [w / total for _, w in plans]
    bodies = [p for p, _ in plans]
    if len(bodies) == 1:
        return replace(bodies[0], mix={bodies[0].form: 1.0})
    gaits: dict[str, Gait] = {}
    for name in GAIT_NAMES:
        with_gait = [
            (b.gaits[name], w) for b, w in zip(bodies, weights, strict=True) if name in b.gaits
        ]
        if with_gait:
            gaits[name] = _blend_gaits([g for g, _ in with_gait], [w for _, w in with_gait])
    limits: dict[str, tuple[float, float]] = {}
    for key in {k for b in bodies for k in b.joint_limits}:
        having = [
            (b.joint_limits[key], w)
            for b, w in zip(bodies, weights, strict=True)
            if key in b.joint_limits
        ]
        share = sum(w for _, w in having)
        if share >= 0.5:
            limits[key] = (
                _mean([r[0] for r, _ in having], [w for _, w in having]),
                _mean([r[1] for r, _ in having], [w for _, w in having]),
            )
    heaviest = bodies[max(range(len(bodies)), key=lambda i: weights[i])]
    mix: dict[str, float] = {}
    for body, weight in zip(bodies, weights, strict=True):
        mix[body.form] = mix.get(body.form, 0.0) + weight

    def mean_of(name: str) -> float:
        return _mean([float(getattr(b, name)) for b in bodies], weights)

    return BodyPlan(
        species=heaviest.species,
        form=heaviest.form,
        standing_height_m=mean_of("standing_height_m"),
        mass_kg=mean_of("mass_kg"),
        gaits=gaits,
        spine_stiffness=mean_of("spine_stiffness"),
        head_carriage=mean_of("head_carriage"),
        head_steadiness=mean_of("head_steadiness"),
        tail_carriage=mean_of("tail_carriage"),
        tail_sway=mean_of("tail_sway"),
        carpus_locked=mean_of("carpus_locked"),
        canter_below_froude=mean_of("canter_below_froude"),
        trot_above_froude=mean_of("trot_above_froude"),
        gallop_above_froude=mean_of("gallop_above_froude"),
        joint_limits=limits,
        mix=mix,
    )
