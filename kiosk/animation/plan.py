"""What a controller hands the animator, and the registry of controllers by motion type.

A controller turns one :class:`~kiosk.doodle.model.Segment` into a
:class:`MotionPlan` for that segment's frames, in the segment's *local frame*:
the canonical (facing +x) skeleton with x measured from where the body centre
stood when the segment began, toward the direction of travel; y is the
drawing's y (down). The plan says where the body is and how it is tilted and
bent, which angles the key frames give, where each foot must be (the goals
inverse kinematics reaches for) and which feet are planted. The animator
(:mod:`kiosk.animation.animate`) solves the legs, enforces the constraints,
adds the tail's follow-through and places the result in the drawing.

A new motion is one module with a function ``plan(context) -> MotionPlan``
decorated with :func:`controller`.

Pure: numpy only.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from kiosk.animation.body import DEFAULT_BODY, BodyPlan
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX, Skeleton
from kiosk.doodle.model import Segment
from kiosk.sketch.model import LEG_NAMES

__all__ = [
    "CONTROLLERS",
    "DEFAULT_STANDING_HEIGHT_M",
    "GRAVITY",
    "MotionPlan",
    "SegmentContext",
    "controller",
    "ease",
    "posed_angles",
    "smoothstep",
]


#: Standard gravity, m/s^2.
GRAVITY = 9.80665
#: Standing height (ground to the top of the back) assumed when no body plan says otherwise: a
#: cat's, 0.30 m.
DEFAULT_STANDING_HEIGHT_M = 0.30


@dataclass(frozen=True, eq=False)
class SegmentContext:
    """Everything a controller may use to plan its segment.

    ``times`` ``(F,) float`` are the frames' playback seconds from the
    segment's start, ``duration`` the segment's playback length (its drawn
    length divided by the speed). ``distance`` is how far the body centre
    travels along the direction of travel (>= 0 for moving motions);
    ``footholds`` and ``apex`` are the segment's x values in the local frame;
    ``path`` ``(N, 2)`` the doodle's points in the local frame with
    ``path_times`` ``(N,)`` in playback seconds from the segment's start.
    ``is_last`` says no segment follows (a sitting cat then stays down).
    ``metres_per_pixel`` is the scale the animation assumes (the body plan's
    typical standing height over the drawn one); :attr:`gravity` follows from it.
    ``body`` is the species' body plan (gaits, stiffness, carriage; see
    :mod:`kiosk.animation.body`).
    """

    skeleton: Skeleton
    segment: Segment
    index: int
    times: np.ndarray
    duration: float
    distance: float
    footholds: np.ndarray
    apex: float | None
    path: np.ndarray
    path_times: np.ndarray
    is_last: bool
    metres_per_pixel: float = DEFAULT_STANDING_HEIGHT_M / 100.0
    body: BodyPlan = DEFAULT_BODY

    @property
    def gravity(self) -> float:
        """Standard gravity in pixels per second squared at this animal's scale."""
        return GRAVITY / self.metres_per_pixel

    @property
    def hip_height_m(self) -> float:
        """The drawn hip height (rear hip to ground) in metres at this animal's scale."""
        return max(self.skeleton.hip_height, 1e-6) * self.metres_per_pixel

    @property
    def speed_m(self) -> float:
        """The segment's mean speed along its path in metres per second."""
        return self.distance * self.metres_per_pixel / max(self.duration, 1e-6)

    @property
    def froude(self) -> float:
        """Froude number ``v^2 / (g h)`` of the segment (speed, hip height)."""
        return self.speed_m**2 / (GRAVITY * self.hip_height_m)

    @property
    def rest_body(self) -> np.ndarray:
        """``(2,) float`` the standing body centre in the local frame (x = 0)."""
        return np.array([0.0, float(self.skeleton.body_centre[1])])

    def foot_offset(self, leg: str) -> float:
        """Rest x of the leg's toe joint from the body centre."""
        return float(self.skeleton.node(LEG_CHAINS[leg][2])[0] - self.skeleton.body_centre[0])

    def base_offset(self, leg: str) -> np.ndarray:
        """``(2,)`` rest position of the leg's shoulder or hip from the body centre."""
        return self.skeleton.node(LEG_CHAINS[leg][0]) - self.skeleton.body_centre

    def toe_y(self, leg: str) -> float:
        """y of the leg's toe joint when its foot is planted (its rest height)."""
        return self.skeleton.ground_y - self.skeleton.toe_height(leg)


