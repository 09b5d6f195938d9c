"""Animals with joints placed by hand, drawn with noise: a truth independent of the recogniser.

:mod:`tests.sketch.synthetic` builds its true joints with the same rules the
recogniser uses (axes crossing, box ends), so scoring against it can only
tell whether the two agree. Here, as in ``tests/characters.py``, every joint
of a few animals (a cat, a dachshund, a horse, a round kitten, a long-legged
animal with a sloping back and its tail up) was placed by eye on a 1000 x 800
sheet (y down, ground at y = 800), following the contract's definitions:
``root`` and ``spine_3`` on the torso axis where the rear and fore legs
meet it, ``hip`` and ``shoulder`` where the upper-leg strokes start at the
belly, ``neck`` and ``tail_1`` where those strokes leave the body, ``*_toe``
between heel and toes. Only ``spine_1``/``spine_2`` and ``tail_2..4`` are
computed, since the contract defines them as fixed fractions.

:func:`make_hand_drawn` draws one animal's twelve strokes along those links
(lines for the links, ellipses for the body and head) with a wobble, in a
random order and direction, scaled, moved, tilted a little and mirrored at
random, and returns the strokes with the hand-placed joints moved the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kiosk.sketch.model import JOINT_NAMES, PART_NAMES
from kiosk.strokes import Stroke

__all__ = ["ANIMALS", "HandAnimal", "HandDrawing", "make_hand_drawn"]

Point = tuple[float, float]


@dataclass(frozen=True)
class HandAnimal:
    """One animal placed by hand: joints, link ends, body and head ellipses (pixels)."""

    joints: dict[str, Point]  # near-side joints, without spine_1/2 and tail_2..4
    torso: tuple[Point, Point, float]  # rear end, front end, half width
    head_end: Point
    head_half_width: float
    tail_end: Point
    fore_toes_end: Point
    rear_toes_end: Point


ANIMALS: dict[str, HandAnimal] = {
    "cat": HandAnimal(
        joints={
            "root": (516, 560),
            "spine_3": (776, 560),
            "neck": (815, 540),
            "head": (860, 470),
            "tail_1": (478, 545),
            "fore_near_shoulder": (775, 598),
            "fore_near_elbow": (772, 690),
            "fore_near_wrist": (770, 760),
            "fore_near_toe": (775, 795),
            "rear_near_hip": (525, 598),
            "rear_near_knee": (545, 680),
            "rear_near_hock": (515, 750),
            "rear_near_toe": (520, 795),
        },
        torso=((470, 560), (830, 560), 50),
        head_end=(950, 490),
        head_half_width=25,
        tail_end=(360, 450),
        fore_toes_end=(815, 800),
        rear_toes_end=(560, 800),
    ),
    "dachshund": HandAnimal(
        joints={
            "root": (463, 640),
            "spine_3": (733, 640),
            "neck": (790, 627),
            "head": (830, 580),
            "tail_1": (405, 632),
            "fore_near_shoulder": (730, 670),
            "fore_near_elbow": (725, 715),
            "fore_near_wrist": (728, 760),
            "fore_near_toe": (732, 792),
            "rear_near_hip": (470, 670),
            "rear_near_knee": (480, 715),
            "rear_near_hock": (470, 760),
            "rear_near_toe": (475, 792),
        },
        torso=((400, 640), (800, 640), 40),
        head_end=(910, 600),
        head_half_width=22,
        tail_end=(300, 590),
        fore_toes_end=(765, 800),
        rear_toes_end=(505, 800),
    ),
    "horse": HandAnimal(
        joints={
            "root": (463, 450),
            "spine_3": (728, 450),
            "neck": (775, 428),
            "head": (840, 300),
            "tail_1": (415, 440),
            "fore_near_shoulder": (730, 490),
            "fore_near_elbow": (735, 600),
            "fore_near_wrist": (730, 700),
            "fore_near_toe": (735, 790),
            "rear_near_hip": (470, 490),
            "rear_near_knee": (490, 600),
            "rear_near_hock": (460, 700),
            "rear_near_toe": (465, 790),
        },
        torso=((410, 450), (790, 450), 55),
        head_end=(900, 390),
        head_half_width=20,
        tail_end=(360, 540),
        fore_toes_end=(762, 800),
        rear_toes_end=(492, 800),
    ),
    "kitten": HandAnimal(
        joints={
            "root": (529, 580),
            "spine_3": (664, 580),
            "neck": (695, 532),
            "head": (715, 490),
            "tail_1": (495, 560),
            "fore_near_shoulder": (660, 660),
            "fore_near_elbow": (657, 720),
            "fore_near_wrist": (660, 765),
            "fore_near_toe": (663, 793),
            "rear_near_hip": (540, 660),
            "rear_near_knee": (548, 720),
            "rear_near_hock": (538, 765),
            "rear_near_toe": (542, 793),
        },
        torso=((490, 580), (710, 580), 95),
        head_end=(800, 510),
        head_half_width=38,
        tail_end=(420, 470),
        fore_toes_end=(695, 800),
        rear_toes_end=(575, 800),
    ),
    "long_front_tail_up": HandAnimal(
        joints={
            "root": (489, 546),
            "spine_3": (743, 484),
            "neck": (785, 458),
            "head": (830, 390),
            "tail_1": (440, 545),
            "fore_near_shoulder": (745, 516),
            "fore_near_elbow": (748, 640),
            "fore_near_wrist": (748, 740),
            "fore_near_toe": (752, 793),
            "rear_near_hip": (497, 578),
            "rear_near_knee": (515, 650),
            "rear_near_hock": (495, 730),
            "rear_near_toe": (500, 793),
        },
        torso=((430, 560), (800, 470), 45),
        head_end=(910, 405),
        head_half_width=22,
        tail_end=(430, 420),
        fore_toes_end=(785, 800),
        rear_toes_end=(530, 800),
    ),
}


@dataclass(eq=False)
class HandDrawing:
    """A drawing of a hand-placed animal and its hand-placed joints, placed alike."""

    strokes: list[Stroke]
    parts: dict[str, int]
    facing: str
    joints: np.ndarray  # (26, 2) float, JOINT_NAMES order
    torso_length: float  # root to spine_3, after scaling
    animal: str


def _all_joints(animal: HandAnimal) -> np.ndarray:
    """``(26, 2) float``: the hand-placed joints, with the contract's fixed fractions added."""
    named = {name: np.array(value, dtype=float) for name, value in animal.joints.items()}
    root, spine_3 = named["root"], named["spine_3"]
    named["spine_1"] = root + (spine_3 - root) / 3.0
    named["spine_2"] = root + (spine_3 - root) * 2.0 / 3.0
    tail_1, tail_end = named["tail_1"], np.array(animal.tail_end, dtype=float)
    for name, fraction in (("tail_2", 0.25), ("tail_3", 0.5), ("tail_4", 0.75)):
        named[name] = tail_1 + fraction * (tail_end - tail_1)
    for name in list(named):
        if "_near_" in name:
            named[name.replace("_near_", "_far_")] = named[name]
    return np.array([named[name] for name in JOINT_NAMES])


