"""The mouse pointer: hidden while a pen draws and in kiosk mode, shown for the mouse fallback.

:class:`Cursor` changes the pointer only when the wanted visibility changes,
and only on a real display (offscreen surfaces in tests have no pointer).
"""

from __future__ import annotations

import pygame

from kiosk.lockdown import cursor_visible

__all__ = ["Cursor"]


class Cursor:
    """Shows or hides the system pointer for the pen ``source`` in use."""

    def __init__(self, hide_cursor: bool, kiosk_mode: bool) -> None:
        self.hide_cursor = hide_cursor
        self.kiosk_mode = kiosk_mode
        self.visible: bool | None = None

    def follow(self, source: str) -> None:
        """Make the pointer visible or not for ``source``."""
        visible = cursor_visible(source, self.hide_cursor, self.kiosk_mode)
        if visible == self.visible or not pygame.display.get_init():
            return
        if pygame.display.get_surface() is None:
            return
        try:
            pygame.mouse.set_visible(visible)
            self.visible = visible
        except pygame.error:
            pass
