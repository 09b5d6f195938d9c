"""Drawing a character in a pose: the visitor's strokes riding on the animated skeleton.

:func:`render_frame` draws, in this order, the ground line, the far legs
(copies of the drawn legs, in a shaded ink, behind everything), the body
parts and near legs, the annotations, and optionally the skeleton over them.
Strokes are drawn with :func:`kiosk.app.draw.draw_stroke` (the canvas's own
look) when ``fast`` is false; by default a cheaper pen of the same shape is
used (a line per segment at the pressure's width, a disc at every point for
round joins, anti-aliased outlines), because ``draw_stroke`` costs about
0.3 ms per stroke whatever its length and a cat with its far legs is twenty
strokes: too much for a 60 Hz display.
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

__all__ = ["INK", "far_colour", "fit_view", "render_frame", "stage_view"]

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
    fast: bool = True,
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
    queue: list[tuple[np.ndarray, np.ndarray | None, Colour]] = []
    for i in order:
        layer = skin.layers[i]
        points = strokes[i] * scale + shift
        ink = far_ink if layer.layer == "far" else colour
        if body_fill is not None and layer.part == "torso" and _is_closed(points):
            # Filled before the body's own strokes, after the far legs: they pass behind.
            if fast:
                _fast_strokes(surface, queue, line_width)
                queue = []
            pygame.draw.polygon(surface, body_fill, [(float(x), float(y)) for x, y in points])
        if fast:
            queue.append((points, skin.pressure[i], ink))
        else:
            draw_stroke(surface, points, skin.pressure[i], ink, line_width)
    _fast_strokes(surface, queue, line_width)
    if show_skeleton:
        _draw_skeleton(surface, character, pose, scale, shift)


def _fast_strokes(
    surface: pygame.Surface,
    strokes: list[tuple[np.ndarray, np.ndarray | None, Colour]],
    width: float,
) -> None:
    """Strokes shaped like :func:`draw_stroke`'s, geometry for all of them in one numpy pass.

    Each stroke is a thick polyline per run of equal whole-pixel width, a disc
    at its ends and wherever it turns sharply, and anti-aliased outlines.
    """
    strokes = [(p, f, c) for p, f, c in strokes if len(p)]
    if not strokes:
        return
    sizes = np.array([len(p) for p, _, _ in strokes])
    ends = np.cumsum(sizes)
    starts = ends - sizes
    points = np.vstack([p for p, _, _ in strokes])
    pressure = np.concatenate(
        [np.ones(len(p)) if f is None else np.asarray(f, dtype=np.float64) for p, f, _ in strokes]
    )
    radii = np.maximum(width / 2.0 * np.clip(pressure, 0.15, 1.0), 0.5)
    steps = np.diff(points, axis=0)
    inside = np.ones(len(steps), dtype=bool)
    inside[ends[:-1] - 1] = False  # no segment from one stroke to the next
    lengths = np.maximum(np.hypot(steps[:, 0], steps[:, 1]), 1e-9)
    normals = np.c_[-steps[:, 1], steps[:, 0]] / lengths[:, None]
    normals[~inside] = 0.0
    vertex = np.zeros_like(points)
    vertex[:-1] += normals
    vertex[1:] += normals
    vertex /= np.maximum(np.hypot(vertex[:, 0], vertex[:, 1]), 1e-9)[:, None]
    offsets = vertex * (radii[:, None] - 0.5)
    outer = (points + offsets).tolist()
    inner = (points - offsets).tolist()
    listed = points.tolist()
    widths = np.maximum(1, np.rint(radii[:-1] + radii[1:])).astype(int)
    # Discs at the ends and where the stroke turns; where it runs nearly straight the
    # thick segments already overlap.
    turning = np.ones(len(points), dtype=bool)
    turning[1:-1] = np.einsum("nd,nd->n", normals[:-1], normals[1:]) < 0.8
    turning[starts] = True
    turning[ends - 1] = True
    round_joins = radii >= 1.5
    discs = np.flatnonzero(turning & round_joins).tolist()
    disc_radii = radii.tolist()
    change = np.flatnonzero(np.diff(widths) != 0) + 1
    line_breaks = np.unique(np.r_[change, starts[1:], ends[:-1] - 1])
    lines, aalines, circle = pygame.draw.lines, pygame.draw.aalines, pygame.draw.circle
    disc = 0
    for k, (_, _, colour) in enumerate(strokes):
        first, last = int(starts[k]), int(ends[k])
        if last - first == 1:
            circle(surface, colour, listed[first], disc_radii[first])
            continue
        # Runs of equal width inside this stroke's segments first .. last - 2.
        cuts = line_breaks[(line_breaks > first) & (line_breaks < last - 1)].tolist()
        for a, b in zip([first, *cuts], [*cuts, last - 1], strict=True):
            lines(surface, colour, False, listed[a : b + 1], int(widths[a]))
        while disc < len(discs) and discs[disc] < last:
            circle(surface, colour, listed[discs[disc]], disc_radii[discs[disc]])
            disc += 1
        if round_joins[first]:
            aalines(surface, colour, False, outer[first:last])
            aalines(surface, colour, False, inner[first:last])
        else:
            aalines(surface, colour, False, listed[first:last])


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


def stage_view(
    character: Character,
    skin: Skin,
    poses: Iterable[Pose] | Animation,
    stage: tuple[int, int, int, int],
    margin: float = 0.03,
) -> tuple[float, tuple[float, float]]:
    """``(scale, offset)`` that keeps the whole animation on the ``stage`` rectangle.

    ``stage`` is (left, top, width, height) on the surface. The drawing stays
    exactly where it was drawn (scale 1, no offset) whenever the animation fits;
    otherwise it is shrunk about the ground line, which stays put, and centred
    across, so a doodle that runs off the screen never takes the animal with it.
    """
    frames = poses.frames if isinstance(poses, Animation) else list(poses)
    step = max(1, len(frames) // 40)
    chosen = frames[::step] + frames[-1:]
    points = (
        np.vstack([np.vstack(skin.deform(pose)) for pose in chosen])
        if chosen
        else np.vstack([s.points for s in character.strokes])
    )
    low, high = points.min(axis=0), points.max(axis=0)
    left, top, width, _height = stage
    pad = margin * width
    room_x = (left + pad, left + width - pad)
    room_top = top + pad
    ground = character.ground_y
    if low[0] >= room_x[0] and high[0] <= room_x[1] and low[1] >= room_top:
        return 1.0, (0.0, 0.0)
    scale = min(
        1.0,
        (room_x[1] - room_x[0]) / max(high[0] - low[0], 1.0),
        (ground - room_top) / max(ground - low[1], 1.0),
    )
    if scale == 1.0:
        # It fits once moved across: move it no further than needed.
        shift_x = min(max(0.0, room_x[0] - low[0]), room_x[1] - high[0])
    else:
        centre = (low[0] + high[0]) / 2.0
        shift_x = (room_x[0] + room_x[1]) / 2.0 - centre * scale
    return float(scale), (float(shift_x), float(ground * (1.0 - scale)))
