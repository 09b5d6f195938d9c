"""The kiosk's screens: each draws one phase of the visit from the :class:`KioskApp` state.

:func:`render` picks the screen for the visit's phase and draws the overlays
(idle countdown, friendly error message, PIN keypad) on top. Screens only
read the visit's state; they never change it. They draw on any
``pygame.Surface`` and need no display.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pygame

from kiosk.app.screens import attract, drawing, motion, overlays, play
from kiosk.app.screens.common import BACKGROUND, Painter

if TYPE_CHECKING:
    from kiosk.app.visit import KioskApp

__all__ = ["render", "render_fallback"]


def render(surface: pygame.Surface, app: KioskApp) -> None:
    """The whole frame for the visit's current state."""
    from kiosk.app.visit import Phase

    painter = Painter.of(app)
    if app.phase is Phase.ATTRACT:
        attract.render(surface, app, painter)
    elif app.phase in (Phase.DRAW, Phase.DECORATE):
        drawing.render(surface, app, painter)
    elif app.phase is Phase.MOTION:
        motion.render(surface, app, painter)
    else:
        play.render(surface, app, painter)
    overlays.render(surface, app, painter)


def render_fallback(surface: pygame.Surface, app: KioskApp) -> None:
    """A plain frame with the friendly message, for when a screen itself failed."""
    surface.fill(BACKGROUND)
    painter = Painter.of(app)
    overlays.message(surface, app, painter, app.texts.get("error.sorry"))
