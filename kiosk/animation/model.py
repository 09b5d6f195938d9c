"""What the animation produces: a sequence of :class:`Pose` values at a fixed frame rate.

Pure: numpy only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from kiosk.sketch.model import JOINT_NAMES, LEG_NAMES

__all__ = ["Animation", "Pose", "TurnView"]


@dataclass(frozen=True, eq=False)
class TurnView:
    """How a pose that is turning round is seen: the side view it is projected from.

    ``side`` ``(32, 2) float`` are the skeleton's nodes (joints, then ends) seen
    side-on facing +x, x measured in drawing pixels with the turn's pivot at
    ``pivot_x``; ``yaw`` ``(32,)`` each node's turn about the vertical axis
    (radians, 0 faces +x, pi faces -x: the head leads, the rest follows);
    ``depth`` ``(32,)`` each node's distance from the body's midline toward the
    near side (near legs positive, far legs negative). A point at side-view
    ``x`` with ``yaw`` and ``depth`` is drawn at :meth:`project`.
    """

    pivot_x: float
    side: np.ndarray
    yaw: np.ndarray
    depth: np.ndarray

    def project(
        self, x: np.ndarray, yaw: np.ndarray | float, depth: np.ndarray | float = 0.0
    ) -> np.ndarray:
        """Drawing x of side-view ``x`` turned by ``yaw``, ``depth`` toward the near side.

        The nose comes toward the viewer as the animal turns round, so the near
        side swings to the -x side of the pivot half-way through.
        """
        return np.asarray(
            self.pivot_x + np.cos(yaw) * (np.asarray(x) - self.pivot_x) - np.sin(yaw) * depth
        )


@dataclass(frozen=True, eq=False)
class Pose:
    """The skeleton at one instant.

    ``joints`` is ``(26, 2) float`` in :data:`~kiosk.sketch.model.JOINT_NAMES`
    order and ``ends`` ``(6, 2) float`` in ``END_NAMES`` order, in drawing
    coordinates. ``contacts`` maps each of the four legs to whether its foot is
    planted. ``segment`` is the index of the segment being played (-1 before
    the first). ``angles`` may carry the joint angles the pose came from.
    ``direction`` is +1.0 when the animal faces +x, -1.0 when it faces -x
    (0.0: not known; then it is inferred from the joints). ``yaw`` is the
    angle in radians the animal is turned about the vertical axis, 0 facing
    +x and pi facing -x (``None``: not known); between the two it is turning
    round, seen foreshortened by ``cos(yaw)`` (``direction`` is then the way
    it is nearer facing). While it turns, ``turn`` holds the side view the
    pose is projected from (:class:`TurnView`; ``None`` otherwise), so that
    the drawing can keep the body's width.
    """

    t: float
    segment: int
    joints: np.ndarray
    ends: np.ndarray
    contacts: dict[str, bool]
    angles: np.ndarray | None = None
    direction: float = 0.0
    yaw: float | None = None
    turn: TurnView | None = None

    def to_json(self) -> dict[str, Any]:
        # tolist() gives the same Python floats as float() of each value, in one call.
        joints = np.asarray(self.joints, dtype=np.float64)[: len(JOINT_NAMES)].tolist()
        return {
            "t": round(float(self.t), 6),
            "segment": int(self.segment),
            "joints": dict(zip(JOINT_NAMES, joints, strict=True)),
            "contacts": {leg: bool(self.contacts.get(leg, False)) for leg in LEG_NAMES},
        }


@dataclass(eq=False)
class Animation:
    """The whole animation of one doodle: ``frames`` at ``fps``, ``duration`` seconds."""

    fps: float
    duration: float
    ground_y: float
    frames: list[Pose] = field(default_factory=list)

    def to_json(self, bones: list[tuple[str, str]]) -> dict[str, Any]:
        return {
            "fps": self.fps,
            "duration": float(self.duration),
            "ground_y": float(self.ground_y),
            "bones": [[a, b] for a, b in bones],
            "frames": [f.to_json() for f in self.frames],
        }
