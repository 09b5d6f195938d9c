"""Motion-quality measures (issue 11) on generated drawings of every body plan.

Shared by ``tests/animation/test_quality.py`` and ``benchmarks/animation_quality.py``.

Bodies: generated drawings (:mod:`tests.sketch.synthetic`) of a kitten, a
cat, a dachshund, a horse, long front legs, a long-legged animal, a cat
facing left and a cat drawn in a walking pose, turned into a
:class:`~kiosk.sketch.model.Character` from their true joints (no
recogniser). Each has the typical standing height of its kind, so the
animation runs at the animal's scale.

Doodles: drawn by :class:`tests.doodle.synthetic.DoodleBuilder` at the
body's size and read by the real interpreter, so segment seams are the
interpreter's.

Measures (H: standing height; 60 fps):

- :func:`smoothness`: the largest turn of any bone between two frames (in
  3-D: a turn round swings bones about the vertical axis), and the largest
  move of any joint relative to the root, in H;
- :func:`sit_measures`: the seated pose at the end of the sit, and :func:`sit_torso_range`
  the torso pitch it should have (30-70 degrees, or nearly the steepest the body's straight
  forelegs allow, :func:`steepest_sit`);
- :func:`flight_gravity`: the gravity the root's flight implies, in m/s^2;
- :func:`gallop_measures`: a gallop's stride in hip heights and its spine flexion;
- :func:`stance_share`: how much of the stance planted legs keep 0.85 of their length;
- :func:`landing_measures`: how the forefeet take each jump's landing (the bones' turn about
  the touch-down, how many frames the body goes on down, how sharply its fall stops);
- :func:`turn_measures`: how long a turn round takes;
- :func:`end_on_width`: how wide the drawn torso is, over its depth, when the animal faces the
  viewer half-way through a turn round (a card seen edge-on would be 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from kiosk.animation import animate
from kiosk.animation.body import BodyPlan
from kiosk.animation.model import Animation
from kiosk.animation.skeleton import NODE_INDEX, NODE_NAMES, Skeleton
from kiosk.bodyplans import body_for
from kiosk.doodle.interpret import interpret
from kiosk.doodle.model import Segment
from kiosk.sketch.model import BONES, JOINT_INDEX, LEG_NAMES, Character
from tests.doodle.synthetic import DoodleBuilder
from tests.sketch.synthetic import PRESETS, make_drawing

__all__ = [
    "BODIES",
    "MOTIONS",
    "Body",
    "body",
    "doodle_segments",
    "end_on_width",
    "flight_gravity",
    "gallop_measures",
    "landing_measures",
    "played",
    "sit_measures",
    "sit_torso_range",
    "smoothness",
    "stance_share",
    "steepest_sit",
    "turn_measures",
]


@dataclass(frozen=True)
class Body:
    """A generated drawing: preset, ``make_drawing`` options, body plan (species or form)."""

    preset: str
    facing: str = "right"
    lean: float = 0.0
    plan: str = "cat"
    seed: int = 7


BODIES: dict[str, Body] = {
    "kitten": Body("kitten", plan="kitten"),
    "cat": Body("cat"),
    "dachshund": Body("dachshund", plan="dachshund"),
    "horse": Body("horse", plan="horse"),
    "long_front": Body("long_front"),
    "long_legged": Body("long_legged", plan="dog"),
    "cat_left": Body("cat", facing="left"),
    "cat_walking": Body("cat", lean=14.0),
}

#: The doodles measured, one motion (or a pair) each.
MOTIONS: tuple[str, ...] = ("walk", "trot", "gallop", "jump", "sit", "turn", "sequence")


@cache
def body(name: str) -> Character:
    """The :class:`Character` of the generated drawing ``name`` (true joints, no recogniser)."""
    spec = BODIES[name]
    from dataclasses import replace

    proportions = replace(PRESETS[spec.preset], lean=spec.lean)
    drawing = make_drawing(
        np.random.default_rng(spec.seed),
        proportions,
        facing=spec.facing,
        offset=(900.0, 600.0),
        scale=0.8,
    )
    parts = drawing.parts
    toes = [drawing.strokes[parts[p]].points[:, 1].max() for p in ("fore_toes", "rear_toes")]
    ground_y = float(max(toes))
    torso_top = float(drawing.strokes[parts["torso"]].points[:, 1].min())
    joints = drawing.joints
    root, spine_3 = joints[JOINT_INDEX["root"]], joints[JOINT_INDEX["spine_3"]]
    return Character(
        strokes=list(drawing.strokes),
        parts=dict(parts),
        annotations={},
        facing="right" if spec.facing == "right" else "left",
        joints=joints,
        ends=drawing.ends,
        ground_y=ground_y,
        standing_height=ground_y - torso_top,
        torso_length=float(np.linalg.norm(spine_3 - root)),
        bones=list(BONES),
    )


def body_plan(name: str) -> BodyPlan:
    """The species body plan body ``name`` is played with."""
    return body_for(BODIES[name].plan)


def metres_per_pixel(name: str) -> float:
    """The scale of body ``name``: its plan's typical standing height over the drawn one."""
    return body_plan(name).standing_height_m / body(name).standing_height


