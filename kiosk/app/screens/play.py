"""Play: the drawing riding on its animated skeleton, and what to do next."""

from __future__ import annotations

import weakref
from typing import TYPE_CHECKING

import pygame

from kiosk.animation.model import Animation
from kiosk.app.screens.common import BACKGROUND, GROUND, INK, MOTION_COLORS, Painter

if TYPE_CHECKING:
    from kiosk.app.visit import KioskApp


_views: weakref.WeakKeyDictionary[Animation, tuple[float, tuple[float, float]]] = (
    weakref.WeakKeyDictionary()
)


def _view(app: KioskApp) -> tuple[float, tuple[float, float]]:
    """The stage view of the current animation, worked out once per animation."""
    animation = app.animation
    if animation is None or app.character is None:
        return 1.0, (0.0, 0.0)
    view = _views.get(animation)
    if view is None:
        canvas = app.layout.canvas
        stage = (canvas.left, canvas.top, canvas.width, canvas.height)
        view = app.pipeline.stage_view(app.character, app.skin, animation, stage)
        _views[animation] = view
    return view


def render(surface: pygame.Surface, app: KioskApp, painter: Painter) -> None:
    texts = app.texts
    layout = app.layout
    surface.fill(BACKGROUND)
    painter.title_bar(surface, texts.get("play.title"))
    character = app.character
    if character is not None:
        ground_y = character.ground_y
        pygame.draw.line(surface, GROUND, (0, ground_y), (layout.width, ground_y), painter.px(4))
        pose = app.current_pose()
        app.pipeline.render_character(
            surface,
            character,
            app.skin,
            pose,
            app.config.display.stroke_width,
            view=_view(app),
        )
        if pose is not None and 0 <= pose.segment < len(app.segments):
            kind = app.segments[pose.segment].type
            painter.texts.blit_centered(
                surface,
                texts.motion(kind),
                painter.px(40),
                MOTION_COLORS.get(kind, INK),
                (layout.width // 2, layout.canvas.top + painter.px(40)),
                bold=True,
            )
    # The bars again on top: a jump may carry the drawing over them.
    painter.title_bar(surface, texts.get("play.title"))
    painter.bottom_bar(surface)
    painter.buttons(surface, app)
