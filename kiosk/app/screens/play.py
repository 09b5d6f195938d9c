"""Play: the drawing riding on its animated skeleton, and what to do next."""

from __future__ import annotations

import pygame

from kiosk.app.screens.common import BACKGROUND, GROUND, INK, Painter, motion_colour
from kiosk.app.state import VisitView


def render(surface: pygame.Surface, view: VisitView, painter: Painter) -> None:
    texts = view.texts
    layout = view.layout
    surface.fill(BACKGROUND)
    painter.title_bar(surface, texts.get("play.title"))
    character = view.character
    if character is not None:
        ground_y = character.ground_y
        pygame.draw.line(surface, GROUND, (0, ground_y), (layout.width, ground_y), painter.px(4))
        pose = view.pose
        painter.animal(surface, view)
        if pose is not None and 0 <= pose.segment < len(view.segments):
            kind = view.segments[pose.segment].type
            painter.texts.blit_centered(
                surface,
                texts.motion(kind),
                painter.px(40),
                motion_colour(kind),
                (layout.width // 2, layout.canvas.top + painter.px(170)),
                bold=True,
            )
        if view.species_text:
            # Left of the species buttons, on the first line of the stage.
            left = min(
                (b.rect.left for b in view.buttons if b.name.startswith("species_")),
                default=layout.width,
            )
            painter.texts.blit_centered(
                surface,
                view.species_text,
                painter.px(34),
                INK,
                (left // 2, layout.canvas.top + painter.px(68)),
            )
    # The bars again on top: a jump may carry the drawing over them.
    painter.title_bar(surface, texts.get("play.title"))
    painter.bottom_bar(surface)
    painter.buttons(surface, view)
