"""Draw the motion: the animal (moving along the doodle as it is drawn), its ground and
jump lines, the doodle coloured by segment."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pygame

from kiosk.app.draw import draw_stroke
from kiosk.app.screens.common import (
    BACKGROUND,
    FAINT,
    GROUND,
    HINT,
    INK,
    JUMP_LINE,
    Painter,
    motion_colour,
)
from kiosk.app.state import VisitView
from kiosk.doodle.model import Segment


def draw_segments(
    surface: pygame.Surface, view: VisitView, painter: Painter, segments: Sequence[Segment]
) -> None:
    """Each segment's part of the doodle in its motion's colour, with a small label."""
    width = view.config.display.stroke_width + 2
    for segment in segments:
        color = motion_colour(segment.type)
        path = segment.path
        if len(path) >= 2:
            draw_stroke(surface, path, None, color, width)
            top = path[int(np.argmin(path[:, 1]))]
            anchor = (int(np.mean(path[:, 0])), int(top[1]) - painter.px(28))
        else:
            y = view.character.ground_y if view.character is not None else 0.0
            anchor = (int((segment.x_start + segment.x_end) / 2), int(y) + painter.px(30))
        painter.texts.blit_centered(
            surface, view.texts.motion(segment.type), painter.px(30), color, anchor, bold=True
        )


def render(surface: pygame.Surface, view: VisitView, painter: Painter) -> None:
    texts = view.texts
    layout = view.layout
    surface.fill(BACKGROUND)
    painter.title_bar(surface, texts.get("motion.title"))
    character = view.character
    if character is not None:
        ground_y = character.ground_y
        jump_y = view.config.doodle.jump_line_factor
        jump_y = ground_y - jump_y * character.standing_height
        pygame.draw.line(surface, GROUND, (0, ground_y), (layout.width, ground_y), painter.px(4))
        painter.line_label(surface, texts.get("motion.ground"), GROUND, ground_y)
        painter.dashed_line(surface, JUMP_LINE, jump_y, 0, layout.width, painter.px(3))
        painter.line_label(surface, texts.get("motion.jump_line"), JUMP_LINE, jump_y)
        if view.pose is None:
            painter.ink_layer(surface, view, character.strokes, "character")
    for stroke in view.doodle:
        draw_stroke(surface, stroke.points, None, FAINT, view.config.display.stroke_width)
    draw_segments(surface, view, painter, view.segments)
    if view.live:
        painter.live_ink(surface, view)
        draw_segments(surface, view, painter, view.partial_segments)
    if character is not None and view.pose is not None:
        # Played along the doodle while it is drawn, over the ink.
        painter.animal(surface, view)
    canvas = layout.canvas
    message = view.hint or (texts.get("motion.soon") if view.playing_soon else None)
    if message is None and not view.doodle and not view.live:
        message = texts.get("motion.hint")
    if message:
        color = HINT if view.hint else INK
        painter.wrapped(
            surface,
            message,
            painter.px(36),
            color,
            pygame.Rect(
                canvas.left + painter.px(40),
                canvas.top + painter.px(20),
                canvas.width - painter.px(80),
                200,
            ),
            center=True,
        )
    painter.bottom_bar(surface)
    painter.buttons(surface, view)
