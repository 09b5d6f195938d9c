"""The kiosk's screens: each draws one phase of the visit from a frozen view of it.

:func:`render` picks the screen for the visit's phase and draws the
overlays (idle countdown, friendly error message, PIN keypad) on top.
Screens only read the frozen :class:`~kiosk.app.state.VisitView`; they
cannot change the visit. They draw on any
``pygame.Surface`` and need no display.
"""

from __future__ import annotations

import pygame

from kiosk.app.screens import attract, drawing, motion, overlays, play
from kiosk.app.screens.common import BACKGROUND, Painter
from kiosk.app.state import Phase, VisitView

__all__ = ["render", "render_fallback"]


def render(surface: pygame.Surface, view: VisitView, painter: Painter) -> None:
    """The whole frame for the visit's current state."""
    if view.phase is Phase.ATTRACT:
        attract.render(surface, view, painter)
    elif view.phase in (Phase.DRAW, Phase.DECORATE):
        drawing.render(surface, view, painter)
    elif view.phase is Phase.MOTION:
        motion.render(surface, view, painter)
    else:
        play.render(surface, view, painter)
    overlays.render(surface, view, painter)


def render_fallback(surface: pygame.Surface, text: str, painter: Painter) -> None:
    """A plain frame with the friendly ``text``, for when a screen itself failed."""
    surface.fill(BACKGROUND)
    overlays.message(surface, painter, text)
