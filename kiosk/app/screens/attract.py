"""Attract mode: an invitation to draw, the twelve parts drawn one by one, the gallery.

The demonstration cat is built in (its twelve links along a hand-placed
skeleton, in a unit box) so attract mode has something to show on a fresh
machine; visitors' animations from the gallery loop beside it.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pygame

from kiosk.app.draw import draw_stroke
from kiosk.app.screens.common import (
    BACKGROUND,
    BAR,
    GROUND,
    INK,
    LIVE_INK,
    Painter,
    motion_colour,
)
from kiosk.app.state import VisitView
from kiosk.sketch.model import PART_NAMES

#: Seconds per part in the demonstration, and the pause after the twelfth.
PART_SECONDS = 0.45
DOODLE_SECONDS = 2.0
HOLD_SECONDS = 1.5

# The demonstration cat in a 1.0 x 0.6 box (x right, y down), facing right.
_J = {
    "root": (0.25, 0.30),
    "spine_3": (0.70, 0.30),
    "neck": (0.72, 0.27),
    "head": (0.80, 0.15),
    "head_end": (0.95, 0.18),
    "tail_1": (0.22, 0.28),
    "tail_end": (0.05, 0.10),
    "fore_shoulder": (0.67, 0.30),
    "fore_elbow": (0.67, 0.45),
    "fore_wrist": (0.66, 0.56),
    "fore_toe": (0.67, 0.60),
    "fore_toes_end": (0.73, 0.60),
    "rear_hip": (0.28, 0.30),
    "rear_knee": (0.32, 0.45),
    "rear_hock": (0.27, 0.56),
    "rear_toe": (0.28, 0.60),
    "rear_toes_end": (0.34, 0.60),
}
_LINKS = {
    "head": ("head", "head_end"),
    "neck": ("neck", "head"),
    "torso": ("root", "spine_3"),
    "tail": ("tail_1", "tail_end"),
    "fore_upper": ("fore_shoulder", "fore_elbow"),
    "fore_lower": ("fore_elbow", "fore_wrist"),
    "fore_heel": ("fore_wrist", "fore_toe"),
    "fore_toes": ("fore_toe", "fore_toes_end"),
    "rear_upper": ("rear_hip", "rear_knee"),
    "rear_lower": ("rear_knee", "rear_hock"),
    "rear_heel": ("rear_hock", "rear_toe"),
    "rear_toes": ("rear_toe", "rear_toes_end"),
}
#: The order a visitor is shown: body first, then head, tail and legs.
DEMO_ORDER = (
    "torso", "neck", "head", "tail",
    "fore_upper", "fore_lower", "fore_heel", "fore_toes",
    "rear_upper", "rear_lower", "rear_heel", "rear_toes",
)  # fmt: skip
assert sorted(DEMO_ORDER) == sorted(PART_NAMES)


@lru_cache(maxsize=1)
def demo_strokes() -> dict[str, np.ndarray]:
    """Each part's polyline ``(N, 2) float`` in the unit box."""
    out: dict[str, np.ndarray] = {}
    for part, (a_name, b_name) in _LINKS.items():
        a, b = np.array(_J[a_name]), np.array(_J[b_name])
        if part in ("torso", "head"):
            angle = np.linspace(0, 2 * np.pi, 48)
            centre = (a + b) / 2
            half = np.linalg.norm(b - a) / 2 + (0.04 if part == "torso" else 0.0)
            tall = 0.09 if part == "torso" else 0.05
            out[part] = np.c_[centre[0] + half * np.cos(angle), centre[1] + tall * np.sin(angle)]
        else:
            out[part] = a + np.outer(np.linspace(0, 1, 12), b - a)
    return out


#: The demonstration cat takes this share of its box's width; the doodle the rest.
CAT_SHARE = 0.55


def _demo_placement(box: pygame.Rect) -> tuple[float, np.ndarray]:
    """``(scale, origin)`` putting the unit-box cat at the left of ``box``."""
    scale = min(box.width * CAT_SHARE, box.height / 0.62)
    origin = np.array([float(box.left), box.top + (box.height - 0.62 * scale) / 2])
    return scale, origin


def _demo_doodle(box: pygame.Rect, ground_y: float, height: float) -> np.ndarray:
    """Two walking bumps then a jump, from the cat's nose to the box's right edge (pixels)."""
    start = box.left + box.width * CAT_SHARE * 0.95
    u = np.linspace(0.0, 1.0, 160)
    bumps = 0.18 * height * np.abs(np.sin(u * 2 * np.pi / 0.55))
    jump = 1.1 * height * np.sin(np.clip((u - 0.55) / 0.45, 0, 1) * np.pi)
    rise = np.where(u < 0.55, bumps, jump)
    return np.c_[start + u * (box.right - start), ground_y - 3 - rise]


