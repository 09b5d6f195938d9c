"""The drawing canvas: strokes appear while they are drawn, at any surface size.

A :class:`Canvas` keeps a persistent layer surface (the drawing surface's
size, e.g. 1920x1080) and draws only what is new since the last frame onto
it: the segment from each stroke's last drawn point to its newest one, with
:func:`kiosk.app.draw.draw_stroke` (anti-aliased, width following
pressure). A frame is then one blit of the layer, however many strokes there
are, so twelve strokes of 300 samples cost the same per frame as one.
Scaling the surface to the window is the display's job, not the canvas's.

It holds no pen logic: callers say when a stroke begins and ends.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pygame

from kiosk.app.draw import draw_stroke

__all__ = ["BACKGROUND", "INK", "Canvas", "CanvasStroke"]

Color = tuple[int, int, int]

#: Paper and ink colours of the kiosk (warm paper, near-black ink).
BACKGROUND: Color = (250, 248, 240)
INK: Color = (24, 24, 32)


@dataclass
class CanvasStroke:
    """A stroke on the canvas: its points so far and how many are on the layer."""

    color: Color
    width: float
    points: list[tuple[float, float]] = field(default_factory=list)
    pressure: list[float] = field(default_factory=list)
    drawn: int = 0

    def points_array(self) -> np.ndarray:
        """``(N, 2) float`` points."""
        return np.asarray(self.points, dtype=np.float64).reshape(-1, 2)


class Canvas:
    """A layer of ink the size of the drawing surface, drawn incrementally."""

    def __init__(
        self,
        size: tuple[int, int],
        *,
        background: Color = BACKGROUND,
        stroke_width: float = 6.0,
    ) -> None:
        self.size = size
        self.background = background
        self.stroke_width = stroke_width
        self.layer = pygame.Surface(size)
        self.layer.fill(background)
        self.strokes: list[CanvasStroke] = []
        self._current: CanvasStroke | None = None
        #: Layer areas changed since the last :meth:`render_changes` (None: all of it).
        self._dirty: list[pygame.Rect] | None = None

    @property
    def drawing(self) -> bool:
        """True between :meth:`begin_stroke` and :meth:`end_stroke`."""
        return self._current is not None

    def begin_stroke(self, color: Color = INK, width: float | None = None) -> CanvasStroke:
        self.end_stroke()
        stroke = CanvasStroke(color=color, width=self.stroke_width if width is None else width)
        self.strokes.append(stroke)
        self._current = stroke
        return stroke

    def add_point(self, x: float, y: float, pressure: float = 1.0) -> None:
        """Extend the current stroke (starting one in ink if none is open)."""
        stroke = self._current or self.begin_stroke()
        if stroke.points and stroke.points[-1] == (x, y) and stroke.pressure[-1] == pressure:
            return  # a duplicated sample adds nothing
        stroke.points.append((x, y))
        stroke.pressure.append(pressure)

    def end_stroke(self) -> None:
        self._current = None

    def clear(self) -> None:
        self.strokes.clear()
        self._current = None
        self.layer.fill(self.background)
        self._dirty = None

    def flush(self) -> int:
        """Draw every point added since the last flush onto the layer; how many were new."""
        new_points = 0
        for stroke in self.strokes:
            total = len(stroke.points)
            if stroke.drawn == total:
                continue
            # Start one point back so the new piece joins the part already drawn.
            first = max(0, stroke.drawn - 1)
            points = np.asarray(stroke.points[first:], dtype=np.float64)
            draw_stroke(
                self.layer,
                points,
                np.asarray(stroke.pressure[first:], dtype=np.float64),
                stroke.color,
                stroke.width,
            )
            if self._dirty is not None:
                # Radius plus the anti-aliased rim and pygame's whole-pixel rounding.
                margin = stroke.width / 2 + 3
                low = np.floor(points.min(axis=0) - margin)
                high = np.ceil(points.max(axis=0) + margin)
                self._dirty.append(
                    pygame.Rect(int(low[0]), int(low[1]), *(int(v) for v in high - low))
                )
            new_points += total - stroke.drawn
            stroke.drawn = total
        return new_points

    def render(self, surface: pygame.Surface) -> None:
        """Flush, then show the whole layer on ``surface`` (same size, top-left aligned)."""
        self.flush()
        surface.blit(self.layer, (0, 0))
        self._dirty = []

    def render_changes(self, surface: pygame.Surface, also: Sequence[pygame.Rect] = ()) -> None:
        """Flush, then copy only what changed since the last render onto ``surface``.

        For a ``surface`` that keeps its pixels between frames (pygame's
        display surface does) and showed this layer last time; ``also`` names
        more areas to restore from the layer (where an overlay was drawn).
        A full-surface blit is what a frame otherwise costs (about 1 ms at
        1920x1080); the new segments of a frame cover a few hundred pixels.
        """
        if self._dirty is None:
            self.render(surface)
            return
        self.flush()
        for area in [*self._dirty, *also]:
            surface.blit(self.layer, area, area)
        self._dirty = []
