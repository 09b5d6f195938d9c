"""What the screens share: colours, and the :class:`Painter` with its caches.

The painter belongs to the :class:`~kiosk.app.visit.KioskApp` (one per app,
made with its layout); the screens draw through it from a
:class:`~kiosk.app.state.VisitView`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pygame

from kiosk.app.draw import draw_stroke
from kiosk.app.layout import Layout
from kiosk.app.previews import Preview, PreviewLoader
from kiosk.app.render import render_frame
from kiosk.app.state import VisitView
from kiosk.app.widgets import TextCache, draw_button
from kiosk.doodle.style import segment_style
from kiosk.strokes import Stroke

Color = tuple[int, int, int]

BACKGROUND: Color = (250, 248, 240)
BAR: Color = (40, 60, 90)
BAR_TEXT: Color = (255, 255, 255)
INK: Color = (25, 25, 35)
LIVE_INK: Color = (40, 90, 200)
FAINT: Color = (150, 150, 160)
GROUND: Color = (110, 160, 90)
JUMP_LINE: Color = (90, 140, 220)
HINT: Color = (200, 60, 40)
GOOD: Color = (40, 150, 70)
PANEL: Color = (236, 236, 228)


# The ink layer's transparent colour: next to the paper's, so anti-aliased edges blend as on paper.
_KEY: Color = (BACKGROUND[0], BACKGROUND[1], BACKGROUND[2] + 1)


def motion_colour(kind: str) -> Color:
    """The colour of motion ``kind`` (the table of motions' colour-blind-safe palette)."""
    return segment_style(kind).colour


class Painter:
    """Drawing helpers with their caches: text surfaces, the ink layer, attract's layers."""

    def __init__(self, layout: Layout) -> None:
        self.texts = TextCache()
        self.layout = layout
        self._ink: pygame.Surface | None = None
        self._ink_key: tuple[int, str] | None = None
        self._ink_area: pygame.Rect | None = None
        #: Attract mode's demonstration cat, part by part, by (box, parts shown).
        self.demo_layers: dict[tuple[tuple[int, ...], int], pygame.Surface] = {}
        #: Attract mode's gallery animations, decoded ahead (set by the app when it has a
        #: gallery), and the one on show.
        self.previews: PreviewLoader | None = None
        self.gallery_shown: Preview | None = None

    def px(self, value: float) -> int:
        return self.layout.px(value)

    def forget(self) -> None:
        """Drop the cached ink layer: a wiped drawing must not linger in memory either."""
        self._ink = None
        self._ink_key = None

    def title_bar(self, surface: pygame.Surface, text: str) -> None:
        bar = self.layout.top_bar
        pygame.draw.rect(surface, BAR, bar)
        size = self.px(54)
        while size > 20 and self.texts.font(size).size(text)[0] > bar.width - self.px(220):
            size -= 2
        self.texts.blit_centered(surface, text, size, BAR_TEXT, bar.center, bold=True)

    def bottom_bar(self, surface: pygame.Surface) -> None:
        pygame.draw.rect(surface, (225, 222, 212), self.layout.bottom_bar)

    def buttons(self, surface: pygame.Surface, view: VisitView) -> None:
        for button in view.buttons:
            draw_button(
                surface,
                button,
                view.texts.get(button.text),
                self.texts,
                button.name == view.pressed,
            )

    def ink_layer(
        self, surface: pygame.Surface, view: VisitView, strokes: Sequence[Stroke], tag: str
    ) -> None:
        """The strokes, drawn once into a cached layer and blitted every frame."""
        key = (view.ink_version, tag)
        if self._ink is None or self._ink.get_size() != surface.get_size() or self._ink_key != key:
            if self._ink is None or self._ink.get_size() != surface.get_size():
                self._ink = pygame.Surface(surface.get_size())
                self._ink.set_colorkey(_KEY)
            self._ink.fill(_KEY)
            width = view.config.display.stroke_width
            for stroke in strokes:
                draw_stroke(self._ink, stroke.points, stroke.pressure, INK, width)
            self._ink_key = key
            self._ink_area = _bounds(strokes, width, surface.get_rect())
        # Only the part with ink: a full-screen colour-keyed blit costs milliseconds.
        if self._ink_area is not None:
            surface.blit(self._ink, self._ink_area.topleft, self._ink_area)

    def live_ink(self, surface: pygame.Surface, view: VisitView, color: Color = LIVE_INK) -> None:
        if not view.live:
            return
        live = np.array(view.live)
        points = live[:, :2]
        pressure = np.maximum(live[:, 2], 0.5)
        draw_stroke(surface, points, pressure, color, view.config.display.stroke_width)

    def animal(self, surface: pygame.Surface, view: VisitView) -> None:
        """The drawing riding on the animation's pose now, placed by the view's stage."""
        character = view.character
        if character is None:
            return
        if view.skin is None or view.pose is None:
            self.ink_layer(surface, view, character.strokes, "character")
            return
        # The screens draw their own ground line; the paper-filled body hides the far legs.
        scale, offset = view.stage
        render_frame(
            surface,
            character,
            view.skin,
            view.pose,
            width=view.config.display.stroke_width,
            ground_line=False,
            body_fill=BACKGROUND,
            scale=scale,
            offset=offset,
        )

    def dashed_line(
        self, surface: pygame.Surface, color: Color, y: float, x0: int, x1: int, width: int = 3
    ) -> None:
        dash = self.px(24)
        for x in range(x0, x1, 2 * dash):
            pygame.draw.line(surface, color, (x, y), (min(x + dash, x1), y), width)

    def line_label(self, surface: pygame.Surface, text: str, color: Color, y: float) -> None:
        rendered = self.texts.render(text, self.px(30), color)
        surface.blit(rendered, (self.px(16), round(y) - rendered.get_height() - self.px(4)))

    def wrapped(
        self,
        surface: pygame.Surface,
        text: str,
        size: int,
        color: Color,
        rect: pygame.Rect,
        center: bool = False,
    ) -> int:
        """``text`` wrapped into ``rect`` from its top; the y below the last line."""
        y = rect.top
        for line in self.texts.wrap(text, size, rect.width):
            rendered = self.texts.render(line, size, color)
            x = rect.centerx - rendered.get_width() // 2 if center else rect.left
            surface.blit(rendered, (x, y))
            y += rendered.get_height() + size // 6
        return y


def _bounds(strokes: Sequence[Stroke], width: float, screen: pygame.Rect) -> pygame.Rect | None:
    """The screen rectangle holding all of ``strokes`` drawn ``width`` wide (None: no ink)."""
    points = [s.points for s in strokes if len(s.points)]
    if not points:
        return None
    every = np.concatenate(points)
    every = every[np.all(np.isfinite(every), axis=1)]
    if not len(every):
        return None
    margin = int(width) + 3
    low = np.floor(every.min(axis=0)) - margin
    high = np.ceil(every.max(axis=0)) + margin
    rect = pygame.Rect(int(low[0]), int(low[1]), int(high[0] - low[0]), int(high[1] - low[1]))
    return rect.clip(screen)