def _builder(character: Character, heading: float = 0.0) -> DoodleBuilder:
    h = character.standing_height
    facing = character.direction if heading == 0.0 else heading
    centre = (character.joint("root")[0] + character.joint("spine_3")[0]) / 2.0
    return DoodleBuilder(
        x=float(centre),
        heading=facing,
        ground_y=character.ground_y,
        standing_height=h,
        speed=2.2 * h,
        jitter=0.5,
        seed=3,
    )


def doodle_segments(motion: str, character: Character) -> list[Segment]:
    """The segments the interpreter reads from a doodle of ``motion`` drawn for ``character``."""
    h = character.standing_height
    t = character.torso_length
    b = _builder(character)
    if motion == "walk":
        b.walk(steps=3, stride=0.9 * h, base=0.3, lift=0.3)
    elif motion == "trot":
        b.trot(steps=4, stride=0.75 * t)
    elif motion == "gallop":
        b.speed = 4.0 * h
        b.gallop(steps=3, stride=1.8 * t, lift=0.5)
    elif motion == "jump":
        b.jump(length=1.6 * h, apex=1.5)
        b.stand(0.5)
    elif motion == "sit":
        b.walk(steps=1, stride=0.9 * h)
        b.sit(size=0.25)
        b.stand(0.6)
    elif motion == "turn":
        b.walk(steps=2, stride=0.9 * h)
        b.heading = -b.heading
        b.walk(steps=2, stride=0.9 * h)
    elif motion == "sequence":
        b.walk(steps=2, stride=0.9 * h)
        b.trot(steps=2, stride=0.75 * t)
        b.jump(length=1.4 * h, apex=1.4)
        b.heading = -b.heading
        b.walk(steps=2, stride=0.9 * h)
        b.sit(size=0.25)
    else:
        raise ValueError(motion)
    return interpret(b.build().strokes, character)


@cache
def played(motion: str, name: str, fps: float = 60.0) -> tuple[Animation, tuple[Segment, ...]]:
    """The animation of ``motion``'s doodle played by body ``name``, and its segments."""
    character = body(name)
    segments = doodle_segments(motion, character)
    animation = animate(
        character,
        segments,
        fps=fps,
        metres_per_pixel=metres_per_pixel(name),
        body=body_plan(name),
    )
    return animation, tuple(segments)


def _nodes(animation: Animation) -> np.ndarray:
    return np.array([np.vstack([p.joints, p.ends]) for p in animation.frames])


def _yaw(animation: Animation) -> np.ndarray:
    """``(F,)`` radians the animal is turned from facing +x (0) toward facing -x (pi)."""
    out = []
    for pose in animation.frames:
        yaw = getattr(pose, "yaw", None)
        out.append(float(yaw) if yaw is not None else (0.0 if pose.direction >= 0 else np.pi))
    return np.array(out)


