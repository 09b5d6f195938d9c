"""Drawing primitives shared by the canvas, the skeleton overlay and the animation renderer.

:func:`draw_stroke` draws a pen stroke anti-aliased with its width following
pressure. Works on any pygame ``Surface``; needs no display.
"""

from __future__ import annotations

import numpy as np
import pygame

__all__ = ["draw_stroke"]


def draw_stroke(
    surface: pygame.Surface,
    points: np.ndarray,
    pressure: np.ndarray | None,
    color: tuple[int, int, int] | tuple[int, int, int, int],
    width: float,
) -> None:
    """Draw ``points`` ``(N, 2) float`` as a line whose width is ``width * pressure``.

    A single point is drawn as a dot.
    """
    n = len(points)
    if n == 0:
        return
    if pressure is None:
        pressure = np.ones(n)
    widths = np.maximum(1.0, width * np.clip(pressure, 0.15, 1.0))
    if n == 1:
        pygame.draw.circle(
            surface, color, (float(points[0, 0]), float(points[0, 1])), widths[0] / 2
        )
        return
    pts = [(float(x), float(y)) for x, y in points]
    for i in range(n - 1):
        w = max(1, round((widths[i] + widths[i + 1]) / 2))
        pygame.draw.line(surface, color, pts[i], pts[i + 1], w)
        if w > 2:
            pygame.draw.circle(surface, color, pts[i + 1], w / 2)
    pygame.draw.aalines(surface, color, False, pts)
