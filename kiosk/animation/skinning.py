"""The drawing riding on its skeleton: strokes bound to bones, deformed by linear blend skinning.

:func:`bind` (or ``Skin(character)``) fits every stroke of the drawing onto
the rest skeleton once: each of the twelve part strokes (and each annotation,
through the part ``Character.annotations`` binds it to) goes to the bones of
its link. The torso lies along the three spine bones (``root`` to
``spine_3``) and the tail along its four (``tail_1`` to ``tail_end``): a
point's weight moves linearly from one bone to the next between their
middles, so a bending spine or tail bends its stroke smoothly instead of
breaking it into sticks. Every other link is one bone. The leg strokes are
bound a second time to the far legs' bones, to be drawn behind the body.

:meth:`Skin.deform` then places every stroke on a :class:`Pose` with a few
matrix products: each bone's motion from the rest pose to the pose is a
rotation and a translation (a reflection too when the animal has turned to
face the other way), and each point is the weighted sum of its two bones'
motions. A pose that is turning round (:attr:`Pose.turn`) is deformed on its
side view, then each stroke is turned with the node it hangs from; the torso
and head strokes follow their (bending) chain but keep :data:`END_ON` of their
depth as width, so that seen end-on the body is a body, not a line. Strokes
are thinned to points at least ``spacing`` pixels apart when bound, so a long
tablet stroke costs no more than it needs to.

Pure: numpy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from kiosk.animation.model import Pose, TurnView
from kiosk.animation.skeleton import NODE_INDEX
from kiosk.sketch.model import JOINT_INDEX, Character

__all__ = ["END_ON", "PART_CHAINS", "Skin", "StrokeLayer", "bind", "deform"]

#: Seen end-on while turning round, the torso and the head keep this much of their drawn
#: depth as their width.
END_ON = 0.8

#: The chain of nodes each part's stroke lies along (its bones join consecutive nodes).
PART_CHAINS: dict[str, tuple[str, ...]] = {
    "head": ("head", "head_end"),
    "neck": ("neck", "head"),
    "torso": ("root", "spine_1", "spine_2", "spine_3"),
    "tail": ("tail_1", "tail_2", "tail_3", "tail_4", "tail_end"),
    "fore_upper": ("fore_near_shoulder", "fore_near_elbow"),
    "fore_lower": ("fore_near_elbow", "fore_near_wrist"),
    "fore_heel": ("fore_near_wrist", "fore_near_toe"),
    "fore_toes": ("fore_near_toe", "fore_near_toes_end"),
    "rear_upper": ("rear_near_hip", "rear_near_knee"),
    "rear_lower": ("rear_near_knee", "rear_near_hock"),
    "rear_heel": ("rear_near_hock", "rear_near_toe"),
    "rear_toes": ("rear_near_toe", "rear_near_toes_end"),
}

LEG_PARTS: tuple[str, ...] = tuple(p for p in PART_CHAINS if p.startswith(("fore_", "rear_")))


@dataclass(frozen=True)
class StrokeLayer:
    """What one deformed stroke is: the drawing's stroke ``stroke``, its ``part``, and ``layer``.

    ``layer`` is ``"far"`` (a far-leg copy, drawn first and darker), ``"body"``
    (a part of the drawing) or ``"annotation"``.
    """

    stroke: int
    part: str
    layer: str


def _far(name: str) -> str:
    return name.replace("_near_", "_far_")


def _thin(
    points: np.ndarray, pressure: np.ndarray, spacing: float
) -> tuple[np.ndarray, np.ndarray]:
    """Points at least ``spacing`` apart along the stroke (first and last kept)."""
    if len(points) <= 2 or spacing <= 0.0:
        return points, pressure
    steps = np.r_[0.0, np.cumsum(np.hypot(*np.diff(points, axis=0).T))]
    keep = np.r_[True, np.diff(np.floor(steps / spacing)) > 0]
    keep[-1] = True
    return points[keep], pressure[keep]


def _chain_weights(points: np.ndarray, chain: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two bones and two weights per point for a stroke along the ``(K, 2)`` chain of nodes.

    Returns ``(N, 2) int`` bone numbers (0 .. K - 2 along the chain) and
    ``(N, 2) float`` weights summing to 1.
    """
    starts, ends = chain[:-1], chain[1:]
    vectors = ends - starts
    lengths = np.hypot(vectors[:, 0], vectors[:, 1])
    safe = np.maximum(lengths, 1e-9)
    relative = points[:, None, :] - starts[None, :, :]
    along = np.clip(np.einsum("nkd,kd->nk", relative, vectors) / safe**2, 0.0, 1.0)
    nearest = starts[None] + along[..., None] * vectors[None]
    distance = np.hypot(*(points[:, None, :] - nearest).transpose(2, 0, 1))
    bone = np.argmin(distance, axis=1)
    cumulative = np.r_[0.0, np.cumsum(lengths)]
    arc = cumulative[bone] + along[np.arange(len(points)), bone] * lengths[bone]
    middles = (cumulative[:-1] + cumulative[1:]) / 2.0
    count = len(lengths)
    pair = np.zeros((len(points), 2), dtype=int)
    weight = np.zeros((len(points), 2))
    if count == 1:
        weight[:, 0] = 1.0
        return pair, weight
    position = np.interp(arc, middles, np.arange(count, dtype=np.float64))
    first = np.minimum(np.floor(position).astype(int), count - 2)
    fraction = position - first
    pair[:, 0] = first
    pair[:, 1] = first + 1
    weight[:, 0] = 1.0 - fraction
    weight[:, 1] = fraction
    return pair, weight