def bone_directions(animation: Animation, character: Character) -> np.ndarray:
    """``(F, B, 3)`` unit directions of every bone in 3-D (x, y, depth).

    From the poses' canonical angles and their yaw: a bone at canonical angle
    ``a`` points along ``(cos a cos yaw, sin a, cos a sin yaw)``.
    """
    skeleton = Skeleton.from_character(character)
    angles = np.array([p.angles for p in animation.frames])
    absolute = skeleton.absolute_angles(angles)
    yaw = _yaw(animation)[:, None]
    real = np.array([i for i, name in enumerate(NODE_NAMES) if skeleton.lengths[i] > 1e-6])
    real = real[real != NODE_INDEX["root"]]
    a = absolute[:, real]
    return np.stack([np.cos(a) * np.cos(yaw), np.sin(a), np.cos(a) * np.sin(yaw)], axis=-1)


def smoothness(animation: Animation, character: Character) -> tuple[float, float]:
    """(largest bone turn between two frames in degrees, largest joint step relative to the
    root in H)."""
    if len(animation.frames) < 2:
        return 0.0, 0.0
    directions = bone_directions(animation, character)
    dots = np.clip(np.sum(directions[1:] * directions[:-1], axis=-1), -1.0, 1.0)
    turn = float(np.degrees(np.arccos(dots)).max())
    nodes = _nodes(animation)
    relative = nodes - nodes[:, NODE_INDEX["root"]][:, None]
    step = np.linalg.norm(np.diff(relative, axis=0), axis=-1).max()
    return turn, float(step / character.standing_height)