@dataclass(eq=False)
class MotionPlan:
    """A controller's answer for ``F`` frames (local frame; see the module docstring).

    ``body`` ``(F, 2)`` body centre; ``pitch`` ``(F,)`` radians added to the
    rest body angle (negative lifts the head end); ``spine_bend`` ``(F,)``
    radians added to each of the three spine joints (positive arches the back
    up for a right-facing animal); ``angles`` ``(F, 32)`` the key-frame pose
    angles (the legs' are starting points for inverse kinematics);
    ``goals`` ``(F, 4, 2)`` toe-joint goals in :data:`LEG_NAMES` order,
    followed where ``solve`` ``(F, 4) bool`` is set; ``contacts`` ``(F, 4)
    bool`` planted feet (their toes lie flat); ``toes_flex`` ``(F, 4)``
    radians added to the toes link of a lifted foot. ``end_body_x`` is where
    the body centre stands at the segment's end (the next segment starts
    there); ``end_standing`` is False when the segment ends in a pose other
    than standing (a sit). ``locked`` ``(F, 4) bool`` (or ``None``): legs
    whose middle joint (the fore carpus) stays straight at its rest angle.
    ``heel`` ``(F, 4)`` absolute angles of the heel links (the metatarsus of a
    hind leg) that inverse kinematics should give with weight ``heel_weight``
    ``(F, 4)`` in 0..1 (0 or ``None``: the solver's own choice), as a seated
    hock lies flat on the ground.
    """

    body: np.ndarray
    pitch: np.ndarray
    spine_bend: np.ndarray
    angles: np.ndarray
    goals: np.ndarray
    solve: np.ndarray
    contacts: np.ndarray
    toes_flex: np.ndarray
    end_body_x: float
    end_standing: bool = True
    notes: dict[str, float] = field(default_factory=dict)
    locked: np.ndarray | None = None
    heel: np.ndarray | None = None
    heel_weight: np.ndarray | None = None

    @classmethod
    def standing(cls, context: SegmentContext) -> MotionPlan:
        """All four feet planted at rest under a still body: the base every controller edits."""
        frames = len(context.times)
        skeleton = context.skeleton
        goals = np.empty((frames, len(LEG_NAMES), 2))
        for k, leg in enumerate(LEG_NAMES):
            goals[:, k, 0] = context.foot_offset(leg)
            goals[:, k, 1] = context.toe_y(leg)
        return cls(
            body=np.tile(context.rest_body, (frames, 1)),
            pitch=np.zeros(frames),
            spine_bend=np.zeros(frames),
            angles=np.tile(skeleton.rest_angles, (frames, 1)),
            goals=goals,
            solve=np.ones((frames, len(LEG_NAMES)), dtype=bool),
            contacts=np.ones((frames, len(LEG_NAMES)), dtype=bool),
            toes_flex=np.zeros((frames, len(LEG_NAMES))),
            end_body_x=0.0,
        )

    def add_angle(self, node: str, offset: np.ndarray | float) -> None:
        """Add ``offset`` (radians, ``(F,)`` or scalar) to one node's key-frame angle."""
        self.angles[:, NODE_INDEX[node]] += offset


Controller = Callable[[SegmentContext], MotionPlan]

#: Controllers by :attr:`Segment.type`.
CONTROLLERS: dict[str, Controller] = {}


def controller(motion_type: str) -> Callable[[Controller], Controller]:
    """Register the decorated function as the controller of ``motion_type``."""

    def register(function: Controller) -> Controller:
        CONTROLLERS[motion_type] = function
        return function

    return register


def posed_angles(skeleton: Skeleton, plan: MotionPlan) -> tuple[np.ndarray, np.ndarray]:
    """The plan's ``(F, 32)`` pose angles (key frames, pitch, spine bend; within limits) and
    its ``(F, 2)`` root positions."""
    angles = plan.angles.copy()
    # The bend turns each spine bone by the same step; starting the first bone two steps
    # back keeps the torso's chord at the body's pitch, so the arch is symmetric.
    angles[:, NODE_INDEX["root"]] += plan.pitch - 2.0 * plan.spine_bend
    for node in ("spine_1", "spine_2", "spine_3"):
        angles[:, NODE_INDEX[node]] += plan.spine_bend
    angles = skeleton.clip_angles(angles)
    # Place the root so that the midpoint of root and spine_3 is the plan's body centre,
    # however the spine bends.
    absolute = angles[:, NODE_INDEX["root"]].copy()
    reach = np.zeros((len(angles), 2))
    for node in ("spine_1", "spine_2", "spine_3"):
        i = NODE_INDEX[node]
        absolute = absolute + angles[:, i]
        reach[:, 0] += skeleton.lengths[i] * np.cos(absolute)
        reach[:, 1] += skeleton.lengths[i] * np.sin(absolute)
    roots = plan.body - reach / 2.0
    return angles, roots


def smoothstep(s: np.ndarray) -> np.ndarray:
    """0 -> 1 with zero slope at both ends, for ``s`` clipped to 0..1."""
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def ease(times: np.ndarray, duration: float, ramp: float) -> np.ndarray:
    """Progress 0 -> 1 at constant speed between ramps of ``ramp`` seconds that start and stop it.

    The speed rises and falls linearly over each ramp, so the body never
    jerks into or out of a gait.
    """
    if duration <= 0.0:
        return np.ones_like(times)
    ramp = float(np.clip(ramp, 1e-6, duration / 2.0))
    grid = np.linspace(0.0, duration, 513)
    speed = np.minimum(1.0, np.minimum(grid / ramp, (duration - grid) / ramp))
    progress = np.concatenate([[0.0], np.cumsum((speed[1:] + speed[:-1]) / 2.0 * np.diff(grid))])
    progress /= progress[-1]
    return np.interp(times, grid, progress)