def _wobbly_line(a: np.ndarray, b: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    length = float(np.linalg.norm(b - a))
    count = max(10, int(length / 3.0))
    t = np.linspace(0.0, 1.0, count)
    direction = (b - a) / max(length, 1e-9)
    normal = np.array([-direction[1], direction[0]])
    bow = rng.uniform(-0.04, 0.04) * length * 4.0 * t * (1.0 - t)
    # The pen starts and stops a little off the joint, as a hand does.
    start, stop = rng.normal(0.0, 0.015 * length + 1.0, (2, 2))
    points = a + start + np.outer(t, (b + stop) - (a + start)) + np.outer(bow, normal)
    return points + rng.normal(0.0, 1.2, points.shape)


def _wobbly_ellipse(
    a: np.ndarray, b: np.ndarray, half_width: float, rng: np.random.Generator
) -> np.ndarray:
    length = float(np.linalg.norm(b - a))
    direction = (b - a) / max(length, 1e-9)
    normal = np.array([-direction[1], direction[0]])
    count = max(40, int(np.pi * (length + 2 * half_width) / 4.0))
    angle = rng.uniform(0, 2 * np.pi) + np.linspace(0, 2 * np.pi * rng.uniform(1.0, 1.06), count)
    radius = 1.0 + 0.02 * np.sin(3 * angle + rng.uniform(0, 6))
    points = (
        (a + b) / 2.0
        + np.outer(radius * np.cos(angle) * length / 2.0, direction)
        + np.outer(radius * np.sin(angle) * half_width, normal)
    )
    return points + rng.normal(0.0, 1.2, points.shape)


def make_hand_drawn(rng: np.random.Generator, name: str | None = None) -> HandDrawing:
    """One hand-placed animal (``name`` or one at random), drawn, shuffled, moved and mirrored."""
    name = name or str(rng.choice(sorted(ANIMALS)))
    animal = ANIMALS[name]
    joints = {n: np.array(v, dtype=float) for n, v in animal.joints.items()}
    ends = {
        "head_end": np.array(animal.head_end, dtype=float),
        "tail_end": np.array(animal.tail_end, dtype=float),
        "fore_toes_end": np.array(animal.fore_toes_end, dtype=float),
        "rear_toes_end": np.array(animal.rear_toes_end, dtype=float),
    }
    rear_end, front_end, torso_half_width = animal.torso
    head_axis = ends["head_end"] - joints["head"]
    head_start = joints["head"] - 0.03 * head_axis  # the head stroke reaches over the joint
    strokes_by_part = {
        "torso": _wobbly_ellipse(
            np.array(rear_end, dtype=float), np.array(front_end, dtype=float), torso_half_width, rng
        ),
        "head": _wobbly_ellipse(head_start, ends["head_end"], animal.head_half_width, rng),
        "neck": _wobbly_line(joints["neck"], joints["head"], rng),
        "tail": _wobbly_line(joints["tail_1"], ends["tail_end"], rng),
    }
    for prefix, names in (
        ("fore", ("shoulder", "elbow", "wrist", "toe")),
        ("rear", ("hip", "knee", "hock", "toe")),
    ):
        chain = [joints[f"{prefix}_near_{n}"] for n in names] + [ends[f"{prefix}_toes_end"]]
        for segment, a, b in zip(
            ("upper", "lower", "heel", "toes"), chain, chain[1:], strict=False
        ):
            strokes_by_part[f"{prefix}_{segment}"] = _wobbly_line(a, b, rng)

    facing = "right" if rng.random() < 0.5 else "left"
    tilt = np.radians(rng.uniform(-3.0, 3.0))
    rotation = np.array([[np.cos(tilt), -np.sin(tilt)], [np.sin(tilt), np.cos(tilt)]])
    mirror = np.array([1.0 if facing == "right" else -1.0, 1.0])
    scale = float(rng.uniform(0.5, 2.0))
    offset = rng.uniform(-300.0, 800.0, 2)
    pivot = np.array([600.0, 600.0])

    def place(points: np.ndarray) -> np.ndarray:
        return ((points - pivot) @ rotation.T) * mirror * scale + pivot + offset

    order = rng.permutation(len(PART_NAMES))
    strokes: list[Stroke] = []
    parts: dict[str, int] = {}
    t = 0.0
    for index, part_index in enumerate(order):
        part = PART_NAMES[int(part_index)]
        points = place(strokes_by_part[part])
        if rng.random() < 0.5:
            points = points[::-1]
        times = t + np.arange(len(points)) / 200.0
        strokes.append(Stroke.from_points(points, times))
        t = float(times[-1]) + 0.4
        parts[part] = index
    true_joints = place(_all_joints(animal))
    torso_length = float(np.linalg.norm(joints["spine_3"] - joints["root"])) * scale
    return HandDrawing(strokes, parts, facing, true_joints, torso_length, name)