def _draw_demo(
    surface: pygame.Surface, view: VisitView, painter: Painter, box: pygame.Rect, t: float
) -> None:
    strokes = demo_strokes()
    scale, origin = _demo_placement(box)
    ground_y = origin[1] + 0.605 * scale
    pygame.draw.line(surface, GROUND, (box.left, ground_y), (box.right, ground_y), painter.px(3))
    parts_time = PART_SECONDS * len(DEMO_ORDER)
    shown = min(len(DEMO_ORDER), int(t / PART_SECONDS) + 1)
    width = max(3.0, view.config.display.stroke_width * 0.8)
    drawing = t < parts_time
    finished = shown - 1 if drawing else shown
    # The finished parts come from a cached layer; only the part being drawn is drawn anew.
    layer = _demo_layer(painter, box, surface.get_size(), finished, width)
    surface.blit(layer, box.topleft, pygame.Rect(box.topleft, box.size))
    if drawing:
        index = shown - 1
        points = origin + strokes[DEMO_ORDER[index]] * scale
        fraction = (t - index * PART_SECONDS) / PART_SECONDS
        points = points[: max(2, int(len(points) * min(1.0, fraction * 1.4)))]
        draw_stroke(surface, points, None, INK, width)
    if t < parts_time:
        part = DEMO_ORDER[shown - 1]
        label = f"{shown}. {view.texts.part(part)}"
        painter.texts.blit_centered(
            surface,
            label,
            painter.px(44),
            LIVE_INK,
            (box.centerx, box.bottom - painter.px(10)),
            bold=True,
        )
        caption = view.texts.get("attract.demo")
    else:
        doodle = _demo_doodle(box, ground_y, 0.3 * scale)
        fraction = min(1.0, (t - parts_time) / DOODLE_SECONDS)
        count = max(2, int(len(doodle) * fraction))
        draw_stroke(surface, doodle[:count], None, motion_colour("walk"), width)
        caption = view.texts.get("attract.demo_motion")
    painter.texts.blit_centered(
        surface, caption, painter.px(38), INK, (box.centerx, box.top - painter.px(10))
    )


def _demo_layer(
    painter: Painter, box: pygame.Rect, size: tuple[int, int], count: int, width: float
) -> pygame.Surface:
    """The first ``count`` demonstration parts drawn in ``box`` (cached per count)."""
    cache = painter.demo_layers
    key = (tuple(box), count)
    layer = cache.get(key)
    if layer is None:
        if len(cache) > 2 * len(DEMO_ORDER) + 2:
            cache.clear()
        layer = pygame.Surface(size)
        layer.set_colorkey(_LAYER_KEY)
        layer.fill(_LAYER_KEY)
        strokes = demo_strokes()
        scale, origin = _demo_placement(box)
        for part in DEMO_ORDER[:count]:
            draw_stroke(layer, origin + strokes[part] * scale, None, INK, width)
        cache[key] = layer
    return layer


_LAYER_KEY = (BACKGROUND[0], BACKGROUND[1], BACKGROUND[2] + 1)


def demo_duration() -> float:
    return PART_SECONDS * len(DEMO_ORDER) + DOODLE_SECONDS + HOLD_SECONDS


def _draw_gallery(
    surface: pygame.Surface, view: VisitView, painter: Painter, box: pygame.Rect, t: float
) -> bool:
    """The gallery's animations, one after the other, in ``box``; False: none to show.

    Decoded ahead on the previews' worker (the one shown and the next): a
    loop iteration never waits for a file. Until the first is decoded the
    box stays empty (the layout does not jump when it arrives); an entry
    not decoded yet when its turn comes leaves the one before on show.
    """
    previews = painter.previews
    if view.gallery is None or previews is None or not view.show_gallery:
        return False
    entries = previews.entries()
    if not entries:
        return False
    seconds = view.config.gallery.attract_seconds
    turn = int(t / seconds)
    entry = entries[turn % len(entries)]
    previews.want([entry, entries[(turn + 1) % len(entries)]])
    preview = previews.preview(entry)
    if preview is not None:
        painter.gallery_shown = preview
    preview = painter.gallery_shown
    if preview is not None and not preview.frames:
        return False  # unreadable: the demonstration alone
    painter.texts.blit_centered(
        surface,
        view.texts.get("attract.gallery"),
        painter.px(34),
        INK,
        (box.centerx, box.top - painter.px(10)),
    )
    if preview is None:
        return True  # the first one is being decoded: its place is kept
    frames, fps = preview.frames, preview.fps
    frame = frames[int(t * fps) % len(frames)]
    scale = min(box.width / frame.get_width(), box.height / frame.get_height())
    size = (max(1, int(frame.get_width() * scale)), max(1, int(frame.get_height() * scale)))
    shown = pygame.transform.scale(frame, size)
    rect = shown.get_rect(center=box.center)
    surface.blit(shown, rect)
    pygame.draw.rect(surface, BAR, rect.inflate(6, 6), 3)
    return True


def render(surface: pygame.Surface, view: VisitView, painter: Painter) -> None:
    layout = view.layout
    surface.fill(BACKGROUND)
    t = view.now - view.attract_since
    painter.title_bar(surface, view.texts.get("attract.title"))
    canvas = layout.canvas
    margin = painter.px(60)
    half = pygame.Rect(
        canvas.left + margin,
        canvas.top + margin * 2,
        canvas.width // 2 - 2 * margin,
        canvas.height - 3 * margin,
    )
    right = half.move(canvas.width // 2, 0)
    if not _draw_gallery(surface, view, painter, right, t):
        half = pygame.Rect(
            canvas.left + canvas.width // 4, half.top, canvas.width // 2, half.height
        )
    _draw_demo(surface, view, painter, half, t % demo_duration())
    # The invitation, gently pulsing, over the whole bottom.
    bar = layout.bottom_bar
    pygame.draw.rect(surface, BAR, bar)
    pulse = 0.5 + 0.5 * math.sin(t * 2 * math.pi / 2.0)
    # One cached rendering, faded in and out (a new colour each frame would re-render the text).
    text = painter.texts.render(
        view.texts.get("attract.invitation"), painter.px(56), (255, 230, 170), True
    )
    text.set_alpha(int(150 + 105 * pulse))
    surface.blit(text, text.get_rect(center=bar.center))
    text.set_alpha(None)