class Skin:
    """The drawing's strokes bound to the rest skeleton of ``character`` (see the module docstring).

    ``layers`` describes, in order, each array :meth:`deform` returns: first
    every stroke of the drawing in file order (parts and annotations), then a
    far-leg copy of each leg part stroke. ``pressure`` holds each one's
    ``(N,)`` pressures (thinned like its points).
    """

    def __init__(self, character: Character, spacing: float = 5.0) -> None:
        rest = np.vstack([character.joints, character.ends]).astype(np.float64)
        self.character_direction = character.direction
        self.layers: list[StrokeLayer] = []
        self.pressure: list[np.ndarray] = []
        bones: dict[tuple[int, int], int] = {}
        points_list: list[np.ndarray] = []
        bone_list: list[np.ndarray] = []
        weight_list: list[np.ndarray] = []

        part_of_stroke = {index: part for part, index in character.parts.items()}

        def add(stroke_index: int, part: str, layer: str, far: bool) -> None:
            stroke = character.strokes[stroke_index]
            points, pressure = _thin(
                np.asarray(stroke.points, dtype=np.float64),
                np.asarray(stroke.pressure, dtype=np.float64),
                spacing,
            )
            names = PART_CHAINS[part]
            chain = np.array([rest[NODE_INDEX[n]] for n in names])
            pair, weight = _chain_weights(points, chain)
            chain_names = [_far(n) for n in names] if far else list(names)
            numbers = []
            for a, b in pairwise(chain_names):
                key = (NODE_INDEX[a], NODE_INDEX[b])
                numbers.append(bones.setdefault(key, len(bones)))
            bone_list.append(np.array(numbers)[pair])
            weight_list.append(weight)
            points_list.append(points)
            self.layers.append(StrokeLayer(stroke_index, part, layer))
            self.pressure.append(pressure)

        for index in range(len(character.strokes)):
            if index in part_of_stroke:
                add(index, part_of_stroke[index], "body", far=False)
            elif index in character.annotations and character.annotations[index] in PART_CHAINS:
                add(index, character.annotations[index], "annotation", far=False)
        for part in LEG_PARTS:
            if part in character.parts:
                add(character.parts[part], part, "far", far=True)

        self.bone_nodes = np.array(list(bones), dtype=int).reshape(-1, 2)  # (B, 2) parent, child
        self.sizes = [len(p) for p in points_list]
        self._splits = np.cumsum(self.sizes)[:-1]
        points = np.vstack(points_list) if points_list else np.zeros((0, 2))
        self._bones = np.vstack(bone_list) if bone_list else np.zeros((0, 2), dtype=int)
        self._weights = np.vstack(weight_list) if weight_list else np.zeros((0, 2))
        # Each point in the local frame of each of its two bones, at rest.
        origin, axis, normal = self._frames(rest, 1.0)
        self._rest_lengths = self._lengths(rest)
        relative = points[:, None, :] - origin[self._bones]
        self._local = np.stack(
            [
                np.einsum("npd,npd->np", relative, axis[self._bones]),
                np.einsum("npd,npd->np", relative, normal[self._bones]),
            ],
            axis=-1,
        )  # (P, 2, 2): point, which bone, (along, across)
        # Seen end-on, the torso and the head are about as wide as they are deep.
        self._end_on: dict[str, float] = {}
        for part in ("torso", "head"):
            if part in character.parts:
                drawn = np.asarray(character.strokes[character.parts[part]].points)
                extent = np.ptp(drawn, axis=0) if len(drawn) else np.ones(2)
                ratio = float(extent[1] / max(float(extent[0]), 1e-9))
                self._end_on[part] = float(np.clip(END_ON * ratio, 0.15, 1.0))

    def _frames(
        self, nodes: np.ndarray, handedness: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Origin, unit axis and unit normal ``(B, 2)`` of every bound bone in ``nodes``."""
        parent = nodes[self.bone_nodes[:, 0]]
        child = nodes[self.bone_nodes[:, 1]]
        axis = child - parent
        length = np.hypot(axis[:, 0], axis[:, 1])[:, None]
        axis = np.where(length > 1e-9, axis / np.maximum(length, 1e-9), [[1.0, 0.0]])
        normal = handedness * np.c_[-axis[:, 1], axis[:, 0]]
        return parent, axis, normal

    def deform(self, pose: Pose) -> list[np.ndarray]:
        """``(N, 2) float`` points of every stroke on ``pose``, in :attr:`layers` order."""
        if pose.turn is not None:
            return self._deform_turning(pose, pose.turn)
        return self._deform(pose)

    def _deform_turning(self, pose: Pose, turn: TurnView) -> list[np.ndarray]:
        """The strokes of a pose turning round: placed on its side view, then each turned with
        the node its stroke hangs from. The torso and the head keep some width (a body seen
        end-on is about as wide as it is deep): their strokes are foreshortened about their
        own middle, never below :data:`END_ON` of their drawn length-to-depth ratio."""
        side = Pose(
            t=pose.t,
            segment=pose.segment,
            joints=turn.side[: len(pose.joints)],
            ends=turn.side[len(pose.joints) :],
            contacts=pose.contacts,
            direction=1.0,
        )
        strokes = self._deform(side)
        out = []
        for layer, points in zip(self.layers, strokes, strict=True):
            names = PART_CHAINS[layer.part]
            if layer.layer == "far":
                names = tuple(_far(n) for n in names)
            first = NODE_INDEX[names[0]]
            yaw = float(turn.yaw[first])
            placed = points.copy()
            if layer.part in self._end_on:
                # Along the (maybe bent) chain as turned, plus the width it keeps end-on.
                chain = np.array([NODE_INDEX[n] for n in names])
                xs = turn.side[chain, 0]
                order = np.argsort(xs)
                turned = turn.project(xs, turn.yaw[chain])
                xs, turned, yaws = xs[order], turned[order], turn.yaw[chain][order]
                along = np.interp(points[:, 0], xs, turned)
                # (beyond the end joints, on along the end bones)
                before, after = points[:, 0] < xs[0], points[:, 0] > xs[-1]
                along[before] = turned[0] + math.cos(yaws[0]) * (points[before, 0] - xs[0])
                along[after] = turned[-1] + math.cos(yaws[-1]) * (points[after, 0] - xs[-1])
                middle = float((xs.min() + xs.max()) / 2.0)
                yaw = float(turn.yaw[chain].mean())
                cos = math.cos(yaw)
                floor = self._end_on[layer.part]
                # (an ellipsoid as long as the stroke and ``floor`` of that wide, seen turned)
                scale = math.copysign(
                    math.sqrt(cos**2 + (floor * math.sin(yaw)) ** 2), cos if cos != 0.0 else 1.0
                )
                placed[:, 0] = along + (scale - cos) * (points[:, 0] - middle)
            else:
                placed[:, 0] = turn.project(points[:, 0], yaw, float(turn.depth[first]))
            out.append(placed)
        return out

    def _deform(self, pose: Pose) -> list[np.ndarray]:
        nodes = np.vstack([pose.joints, pose.ends])
        origin, axis, normal = self._frames(nodes, self._handedness(pose))
        # A bone seen foreshortened (turning round) carries its stroke shortened with it.
        stretch = np.where(
            self._rest_lengths > 1e-9,
            self._lengths(nodes) / np.maximum(self._rest_lengths, 1e-9),
            1.0,
        )
        placed = (
            origin[self._bones]
            + (self._local[..., 0:1] * stretch[self._bones][..., None]) * axis[self._bones]
            + self._local[..., 1:2] * normal[self._bones]
        )  # (P, 2 bones, 2)
        blended = np.einsum("pb,pbd->pd", self._weights, placed)
        return np.split(blended, self._splits)

    def _lengths(self, nodes: np.ndarray) -> np.ndarray:
        """``(B,)`` length of every bound bone in ``nodes``."""
        vector = nodes[self.bone_nodes[:, 1]] - nodes[self.bone_nodes[:, 0]]
        return np.asarray(np.hypot(vector[:, 0], vector[:, 1]))

    def _handedness(self, pose: Pose) -> float:
        """-1.0 when the pose faces the other way from the drawing (a reflection), else 1.0."""
        if pose.direction:
            return 1.0 if pose.direction * self.character_direction > 0 else -1.0
        root = pose.joints[JOINT_INDEX["root"]]
        withers = pose.joints[JOINT_INDEX["spine_3"]]
        return 1.0 if (withers[0] - root[0]) * self.character_direction >= 0 else -1.0


def bind(character: Character, spacing: float = 5.0) -> Skin:
    """The :class:`Skin` of ``character``: bind once, deform every frame."""
    return Skin(character, spacing)


def deform(character: Character, pose: Pose, skin: Skin | None = None) -> list[np.ndarray]:
    """Every stroke of ``character`` on ``pose`` (then far-leg copies); see :class:`Skin`.

    Binding is the costly part: pass a ``skin`` made once when deforming many frames.
    """
    return (skin or Skin(character)).deform(pose)
