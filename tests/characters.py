"""A hand-built cat :class:`~kiosk.sketch.model.Character` with known joints, for tests.

Built without the recogniser, so the doodle and animation tests do not
depend on it: every joint is placed by hand and the twelve strokes are drawn
along the links. ``make_cat`` scales, moves and mirrors it.
"""

from __future__ import annotations

import numpy as np

from kiosk.sketch.model import END_NAMES, JOINT_NAMES, PART_NAMES, Character
from kiosk.strokes import Stroke

# Right-facing cat, y down, ground line at y = 800, torso top at 505 (H = 295).
_JOINTS: dict[str, tuple[float, float]] = {
    "root": (500, 560),
    "spine_1": (600, 560),
    "spine_2": (700, 560),
    "spine_3": (800, 560),
    "neck": (810, 540),
    "head": (870, 460),
    "tail_1": (480, 545),
    "tail_2": (447.5, 516.25),
    "tail_3": (415, 487.5),
    "tail_4": (382.5, 458.75),
    "fore_near_shoulder": (780, 560),
    "fore_near_elbow": (780, 660),
    "fore_near_wrist": (775, 750),
    "fore_near_toe": (780, 795),
    "rear_near_hip": (520, 560),
    "rear_near_knee": (545, 660),
    "rear_near_hock": (510, 750),
    "rear_near_toe": (515, 795),
}
for _name in list(_JOINTS):
    if "_near_" in _name:
        _JOINTS[_name.replace("_near_", "_far_")] = _JOINTS[_name]

_ENDS: dict[str, tuple[float, float]] = {
    "head_end": (950, 480),
    "tail_end": (350, 430),
    "fore_near_toes_end": (820, 800),
    "rear_near_toes_end": (555, 800),
}
_ENDS["fore_far_toes_end"] = _ENDS["fore_near_toes_end"]
_ENDS["rear_far_toes_end"] = _ENDS["rear_near_toes_end"]

# Each part's link, as (from, to) positions along which its stroke is drawn.
_LINKS: dict[str, tuple[str, str]] = {
    "head": ("head", "head_end"),
    "neck": ("neck", "head"),
    "torso": ("root", "spine_3"),
    "tail": ("tail_1", "tail_end"),
    "fore_upper": ("fore_near_shoulder", "fore_near_elbow"),
    "fore_lower": ("fore_near_elbow", "fore_near_wrist"),
    "fore_heel": ("fore_near_wrist", "fore_near_toe"),
    "fore_toes": ("fore_near_toe", "fore_near_toes_end"),
    "rear_upper": ("rear_near_hip", "rear_near_knee"),
    "rear_lower": ("rear_near_knee", "rear_near_hock"),
    "rear_heel": ("rear_near_hock", "rear_near_toe"),
    "rear_toes": ("rear_near_toe", "rear_near_toes_end"),
}


def _position(name: str) -> np.ndarray:
    return np.array(_JOINTS[name] if name in _JOINTS else _ENDS[name], dtype=float)


def _link_stroke(part: str, start_time: float) -> Stroke:
    a, b = (_position(n) for n in _LINKS[part])
    if part == "torso":
        # An ellipse around the torso bone reaching up to y = 505 (the torso top).
        angle = np.linspace(0, 2 * np.pi, 61)
        centre = (a + b) / 2
        points = np.c_[centre[0] + 170 * np.cos(angle), centre[1] + 55 * np.sin(angle)]
    elif part == "head":
        angle = np.linspace(0, 2 * np.pi, 40)
        centre = (a + b) / 2
        axis = (b - a) / 2
        normal = np.array([-axis[1], axis[0]]) * 0.5
        points = centre + np.outer(np.cos(angle), axis) + np.outer(np.sin(angle), normal)
    else:
        points = a + np.outer(np.linspace(0, 1, 20), b - a)
    times = start_time + np.arange(len(points)) / 200.0
    return Stroke.from_points(points, times)


def make_cat(
    scale: float = 1.0, offset: tuple[float, float] = (0.0, 0.0), facing: str = "right"
) -> Character:
    """The hand-built cat, scaled about the origin, moved by ``offset``, mirrored for ``left``.

    Strokes are in :data:`~kiosk.sketch.model.PART_NAMES` order, so
    ``parts[name] == PART_NAMES.index(name)``; a right-facing cat at scale 1
    has ``ground_y == 800``, ``standing_height == 295``, ``torso_length == 300``.
    """
    sign = 1.0 if facing == "right" else -1.0

    def place(p: np.ndarray) -> np.ndarray:
        q = np.array(p, dtype=float) * scale
        q[..., 0] *= sign
        return q + np.asarray(offset, dtype=float)

    strokes = []
    t = 0.0
    for part in PART_NAMES:
        s = _link_stroke(part, t)
        strokes.append(Stroke(place(s.points), s.times, s.pressure))
        t = float(s.times[-1]) + 0.3
    joints = place(np.array([_JOINTS[n] for n in JOINT_NAMES], dtype=float))
    ends = place(np.array([_ENDS[n] for n in END_NAMES], dtype=float))
    ground_y = 800.0 * scale + offset[1]
    return Character(
        strokes=strokes,
        parts={name: i for i, name in enumerate(PART_NAMES)},
        annotations={},
        facing="right" if facing == "right" else "left",
        joints=joints,
        ends=ends,
        ground_y=ground_y,
        standing_height=295.0 * scale,
        torso_length=300.0 * scale,
    )
