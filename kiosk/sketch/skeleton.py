"""From labelled links to the 26-joint skeleton (section 5.1 of the report, steps 2, 3 and 5).

A joint between two links is where their major axes cross or, when the axes
are within ``parallel_angle`` degrees of parallel, the midpoint of their
nearest major-axis endpoints. The torso bone runs along the torso axis from
``root`` (where the rear upper leg's axis crosses it) to ``spine_3`` (where
the fore upper leg's does); the hip and shoulder are the top ends of the upper
legs' links, on their axes. The neck and tail joints are the major-axis
endpoints of the neck and tail links nearest the torso (the report's step 3).
A link with no reliable axis (drawn as a circle) joins at the other link's
endpoint nearest to it; a round torso is given the axis through the tops of
its upper legs (level when that is steep).

Pure: numpy only; never changes the strokes.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from kiosk.errors import NotInterpretable
from kiosk.reasons import Reason
from kiosk.sketch.geometry import Contacts, LinkGeometry, aligned, levelled
from kiosk.sketch.labels import Labelling
from kiosk.sketch.model import (
    BONES,
    END_NAMES,
    JOINT_NAMES,
    Character,
    RecognitionSettings,
)
from kiosk.strokes import Stroke

__all__ = ["build_character", "joint_between"]


def _unit(vector: np.ndarray) -> np.ndarray:
    norm = float(np.linalg.norm(vector))
    return vector / norm if norm > 1e-12 else np.array([1.0, 0.0])


def _nearest_ends_midpoint(a: LinkGeometry, b: LinkGeometry) -> np.ndarray:
    ends_a, ends_b = a.ends, b.ends
    distance = np.linalg.norm(ends_a[:, None, :] - ends_b[None, :, :], axis=-1)
    i, j = np.unravel_index(int(np.argmin(distance)), distance.shape)
    return (ends_a[i] + ends_b[j]) / 2.0


def joint_between(
    a: LinkGeometry, b: LinkGeometry, meeting: np.ndarray, settings: RecognitionSettings
) -> np.ndarray:
    """``(2,) float``: the joint of links ``a`` and ``b`` that meet near ``meeting``."""
    round_a = a.roundness >= settings.round_ratio or a.degenerate
    round_b = b.roundness >= settings.round_ratio or b.degenerate
    if round_a and round_b:
        return np.asarray(meeting, dtype=np.float64).copy()
    if round_a:
        return b.nearest_end(a.centre)
    if round_b:
        return a.nearest_end(b.centre)
    sine = float(a.axis[0] * b.axis[1] - a.axis[1] * b.axis[0])
    if abs(sine) < np.sin(np.radians(settings.parallel_angle)):
        return _nearest_ends_midpoint(a, b)
    # a.centre + s * a.axis == b.centre + t * b.axis
    offset = b.centre - a.centre
    s = float(offset[0] * b.axis[1] - offset[1] * b.axis[0]) / sine
    crossing = a.centre + s * a.axis
    # Axes that cross far from where the links meet say nothing about the joint.
    reach = 0.5 * min(a.length, b.length) + 1.5 * (a.half_width + b.half_width)
    if float(np.linalg.norm(crossing - meeting)) > reach:
        return _nearest_ends_midpoint(a, b)
    return crossing


def _far_tip(link: LinkGeometry, joint: np.ndarray, settings: RecognitionSettings) -> np.ndarray:
    """The free end of an end link: its axis endpoint away from ``joint``."""
    if link.roundness >= settings.round_ratio:
        # No reliable axis: straight through the centre, to the far side.
        return link.centre + _unit(link.centre - joint) * link.half_length
    return link.furthest_end(joint)


def _top_joint(axis_point: np.ndarray, upper: LinkGeometry) -> np.ndarray:
    """Hip or shoulder: the top end of the upper leg, unless it starts above the torso axis."""
    top_end = upper.nearest_end(axis_point)
    downward = _unit(upper.furthest_end(axis_point) - axis_point)
    along = float((top_end - axis_point) @ downward)
    return axis_point + max(0.0, along) * downward


#: A round torso's axis follows its legs' tops up to this slope (degrees); beyond, it is level.
_ROUND_TORSO_MAX_SLOPE = 30.0


def _round_torso_axis(
    torso: LinkGeometry, rear_upper: LinkGeometry, fore_upper: LinkGeometry
) -> LinkGeometry:
    """A round torso with its axis along the line through the tops of its upper legs.

    A circle's principal axis is noise; the line from hip to shoulder is the
    body's direction, tilted with the drawing. When that line is steep (legs
    drawn oddly), a level axis is the safer guess.
    """
    rear_top = rear_upper.nearest_end(torso.centre)
    fore_top = fore_upper.nearest_end(torso.centre)
    direction = fore_top - rear_top
    if float(np.linalg.norm(direction)) <= 1e-9 * max(torso.length, 1.0):
        return levelled(torso)
    direction = _unit(direction) * (1.0 if direction[0] >= 0 else -1.0)
    if abs(float(direction[1])) > np.sin(np.radians(_ROUND_TORSO_MAX_SLOPE)):
        return levelled(torso)
    return aligned(torso, direction)


def build_character(
    strokes: Sequence[Stroke],
    links: Sequence[LinkGeometry],
    contacts: Contacts,
    labelling: Labelling,
    settings: RecognitionSettings,
    jump_line_factor: float = 1.0,
) -> Character:
    """The :class:`~kiosk.sketch.model.Character` of a labelled drawing."""
    parts = labelling.parts

    torso = links[parts["torso"]]
    if torso.roundness >= settings.round_ratio:
        torso = _round_torso_axis(torso, links[parts["rear_upper"]], links[parts["fore_upper"]])

    def link(part: str) -> LinkGeometry:
        return torso if part == "torso" else links[parts[part]]

    def joint(first: str, second: str) -> np.ndarray:
        meeting = contacts.meeting[parts[first], parts[second]]
        return joint_between(link(first), link(second), meeting, settings)

    named: dict[str, np.ndarray] = {}
    ends: dict[str, np.ndarray] = {}
    root = joint("torso", "rear_upper")
    spine_3 = joint("torso", "fore_upper")
    torso_length = float(np.linalg.norm(spine_3 - root))
    if torso_length < 0.1 * link("torso").length:
        raise NotInterpretable(Reason.of("legs_together"))
    named["root"] = root
    named["spine_3"] = spine_3
    first, second = settings.spine_fractions[:2]
    named["spine_1"] = root + first * (spine_3 - root)
    named["spine_2"] = root + second * (spine_3 - root)
    named["neck"] = link("neck").nearest_end(joint("torso", "neck"))
    named["head"] = joint("neck", "head")
    ends["head_end"] = _far_tip(link("head"), named["head"], settings)
    tail_1 = link("tail").nearest_end(joint("torso", "tail"))
    tail_end = link("tail").furthest_end(tail_1)
    named["tail_1"] = tail_1
    for name, fraction in zip(
        ("tail_2", "tail_3", "tail_4"), settings.tail_fractions, strict=False
    ):
        named[name] = tail_1 + fraction * (tail_end - tail_1)
    ends["tail_end"] = tail_end
    for prefix, axis_point, names in (
        ("fore", spine_3, ("shoulder", "elbow", "wrist", "toe")),
        ("rear", root, ("hip", "knee", "hock", "toe")),
    ):
        top = _top_joint(axis_point, link(f"{prefix}_upper"))
        middle = joint(f"{prefix}_upper", f"{prefix}_lower")
        low = joint(f"{prefix}_lower", f"{prefix}_heel")
        toe = joint(f"{prefix}_heel", f"{prefix}_toes")
        toes_end = _far_tip(link(f"{prefix}_toes"), toe, settings)
        for side in ("near", "far"):
            for name, value in zip(names, (top, middle, low, toe), strict=True):
                named[f"{prefix}_{side}_{name}"] = value
            ends[f"{prefix}_{side}_toes_end"] = toes_end
    joints = np.array([named[n] for n in JOINT_NAMES], dtype=np.float64)
    end_array = np.array([ends[n] for n in END_NAMES], dtype=np.float64)
    ground_y = max(
        float(np.max(strokes[parts["fore_toes"]].points[:, 1])),
        float(np.max(strokes[parts["rear_toes"]].points[:, 1])),
    )
    torso_top = float(np.min(strokes[parts["torso"]].points[:, 1]))
    facing = labelling.facing
    return Character(
        strokes=list(strokes),  # the caller's list may grow; the character keeps its own
        parts=dict(parts),
        annotations={},
        facing=facing,
        joints=joints,
        ends=end_array,
        ground_y=ground_y,
        standing_height=ground_y - torso_top,
        torso_length=torso_length,
        bones=list(BONES),
        jump_line_factor=jump_line_factor,
        extra={"cost": labelling.cost},
    )
