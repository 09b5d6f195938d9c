"""Big pen-friendly widgets: buttons a visitor hits with a pen tip, drawn the same everywhere.

A :class:`Button` is a named rectangle with a text key; :func:`button_at`
finds the one under the pen. Rendering caches text surfaces, because texts
are the same frame after frame. Works on any ``pygame.Surface``; needs only
``pygame.font``, no display.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass

import pygame

__all__ = ["Button", "TextCache", "button_at", "draw_button"]

Color = tuple[int, int, int]

BUTTON_FACE: Color = (245, 245, 240)
BUTTON_EDGE: Color = (60, 60, 70)
BUTTON_TEXT: Color = (30, 30, 40)
PRIMARY_FACE: Color = (255, 140, 40)
PRIMARY_TEXT: Color = (255, 255, 255)
PRESSED_FACE: Color = (200, 220, 255)
DISABLED_TEXT: Color = (170, 170, 170)


@dataclass(frozen=True)
class Button:
    """``name`` is what the visit acts on; ``text`` the key of its label in the texts."""

    name: str
    text: str
    rect: pygame.Rect
    primary: bool = False
    enabled: bool = True

    def contains(self, x: float, y: float) -> bool:
        return bool(self.rect.collidepoint(x, y))


def button_at(buttons: Sequence[Button], x: float, y: float) -> Button | None:
    """The enabled button under ``(x, y)``, if any."""
    for button in buttons:
        if button.enabled and button.contains(x, y):
            return button
    return None


class TextCache:
    """Rendered text surfaces by (text, size, colour), the least recently used dropped first."""

    def __init__(self, capacity: int = 256) -> None:
        if not pygame.font.get_init():
            pygame.font.init()
        self._fonts: dict[int, pygame.font.Font] = {}
        self._surfaces: OrderedDict[tuple[str, int, Color, bool], pygame.Surface] = OrderedDict()
        self.capacity = capacity

    def font(self, size: int) -> pygame.font.Font:
        if size not in self._fonts:
            self._fonts[size] = pygame.font.Font(None, size)
        return self._fonts[size]

    def render(self, text: str, size: int, color: Color, bold: bool = False) -> pygame.Surface:
        key = (text, size, color, bold)
        surface = self._surfaces.get(key)
        if surface is None:
            font = self.font(size)
            font.bold = bold
            surface = font.render(text, True, color)
            font.bold = False
            self._surfaces[key] = surface
            if len(self._surfaces) > self.capacity:
                self._surfaces.popitem(last=False)
        else:
            self._surfaces.move_to_end(key)
        return surface

    def wrap(self, text: str, size: int, width: int) -> list[str]:
        """``text`` broken into lines no wider than ``width`` pixels."""
        font = self.font(size)
        lines: list[str] = []
        line = ""
        for word in text.split():
            candidate = f"{line} {word}".strip()
            if font.size(candidate)[0] <= width or not line:
                line = candidate
            else:
                lines.append(line)
                line = word
        if line:
            lines.append(line)
        return lines

    def blit_centered(
        self,
        surface: pygame.Surface,
        text: str,
        size: int,
        color: Color,
        center: tuple[int, int],
        bold: bool = False,
    ) -> pygame.Rect:
        rendered = self.render(text, size, color, bold)
        return surface.blit(rendered, rendered.get_rect(center=center))


def draw_button(
    surface: pygame.Surface, button: Button, label: str, texts: TextCache, pressed: bool = False
) -> None:
    """A rounded button with its label centred, sized to be hit with a pen."""
    rect = button.rect
    radius = max(6, rect.height // 4)
    if pressed:
        face = PRESSED_FACE
    elif button.primary and button.enabled:
        face = PRIMARY_FACE
    else:
        face = BUTTON_FACE
    color = PRIMARY_TEXT if button.primary and button.enabled and not pressed else BUTTON_TEXT
    if not button.enabled:
        color = DISABLED_TEXT
    shadow = rect.move(0, max(2, rect.height // 20))
    pygame.draw.rect(surface, (180, 180, 175), shadow, border_radius=radius)
    pygame.draw.rect(surface, face, rect, border_radius=radius)
    pygame.draw.rect(
        surface, BUTTON_EDGE, rect, width=max(2, rect.height // 30), border_radius=radius
    )
    size = max(14, int(rect.height * 0.42))
    while size > 14 and texts.font(size).size(label)[0] > rect.width - rect.height // 3:
        size -= 2
    texts.blit_centered(surface, label, size, color, rect.center, bold=button.primary)
