"""The character's skeleton as a bone tree: rest angles, joint limits and forward kinematics.

The 26 joints of the contract (``docs/contract.md``) and the 6 free ends of the end links are the
32 *nodes* of one tree rooted at ``root`` (joints first, in
:data:`~kiosk.sketch.model.JOINT_NAMES` order, then
:data:`~kiosk.sketch.model.END_NAMES`). Every node but the root ends one
bone (parent -> node), so a pose is 32 numbers: the root's absolute angle
(that of the ``root -> spine_1`` bone) and each other bone's angle relative
to its parent bone, plus the root's position.

Everything here works in the *canonical frame*: the drawing mirrored so that
the animal faces +x (y stays down). Controllers animate in it; the caller
mirrors the result back for an animal facing or moving left.

Pure: numpy only. Forward kinematics is two matrix products over any number
of frames at once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from kiosk.sketch.model import END_NAMES, END_PARENTS, JOINT_NAMES, Character

__all__ = [
    "LEG_CHAINS",
    "NODE_INDEX",
    "NODE_NAMES",
    "Skeleton",
    "held_leg",
    "two_link",
    "wrap_angle",
]

#: The 32 nodes: the contract's 26 joints, then the 6 free ends.
NODE_NAMES: tuple[str, ...] = (*JOINT_NAMES, *END_NAMES)
NODE_INDEX: dict[str, int] = {name: i for i, name in enumerate(NODE_NAMES)}

#: Per leg (in ``LEG_NAMES`` order): the base node whose position the leg hangs
#: from, the three nodes whose angles inverse kinematics turns (upper, lower,
#: heel links), the end effector (the toe joint) and the toes link's end.
LEG_CHAINS: dict[str, tuple[str, tuple[str, str, str], str, str]] = {
    "fore_near": (
        "fore_near_shoulder",
        ("fore_near_elbow", "fore_near_wrist", "fore_near_toe"),
        "fore_near_toe",
        "fore_near_toes_end",
    ),
    "fore_far": (
        "fore_far_shoulder",
        ("fore_far_elbow", "fore_far_wrist", "fore_far_toe"),
        "fore_far_toe",
        "fore_far_toes_end",
    ),
    "rear_near": (
        "rear_near_hip",
        ("rear_near_knee", "rear_near_hock", "rear_near_toe"),
        "rear_near_toe",
        "rear_near_toes_end",
    ),
    "rear_far": (
        "rear_far_hip",
        ("rear_far_knee", "rear_far_hock", "rear_far_toe"),
        "rear_far_toe",
        "rear_far_toes_end",
    ),
}

# Joint limits in degrees, relative to the rest angle, in the canonical frame
# (y down, so a positive turn swings a hanging bone backward). The bend
# directions are the cat's: the fore elbow flexes the forearm forward, the
# carpus folds the paw back, the knee folds the shin back, the hock folds the
# foot forward. Ranges are wide enough for a gallop and a sit.
_LIMITS_DEGREES: dict[str, tuple[float, float]] = {
    "root": (-75.0, 60.0),  # absolute body pitch, not relative (a sit pitches nose up)
    "spine_1": (-25.0, 25.0),
    "spine_2": (-25.0, 25.0),
    "spine_3": (-25.0, 25.0),
    "neck": (-45.0, 45.0),
    "head": (-50.0, 50.0),
    "head_end": (-45.0, 45.0),
    "tail_1": (-40.0, 40.0),
    "tail_2": (-50.0, 50.0),
    "tail_3": (-50.0, 50.0),
    "tail_4": (-50.0, 50.0),
    "tail_end": (-50.0, 50.0),
    "shoulder": (0.0, 0.0),  # the spine_3 -> shoulder and root -> hip bones are rigid
    "hip": (0.0, 0.0),
    "fore_elbow": (-75.0, 75.0),  # the upper arm swings about the shoulder
    "fore_wrist": (-135.0, 25.0),  # elbow
    "fore_toe": (-60.0, 130.0),  # carpus
    "fore_toes_end": (-70.0, 100.0),
    "rear_knee": (-75.0, 65.0),  # the thigh swings about the hip
    "rear_hock": (-25.0, 150.0),  # knee (folds deep in a sit)
    "rear_toe": (-150.0, 50.0),  # hock
    "rear_toes_end": (-70.0, 100.0),
}


def _limit_key(name: str) -> str:
    if name in _LIMITS_DEGREES:
        return name
    for side in ("_near", "_far"):
        name = name.replace(side, "")
    if name.endswith("_shoulder"):
        return "shoulder"
    if name.endswith("_hip"):
        return "hip"
    return name


def wrap_angle(angle: np.ndarray | float) -> np.ndarray:
    """Angles wrapped into ``[-pi, pi)``."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def _rump(character: Character, rest: np.ndarray, mirror: float) -> np.ndarray:
    """``(n, 2)`` the torso stroke's points behind the body centre, canonical frame."""
    index = character.parts.get("torso")
    if index is None or not 0 <= index < len(character.strokes):
        return np.zeros((0, 2))
    points = np.asarray(character.strokes[index].points, dtype=np.float64).reshape(-1, 2).copy()
    points[:, 0] *= mirror
    centre = (rest[NODE_INDEX["root"], 0] + rest[NODE_INDEX["spine_3"], 0]) / 2.0
    return points[points[:, 0] < centre]


