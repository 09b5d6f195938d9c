"""The vocabulary of a recognised drawing: part names, joint names, bones, :class:`Character`.

Names are those of the contract (``docs/contract.md``). A side
view shows one foreleg and one rear leg, the *near* legs; the *far* legs are
made from them. Names do not depend on which way the animal faces.

Pure: numpy, and msgspec for the settings' declaration.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal

import msgspec
import numpy as np
from msgspec import Meta

from kiosk.strokes import Stroke

__all__ = [
    "BONES",
    "END_NAMES",
    "END_PARENTS",
    "JOINT_INDEX",
    "JOINT_NAMES",
    "LEG_NAMES",
    "PART_NAMES",
    "Character",
    "RecognitionSettings",
]

#: The twelve links of the drawing, in the contract's order.
PART_NAMES: tuple[str, ...] = (
    "head",
    "neck",
    "torso",
    "tail",
    "fore_upper",
    "fore_lower",
    "fore_heel",
    "fore_toes",
    "rear_upper",
    "rear_lower",
    "rear_heel",
    "rear_toes",
)

#: The 26 joints, in a fixed order (also the row order of pose arrays).
JOINT_NAMES: tuple[str, ...] = (
    "root",
    "spine_1",
    "spine_2",
    "spine_3",
    "neck",
    "head",
    "tail_1",
    "tail_2",
    "tail_3",
    "tail_4",
    "fore_near_shoulder",
    "fore_near_elbow",
    "fore_near_wrist",
    "fore_near_toe",
    "fore_far_shoulder",
    "fore_far_elbow",
    "fore_far_wrist",
    "fore_far_toe",
    "rear_near_hip",
    "rear_near_knee",
    "rear_near_hock",
    "rear_near_toe",
    "rear_far_hip",
    "rear_far_knee",
    "rear_far_hock",
    "rear_far_toe",
)

JOINT_INDEX: dict[str, int] = {name: i for i, name in enumerate(JOINT_NAMES)}

#: The four legs, as named in ``contacts`` of the animate command.
LEG_NAMES: tuple[str, ...] = ("fore_near", "fore_far", "rear_near", "rear_far")

#: The skeleton as a tree of (parent, child) joint pairs rooted at ``root``: 25
#: bones for 26 joints. ``spine_3 -> neck`` and ``root -> tail_1`` are the
#: report's two fake bones; the shoulders hang from ``spine_3`` and the hips
#: from ``root``.
BONES: tuple[tuple[str, str], ...] = (
    ("root", "spine_1"),
    ("spine_1", "spine_2"),
    ("spine_2", "spine_3"),
    ("spine_3", "neck"),
    ("neck", "head"),
    ("root", "tail_1"),
    ("tail_1", "tail_2"),
    ("tail_2", "tail_3"),
    ("tail_3", "tail_4"),
    *(
        pair
        for side in ("near", "far")
        for pair in (
            ("spine_3", f"fore_{side}_shoulder"),
            (f"fore_{side}_shoulder", f"fore_{side}_elbow"),
            (f"fore_{side}_elbow", f"fore_{side}_wrist"),
            (f"fore_{side}_wrist", f"fore_{side}_toe"),
        )
    ),
    *(
        pair
        for side in ("near", "far")
        for pair in (
            ("root", f"rear_{side}_hip"),
            (f"rear_{side}_hip", f"rear_{side}_knee"),
            (f"rear_{side}_knee", f"rear_{side}_hock"),
            (f"rear_{side}_hock", f"rear_{side}_toe"),
        )
    ),
)

#: Free ends of the end links, which are not joints of the contract but are
#: needed to draw and animate them: the tip of the head, of the tail and of
#: each foot's toes. Each hangs from the joint in :data:`END_PARENTS`.
END_NAMES: tuple[str, ...] = (
    "head_end",
    "tail_end",
    "fore_near_toes_end",
    "fore_far_toes_end",
    "rear_near_toes_end",
    "rear_far_toes_end",
)
END_PARENTS: dict[str, str] = {
    "head_end": "head",
    "tail_end": "tail_4",
    "fore_near_toes_end": "fore_near_toe",
    "fore_far_toes_end": "fore_far_toe",
    "rear_near_toes_end": "rear_near_toe",
    "rear_far_toes_end": "rear_far_toe",
}

Facing = Literal["right", "left"]


@dataclass(eq=False)
class Character:
    """A recognised quadruped.

    ``strokes`` are all the strokes of the drawing in file order; ``parts``
    maps each of the twelve part names to the index of its stroke;
    ``annotations`` maps every other stroke index to the part it is bound to.
    ``joints`` is ``(26, 2) float`` in :data:`JOINT_NAMES` order, in the
    drawing's coordinates; ``bones`` lists (parent, child) joint-name pairs
    (normally :data:`BONES`). ``ends`` is ``(6, 2) float`` in
    :data:`END_NAMES` order. ``standing_height`` is the contract's H and
    ``torso_length`` the length of the torso bone (``root`` to ``spine_3``),
    both in pixels. ``extra`` is free for the recogniser's diagnostics.

    The far legs are copies of the near legs (same joint positions in the
    rest pose); the animation gives them their own phase.
    """

    strokes: Sequence[Stroke]
    parts: dict[str, int]
    annotations: dict[int, str]
    facing: Facing
    joints: np.ndarray
    ends: np.ndarray
    ground_y: float
    standing_height: float
    torso_length: float
    bones: list[tuple[str, str]] = field(default_factory=lambda: list(BONES))
    jump_line_factor: float = 1.0
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def jump_line_y(self) -> float:
        return self.ground_y - self.jump_line_factor * self.standing_height

    @property
    def direction(self) -> float:
        """+1.0 when the animal faces right (moves toward +x), -1.0 when it faces left."""
        return 1.0 if self.facing == "right" else -1.0

    def joint(self, name: str) -> np.ndarray:
        """``(2,) float`` position of the joint called ``name``."""
        return self.joints[JOINT_INDEX[name]]

    def end(self, name: str) -> np.ndarray:
        """``(2,) float`` position of the free end called ``name`` (see :data:`END_NAMES`)."""
        return self.ends[END_NAMES.index(name)]

    def joint_dict(self) -> dict[str, list[float]]:
        return {n: [float(v) for v in self.joints[i]] for i, n in enumerate(JOINT_NAMES)}

    def to_json(self) -> dict[str, Any]:
        """The ``recognize --json`` object of the contract."""
        return {
            "parts": {name: int(self.parts[name]) for name in PART_NAMES},
            "annotations": [
                {"stroke": int(i), "part": p} for i, p in sorted(self.annotations.items())
            ],
            "facing": self.facing,
            "joints": self.joint_dict(),
            "bones": [[a, b] for a, b in self.bones],
            "ground_y": float(self.ground_y),
            "jump_line_y": float(self.jump_line_y),
        }


def joints_array(joints: Mapping[str, Sequence[float]]) -> np.ndarray:
    """``(26, 2) float`` from a name -> (x, y) mapping that names every joint."""
    return np.array([joints[n] for n in JOINT_NAMES], dtype=np.float64)


def _check_fractions(name: str, values: Sequence[float], count: int) -> None:
    """``count`` finite fractions strictly between 0 and 1, strictly increasing."""
    if len(values) != count:
        raise ValueError(f"{name}: must be {count} numbers, got {len(values)}")
    for i, value in enumerate(values):
        if not (math.isfinite(value) and 0.0 < value < 1.0):
            raise ValueError(f"{name}[{i}]: {value!r} is not a fraction between 0 and 1")
        if i and not values[i - 1] < value:
            raise ValueError(f"{name}[{i}]: {value!r} must be above {values[i - 1]!r}")


class RecognitionSettings(msgspec.Struct, frozen=True, kw_only=True, forbid_unknown_fields=True):
    """Thresholds of the sketch recogniser (section ``[sketch]`` of the configuration).

    Lengths are fractions of the torso link's length (the longer side of its
    oriented bounding box), so a drawing reads the same at any scale. Each
    field's type carries its range and description (see ``drivers.schema``);
    a TOML table is checked against them by ``kiosk.settings``.
    """

    gap_tolerance: Annotated[
        float,
        Meta(
            ge=0.01,
            le=1.0,
            description="Two links at most this many torso lengths apart may be joined.",
        ),
    ] = 0.22
    parallel_angle: Annotated[
        float,
        Meta(
            ge=0.0,
            le=60.0,
            description=(
                "Links whose axes are within this many degrees of parallel join at the midpoint"
                " of their nearest ends instead of where their axes cross."
            ),
        ),
    ] = 20.0
    round_ratio: Annotated[
        float,
        Meta(
            ge=0.3,
            le=1.0,
            description=(
                "A link whose box is at least this wide for its length has no reliable axis."
            ),
        ),
    ] = 0.7
    ground_tolerance: Annotated[
        float,
        Meta(
            ge=0.01,
            le=1.0,
            description=(
                "Both feet must end within this many standing heights of each other"
                " (plus what a tilt of 6 degrees makes of the distance between them)."
            ),
        ),
    ] = 0.12
    annotation_inside: Annotated[
        float,
        Meta(
            ge=0.1,
            le=1.0,
            description=(
                "A stroke with at least this fraction of itself inside the head or torso box"
                " is read as an annotation (ear, stripe, eye), not a link."
            ),
        ),
    ] = 0.6
    spine_fractions: Annotated[
        tuple[float, ...],
        Meta(
            description=(
                "Where spine_1 and spine_2 split the torso bone, root to spine_3:"
                " two increasing fractions between 0 and 1."
            )
        ),
    ] = (1.0 / 3.0, 2.0 / 3.0)
    tail_fractions: Annotated[
        tuple[float, ...],
        Meta(
            description=(
                "Where tail_2, tail_3 and tail_4 split the tail bone:"
                " three increasing fractions between 0 and 1."
            )
        ),
    ] = (0.25, 0.5, 0.75)

    def __post_init__(self) -> None:
        _check_fractions("spine_fractions", self.spine_fractions, 2)
        _check_fractions("tail_fractions", self.tail_fractions, 3)
