"""Drawing a character in a pose: the visitor's strokes riding on the animated skeleton.

:func:`render_frame` draws, in this order, the ground line, the far legs
(copies of the drawn legs, in a shaded ink, behind everything), the body
parts and near legs, the annotations, and optionally the skeleton over them.
With ``body_fill`` the torso outline is filled first so the far legs pass
behind the body. ``scale`` and ``offset`` map drawing coordinates to the
surface (``screen = drawing * scale + offset``); :func:`fit_view` finds the
pair that shows a whole animation. Works on any pygame ``Surface``; needs no
display.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import pygame

from kiosk.animation.model import Animation, Pose
from kiosk.animation.skinning import Skin
from kiosk.app.draw import draw_stroke
from kiosk.sketch.model import END_NAMES, END_PARENTS, JOINT_INDEX, Character

__all__ = ["INK", "far_colour", "fit_view", "render_frame"]

Colour = tuple[int, int, int]

INK: Colour = (30, 30, 40)
GROUND: Colour = (150, 140, 120)
BONE: Colour = (220, 90, 40)
JOINT: Colour = (40, 110, 200)


def far_colour(ink: Colour) -> Colour:
    """The shade of the far legs: darker than light ink, greyer than ink that is already dark.

    Ink close to black cannot get visibly darker, so there the far legs are
    drawn in a lighter grey that reads as further away.
    """
    brightness = sum(ink) / 3.0
    if brightness >= 90.0:
        return (int(ink[0] * 0.6), int(ink[1] * 0.6), int(ink[2] * 0.6))
    return (
        int(ink[0] + (128 - ink[0]) * 0.55),
        int(ink[1] + (128 - ink[1]) * 0.55),
        int(ink[2] + (128 - ink[2]) * 0.55),
    )


def _is_closed(points: np.ndarray) -> bool:
    if len(points) < 8:
        return False
    perimeter = float(np.hypot(*np.diff(points, axis=0).T).sum())
    return float(np.hypot(*(points[-1] - points[0]))) < 0.2 * perimeter


def render_frame(
    surface: pygame.Surface,
    character: Character,
    skin: Skin,
    pose: Pose,
    *,
    show_skeleton: bool = False,
    offset: tuple[float, float] = (0.0, 0.0),
    scale: float = 1.0,
    colour: Colour = INK,
    far: Colour | None = None,
    width: float = 6.0,
    ground_line: bool = True,
    body_fill: Colour | None = None,
) -> None:
    """Draw ``character`` on ``pose`` onto ``surface`` (nothing else is cleared or filled)."""
    shift = np.asarray(offset, dtype=np.float64)
    strokes = skin.deform(pose)
    line_width = max(1.0, width * scale)
    if ground_line:
        y = float(character.ground_y * scale + shift[1])
        pygame.draw.line(
            surface, GROUND, (0, y), (surface.get_width(), y), max(1, round(scale * 2))
        )
    far_ink = far or far_colour(colour)
    order = [i for i, layer in enumerate(skin.layers) if layer.layer == "far"]
    order += [i for i, layer in enumerate(skin.layers) if layer.layer == "body"]
    order += [i for i, layer in enumerate(skin.layers) if layer.layer == "annotation"]
    for i in order:
        layer = skin.layers[i]
        points = strokes[i] * scale + shift
        if layer.layer == "far":
            draw_stroke(surface, points, skin.pressure[i], far_ink, line_width)
            continue
        if body_fill is not None and layer.part == "torso" and _is_closed(points):
            pygame.draw.polygon(surface, body_fill, [(float(x), float(y)) for x, y in points])
        draw_stroke(surface, points, skin.pressure[i], colour, line_width)
    if show_skeleton:
        _draw_skeleton(surface, character, pose, scale, shift)


def _draw_skeleton(
    surface: pygame.Surface, character: Character, pose: Pose, scale: float, shift: np.ndarray
) -> None:
    joints = pose.joints * scale + shift
    ends = pose.ends * scale + shift
    bones = [(joints[JOINT_INDEX[a]], joints[JOINT_INDEX[b]]) for a, b in character.bones]
    bones += [(joints[JOINT_INDEX[END_PARENTS[name]]], ends[k]) for k, name in enumerate(END_NAMES)]
    for a, b in bones:
        pygame.draw.line(surface, BONE, (float(a[0]), float(a[1])), (float(b[0]), float(b[1])), 2)
    for x, y in joints:
        pygame.draw.circle(surface, JOINT, (float(x), float(y)), max(2.0, 3.0 * scale))


def fit_view(
    character: Character,
    skin: Skin,
    poses: Iterable[Pose] | Animation,
    size: tuple[int, int],
    margin: float = 0.06,
) -> tuple[float, tuple[float, float]]:
    """``(scale, offset)`` that shows every pose's strokes and the ground line inside ``size``."""
    frames = poses.frames if isinstance(poses, Animation) else list(poses)
    lows, highs = [], []
    step = max(1, len(frames) // 40)
    for pose in frames[::step] + frames[-1:]:
        points = np.vstack(skin.deform(pose))
        lows.append(points.min(axis=0))
        highs.append(points.max(axis=0))
    if not lows:
        points = np.vstack([s.points for s in character.strokes])
        lows, highs = [points.min(axis=0)], [points.max(axis=0)]
    low = np.min(lows, axis=0)
    high = np.max(highs, axis=0)
    high[1] = max(high[1], character.ground_y)
    extent = np.maximum(high - low, 1.0)
    width, height = size
    usable = np.array([width, height], dtype=np.float64) * (1.0 - 2.0 * margin)
    scale = float(min(usable / extent))
    centre = (low + high) / 2.0
    offset = np.array([width, height], dtype=np.float64) / 2.0 - centre * scale
    return scale, (float(offset[0]), float(offset[1]))