def two_link(
    base: np.ndarray, target: np.ndarray, first: float, second: float, side: float
) -> tuple[np.ndarray, np.ndarray]:
    """A two-link chain from ``base`` to ``target`` ``(..., 2)``: links ``first`` and
    ``second`` long, bending to ``side`` (+1 or -1; a cat's elbow points back, its knee
    forward). Returns the first link's absolute angle ``(...)`` and the middle joint
    ``(..., 2)``, by the law of cosines; a target out of range is taken at the nearest
    distance the chain reaches."""
    to_target = target - base
    reach = np.clip(
        np.hypot(to_target[..., 0], to_target[..., 1]),
        abs(first - second) + 1e-3,
        first + second - 1e-3,
    )
    cos_base = (first**2 + reach**2 - second**2) / (2.0 * first * reach)
    angle = np.arctan2(to_target[..., 1], to_target[..., 0]) + side * np.arccos(
        np.clip(cos_base, -1.0, 1.0)
    )
    joint = base + first * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    return angle, joint


def held_leg(
    base: np.ndarray,
    goal: np.ndarray,
    lengths: tuple[float, float, float],
    straight: float,
    side: float,
) -> tuple[np.ndarray, np.ndarray]:
    """A leg of three links (``lengths``: upper, lower, heel) whose third joint is held at
    ``straight`` (a horse's carpus locked in stance: forearm and cannon one rigid link),
    reaching from ``base`` to ``goal`` ``(M, 2)``. Returns the absolute angles ``(M,)`` of
    the upper and the lower link (the heel link's is the lower's plus ``straight``)."""
    upper, lower, heel = lengths
    rigid = np.array([lower + heel * np.cos(straight), heel * np.sin(straight)])
    bend = float(np.arctan2(rigid[1], rigid[0]))  # the rigid link's angle from the forearm
    first, elbow = two_link(base, goal, upper, float(np.hypot(*rigid)), side)
    link = np.arctan2(goal[:, 1] - elbow[:, 1], goal[:, 0] - elbow[:, 0])
    return first, link - bend