def gallop_measures(
    animation: Animation, character: Character, segments: tuple[Segment, ...]
) -> tuple[float, float]:
    """(stride in hip heights, spine flexion in degrees) of the first gallop.

    The stride is the gallop's mean speed over its stride frequency (one over the median
    time between a foot's lift-offs); the flexion is the range, over the gallop's middle
    half, of the angle between the first and the last spine bone.
    """
    index = next(i for i, s in enumerate(segments) if s.type == "gallop")
    frames = [f for f in animation.frames if f.segment == index]
    times = np.array([f.t for f in frames])
    contacts = np.array([[f.contacts[leg] for leg in LEG_NAMES] for f in frames])
    lifts = [times[1:][contacts[:-1, k] & ~contacts[1:, k]] for k in range(len(LEG_NAMES))]
    intervals = np.concatenate([np.diff(t) for t in lifts if len(t) >= 2] or [np.array([])])
    segment = segments[index]
    hip = character.ground_y - character.joint("rear_near_hip")[1]
    stride = math.nan
    if len(intervals):
        speed = abs(segment.x_end - segment.x_start) / max(segment.duration, 1e-9)
        stride = float(speed * np.median(intervals) / hip)
    nodes = np.array([np.vstack([f.joints, f.ends]) for f in frames])
    bones = []
    for a, b in (("root", "spine_1"), ("spine_2", "spine_3")):
        d = nodes[:, NODE_INDEX[b]] - nodes[:, NODE_INDEX[a]]
        bones.append(np.arctan2(d[:, 1], d[:, 0]))
    flex = np.degrees(np.unwrap(bones[1] - bones[0]))
    middle = flex[len(flex) // 4 : max(len(flex) // 4 + 1, 3 * len(flex) // 4)]
    return stride, float(np.ptp(middle))


def stance_share(animation: Animation, character: Character) -> float:
    """Share of stance frames (feet planted, seen side-on) whose leg, shoulder or hip to
    toe, is at least 0.85 of its drawn length."""
    ratios = []
    for k, leg in enumerate(LEG_NAMES):
        girdle = f"{leg}_shoulder" if k < 2 else f"{leg}_hip"
        base, toe = NODE_INDEX[girdle], NODE_INDEX[f"{leg}_toe"]
        drawn = np.linalg.norm(character.joint(f"{leg}_toe") - character.joint(girdle))
        for pose in animation.frames:
            if pose.contacts[leg] and abs(np.cos(pose.yaw)) > 0.999:
                nodes = np.vstack([pose.joints, pose.ends])
                ratios.append(np.linalg.norm(nodes[toe] - nodes[base]) / drawn)
    return float(np.mean(np.array(ratios) >= 0.85)) if ratios else math.nan


@dataclass(frozen=True)
class SitMeasures:
    pelvis: float  # hip height over its standing height
    hocks: float  # highest hock above the ground, in H
    torso: float  # degrees, nose up
    forefeet_planted: bool
    seated_to_end: bool  # the seated pose holds until the sit's end (or the doodle's)


def sit_measures(
    animation: Animation, character: Character, segments: tuple[Segment, ...]
) -> SitMeasures:
    """The seated pose of the first sit, from the end of its sit-down (0.7 s at most) until
    the next motion starts (stands after a sit keep sitting) or the doodle ends."""
    index = next(i for i, s in enumerate(segments) if s.type == "sit")
    until = index + 1
    while until < len(segments) and segments[until].type in ("stand", "sit"):
        until += 1
    start = segments[index].t_start - segments[0].t_start
    down = min(0.7, 0.45 * segments[index].duration) + 1e-6
    ground = character.ground_y
    rest_hip = ground - character.joint("rear_near_hip")[1]

    def measure(f: int) -> tuple[float, float, float, bool]:
        pose = animation.frames[f]
        j = pose.joints
        pelvis = max(ground - j[JOINT_INDEX[f"rear_{s}_hip"], 1] for s in ("near", "far"))
        hocks = max(ground - j[JOINT_INDEX[f"rear_{s}_hock"], 1] for s in ("near", "far"))
        body = j[JOINT_INDEX["spine_3"]] - j[JOINT_INDEX["root"]]
        torso = float(np.degrees(np.arctan2(-body[1], abs(body[0]))))
        planted = all(pose.contacts[leg] for leg in LEG_NAMES[:2])
        return float(pelvis / rest_hip), float(hocks / character.standing_height), torso, planted

    hold = [
        f
        for f, p in enumerate(animation.frames)
        if index <= p.segment < until and p.t >= start + max(down, 0.3)
    ]
    values = [measure(f) for f in hold]
    pelvis = max(v[0] for v in values)
    hocks = max(v[1] for v in values)
    return SitMeasures(
        pelvis=pelvis,
        hocks=hocks,
        torso=float(np.median([v[2] for v in values])),
        forefeet_planted=all(v[3] for v in values),
        seated_to_end=bool(
            pelvis <= 0.35
            and hocks <= 0.15
            and (until < len(segments) or hold[-1] == len(animation.frames) - 1)
        ),
    )


def steepest_sit(character: Character) -> float:
    """The steepest torso pitch (degrees, root to withers) a sit can have with the forefeet
    planted, the forelegs straight and the hips on the ground: the withers at most a fore leg
    (plus the shoulder's depth below them) above the ground, the root at least its height
    above the hips. A long body on short legs (a dachshund drawing: a 2.1 H torso on
    forelegs of 0.49 H) cannot sit steeper than about 13 degrees."""
    skeleton = Skeleton.from_character(character)
    chord = float(np.hypot(*(skeleton.node("spine_3") - skeleton.node("root"))))
    withers = skeleton.leg_length("fore_near") + float(
        skeleton.node("fore_near_shoulder")[1] - skeleton.node("spine_3")[1]
    )
    root = float(skeleton.node("rear_near_hip")[1] - skeleton.node("root")[1])
    return float(np.degrees(np.arcsin(np.clip((withers - root) / chord, -1.0, 1.0))))


def sit_torso_range(character: Character) -> tuple[float, float]:
    """The torso pitch (degrees) a sit should hold: 30 to 70, the chest well up; a body whose
    straight forelegs cannot lift it to 30 (:func:`steepest_sit`) at least 0.8 of what they
    allow."""
    return min(30.0, 0.8 * steepest_sit(character)), 70.0


def flight_gravity(animation: Animation, segments: tuple[Segment, ...], mpp: float) -> list[float]:
    """Gravity in m/s^2 implied by each jump's flight (no foot down) of the root: a parabola
    fit."""
    contacts = np.array([[p.contacts[leg] for leg in LEG_NAMES] for p in animation.frames])
    jumping = np.array([segments[p.segment].type == "jump" for p in animation.frames])
    flying = ~contacts.any(axis=1) & jumping
    times = np.array([p.t for p in animation.frames])
    root_y = np.array([p.joints[JOINT_INDEX["root"], 1] for p in animation.frames])
    out = []
    padded = np.r_[False, flying, False].astype(int)
    edges = np.flatnonzero(np.diff(padded))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        if b - a < 5:
            continue
        fit = np.polyfit(times[a:b], root_y[a:b], 2)
        out.append(float(2.0 * fit[0] * mpp))
    return out


@dataclass(frozen=True)
class LandingMeasures:
    turn: float  # largest bone turn (degrees) from 3 frames before the touch-down to 6 after
    falling: int  # frames the body centre goes on down, from the last frame in the air
    sharpest: float  # largest loss of the centre's fall per frame in one frame, over its first


def landing_measures(
    animation: Animation, character: Character, segments: tuple[Segment, ...]
) -> list[LandingMeasures]:
    """For each jump's landing (the first frame with a foot down after a flight of 5 frames or
    more): the bones' turn about it and how the body centre's fall stops. The centre (mid
    root to withers) still falling counts while it moves down more than a tenth of what it did
    in the step into the touch-down frame; ``sharpest`` 1 is a fall stopped dead."""
    contacts = np.array([[p.contacts[leg] for leg in LEG_NAMES] for p in animation.frames])
    jumping = np.array([segments[p.segment].type == "jump" for p in animation.frames])
    flying = ~contacts.any(axis=1) & jumping
    joints = np.array([p.joints for p in animation.frames])
    centre = (joints[:, JOINT_INDEX["root"], 1] + joints[:, JOINT_INDEX["spine_3"], 1]) / 2.0
    directions = bone_directions(animation, character)
    dots = np.clip(np.sum(directions[1:] * directions[:-1], axis=-1), -1.0, 1.0)
    turns = np.degrees(np.arccos(dots)).max(axis=1)  # (F - 1,) into frame f + 1
    out = []
    padded = np.r_[False, flying, False].astype(int)
    edges = np.flatnonzero(np.diff(padded))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        if b - a < 5 or b >= len(centre):
            continue
        steps = np.diff(centre[b - 1 : b + 12])
        first = max(float(steps[0]), 1e-9)
        falling = 0
        while falling < len(steps) and steps[falling] > 0.1 * first:
            falling += 1
        losses = -np.diff(steps[: max(falling, 1) + 1])
        out.append(
            LandingMeasures(
                turn=float(turns[max(b - 4, 0) : b + 6].max()),
                falling=falling,
                sharpest=float(max(losses.max(initial=0.0), 0.0) / first),
            )
        )
    return out


def turn_measures(animation: Animation) -> tuple[float, float]:
    """(seconds the longest turn round takes, largest yaw step in degrees per frame)."""
    yaw = _yaw(animation)
    times = np.array([p.t for p in animation.frames])
    turning = (yaw > 1e-6) & (yaw < np.pi - 1e-6)
    padded = np.r_[False, turning, False].astype(int)
    edges = np.flatnonzero(np.diff(padded))
    longest = 0.0
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        start = max(a - 1, 0)
        end = min(b, len(times) - 1)
        longest = max(longest, float(times[end] - times[start]))
    step = float(np.degrees(np.abs(np.diff(yaw))).max(initial=0.0))
    flips = np.flatnonzero(np.abs(np.diff(yaw)) > np.radians(90))
    if len(flips):
        longest = 0.0 if longest == 0.0 else longest
    return longest, step


def end_on_width(animation: Animation, character: Character) -> float | None:
    """Width over depth of the drawn torso in the frame nearest to facing the viewer during a
    turn round (``None``: no turn)."""
    from kiosk.animation.skinning import Skin

    yaw = _yaw(animation)
    if not ((yaw > 0.1) & (yaw < np.pi - 0.1)).any():
        return None
    skin = Skin(character)
    torso = next(i for i, layer in enumerate(skin.layers) if layer.part == "torso")
    pose = animation.frames[int(np.argmin(np.abs(yaw - np.pi / 2)))]
    width, depth = np.ptp(skin.deform(pose)[torso], axis=0)
    return float(width / max(depth, 1e-9))