@dataclass(frozen=True, eq=False)
class Skeleton:
    """A character's bone tree in the canonical (facing +x) frame.

    ``rest`` is ``(32, 2) float`` node positions; ``parents`` ``(32,) int``
    (-1 for the root); ``lengths`` ``(32,) float`` the length of the bone
    ending at each node (0 for the root); ``rest_angles`` ``(32,) float`` the
    root's absolute angle then relative bone angles; ``lower`` / ``upper``
    ``(32,) float`` the allowed range of those angles (absolute values, not
    offsets); ``ancestors`` ``(32, 32) float`` with ``[i, j] = 1`` when node
    ``j`` lies on the path from the root to node ``i`` (itself included).
    ``mirror`` is -1.0 when the drawing faced left (the canonical frame is
    the drawing mirrored about x = 0), else 1.0. ``rump`` is ``(n, 2) float``:
    the points of the drawn torso stroke behind the body centre, in the
    canonical frame (empty when the drawing has no torso stroke); they ride
    with the first spine bone (``root`` to ``spine_1``), as the drawing's skin
    binds them, so a sit can set the drawn rump on the ground.
    """

    rest: np.ndarray
    parents: np.ndarray
    lengths: np.ndarray
    rest_angles: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    ancestors: np.ndarray
    mirror: float
    ground_y: float
    standing_height: float
    torso_length: float
    rump: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    @classmethod
    def from_character(
        cls, character: Character, limits: Mapping[str, tuple[float, float]] | None = None
    ) -> Skeleton:
        """The skeleton of ``character``; ``limits`` overrides joint ranges (degrees about the
        rest angle) by joint key (``fore_toe``, ``spine_1``, ...; see ``_LIMITS_DEGREES``)."""
        mirror = 1.0 if character.facing == "right" else -1.0
        rest = np.vstack([character.joints, character.ends]).astype(np.float64)
        rest[:, 0] *= mirror
        parent_of = {child: parent for parent, child in character.bones}
        parent_of.update(END_PARENTS)
        parents = np.array(
            [-1 if name == "root" else NODE_INDEX[parent_of[name]] for name in NODE_NAMES]
        )
        root = NODE_INDEX["root"]
        vectors = rest - rest[np.where(parents < 0, root, parents)]
        lengths = np.hypot(vectors[:, 0], vectors[:, 1])
        absolute = np.arctan2(vectors[:, 1], vectors[:, 0])
        absolute[root] = absolute[NODE_INDEX["spine_1"]]
        # A zero-length bone has no direction: let it follow its parent.
        order = _topological_order(parents)
        for i in order:
            if i != root and lengths[i] < 1e-9:
                absolute[i] = absolute[parents[i]]
        relative = absolute.copy()
        has_parent = parents >= 0
        relative[has_parent] = wrap_angle(absolute[has_parent] - absolute[parents[has_parent]])
        table = {**_LIMITS_DEGREES, **(limits or {})}
        ranges = np.radians(np.array([table[_limit_key(n)] for n in NODE_NAMES]))
        lower = relative + ranges[:, 0]
        upper = relative + ranges[:, 1]
        ancestors = np.zeros((len(NODE_NAMES), len(NODE_NAMES)))
        for i in range(len(NODE_NAMES)):
            j = i
            while j >= 0:
                ancestors[i, j] = 1.0
                j = int(parents[j])
        return cls(
            rest=rest,
            parents=parents,
            lengths=lengths,
            rest_angles=relative,
            lower=lower,
            upper=upper,
            ancestors=ancestors,
            mirror=mirror,
            ground_y=float(character.ground_y),
            standing_height=float(character.standing_height),
            torso_length=float(character.torso_length),
            rump=_rump(character, rest, mirror),
        )

    # -- kinematics -------------------------------------------------------------------

    @cached_property
    def rest_absolute(self) -> np.ndarray:
        """``(32,) float`` the rest pose's absolute bone angles."""
        return self.absolute_angles(self.rest_angles[None])[0]

    def absolute_angles(self, angles: np.ndarray) -> np.ndarray:
        """``(F, 32) float`` absolute bone angles from ``(F, 32)`` pose angles."""
        return angles @ self.ancestors.T

    def heel_seed(
        self, leg: str, base: np.ndarray, goal: np.ndarray, toes_flex: np.ndarray
    ) -> np.ndarray:
        """``(N,)`` absolute angles of ``leg``'s heel link (cannon, metatarsus) to start from.

        The rest pose's heel link, tilted by half the turn of the base-to-goal line from
        its rest direction (at most 0.5 rad either way), and for a foreleg folded by 0.8
        of the toes' flex (a lifted forefoot's cannon tucks). ``base`` and ``goal`` are
        ``(N, 2)`` positions of the leg's base node and its foot's goal, ``toes_flex`` is
        ``(N,)``. Inverse kinematics seeds from it, and the gaits' leg smoothing chooses
        around it, so the two agree on the leg they start from.
        """
        base_name, chain, toe, _ = LEG_CHAINS[leg]
        rest_reach = self.rest[NODE_INDEX[toe]] - self.rest[NODE_INDEX[base_name]]
        tilt = np.arctan2(goal[:, 1] - base[:, 1], goal[:, 0] - base[:, 0]) - np.arctan2(
            rest_reach[1], rest_reach[0]
        )
        fold = 0.8 if base_name.startswith("fore") else 0.0
        rest_heel = self.rest_absolute[NODE_INDEX[chain[2]]]
        return rest_heel + np.clip(0.5 * wrap_angle(tilt), -0.5, 0.5) + fold * toes_flex

    def forward(self, root_positions: np.ndarray, angles: np.ndarray) -> np.ndarray:
        """``(F, 32, 2) float`` node positions from ``(F, 2)`` roots and ``(F, 32)`` angles."""
        absolute = self.absolute_angles(angles)
        steps_x = np.cos(absolute) * self.lengths
        steps_y = np.sin(absolute) * self.lengths
        out = np.empty((*angles.shape[:-1], len(NODE_NAMES), 2))
        out[..., 0] = steps_x @ self.ancestors.T + root_positions[..., None, 0]
        out[..., 1] = steps_y @ self.ancestors.T + root_positions[..., None, 1]
        return out

    def clip_angles(self, angles: np.ndarray) -> np.ndarray:
        """``angles`` with every joint held inside its limits."""
        return np.clip(angles, self.lower, self.upper)

    # -- measures the controllers use ------------------------------------------------

    def node(self, name: str) -> np.ndarray:
        """``(2,) float`` rest position of a node in the canonical frame."""
        return self.rest[NODE_INDEX[name]]

    @property
    def body_centre(self) -> np.ndarray:
        """``(2,) float`` rest midpoint of ``root`` and ``spine_3``: the point a doodle moves."""
        return (self.node("root") + self.node("spine_3")) / 2.0

    def toe_height(self, leg: str) -> float:
        """Height of the leg's toe joint above the ground line at rest (>= 0)."""
        return max(0.0, self.ground_y - float(self.node(LEG_CHAINS[leg][2])[1]))

    def leg_length(self, leg: str) -> float:
        """Sum of the three bones inverse kinematics moves (base to toe joint)."""
        return float(sum(self.lengths[NODE_INDEX[n]] for n in LEG_CHAINS[leg][1]))

    @property
    def hip_height(self) -> float:
        """Height of the near hip above the ground line at rest, in pixels."""
        return float(self.ground_y - self.node(LEG_CHAINS["rear_near"][0])[1])

    def leg_height(self, leg: str) -> float:
        """Vertical distance from the leg's base (shoulder or hip) down to its toe joint at rest."""
        base, _, toe, _ = LEG_CHAINS[leg]
        return float(self.node(toe)[1] - self.node(base)[1])

    @property
    def body_length(self) -> float:
        """Horizontal distance between the fore and rear toe joints at rest."""
        return float(self.node("fore_near_toe")[0] - self.node("rear_near_toe")[0])


def _topological_order(parents: np.ndarray) -> list[int]:
    depth = np.zeros(len(parents), dtype=int)
    for i in range(len(parents)):
        j = i
        while parents[j] >= 0:
            depth[i] += 1
            j = int(parents[j])
    return [int(i) for i in np.argsort(depth, kind="stable")]
