"""Drawing primitives shared by the canvas, the skeleton overlay and the animation renderer.

:func:`draw_stroke` draws a pen stroke anti-aliased with its width following
pressure. Works on any pygame ``Surface``; needs no display.

How: the radius at each point is ``width / 2 * pressure`` (pressure clipped
to 0.15..1 so a light touch still shows). The body is a filled disc at every
point plus, for segments longer than the discs can bridge, a quadrilateral
spanning the two discs, so joints are round at any angle and self-overlaps
have no holes (a single outline polygon would leave holes where a stroke
crosses itself). The edge is anti-aliased by ``aalines`` along both
outlines, offset by the radius along each point's normal, and around the
end caps; where an outline runs inside the body it paints the ink colour
over ink and changes nothing. Geometry is computed with numpy first, so the
per-point Python work is one or two C calls.
"""

from __future__ import annotations

import numpy as np
import pygame

__all__ = ["draw_stroke"]

#: Below this radius (pixels) the stroke is drawn as a single anti-aliased line.
_HAIRLINE_RADIUS = 0.75
#: Added to coordinates so pygame's whole-pixel circles and polygons are centred
#: where ``aalines`` (pixel centres on whole coordinates) puts the same point.
_CIRCLE_OFFSET = 1.0
_POLYGON_OFFSET = 0.5


def draw_stroke(
    surface: pygame.Surface,
    points: np.ndarray,
    pressure: np.ndarray | None,
    color: tuple[int, int, int] | tuple[int, int, int, int],
    width: float,
) -> None:
    """Draw ``points`` ``(N, 2) float`` as a line whose width is ``width * pressure``.

    ``pressure`` is ``(N,) float`` in 0..1 or None (full width). A single
    point is drawn as a dot.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    count = len(points)
    if count == 0:
        return
    if pressure is None:
        radii = np.full(count, width / 2.0)
    else:
        radii = width / 2.0 * np.clip(np.asarray(pressure, dtype=np.float64), 0.15, 1.0)
    radii = np.maximum(radii, 0.5)
    if count == 1 or not np.any(np.ptp(points, axis=0) > 0):
        _dot(surface, color, points[0], float(radii.max()))
        return
    if float(radii.max()) < _HAIRLINE_RADIUS:
        _aa_polyline(surface, color, points.tolist())
        return

    steps = np.diff(points, axis=0)
    lengths = np.hypot(steps[:, 0], steps[:, 1])
    moving = lengths > 1e-9
    safe = np.where(moving, lengths, 1.0)
    segment_normals = np.stack([-steps[:, 1] / safe, steps[:, 0] / safe], axis=1)
    segment_normals[~moving] = 0.0

    # Discs at every point: round joints and caps whatever the turn angle.
    # pygame truncates a circle's centre and radius to whole pixels; the
    # offset centres the filled pixels on the true point (measured), so the
    # anti-aliased outline drawn below sits on the body's edge.
    disc_centres = (points + _CIRCLE_OFFSET).tolist()
    for centre, radius in zip(disc_centres, (radii + 0.5).tolist(), strict=True):
        pygame.draw.circle(surface, color, centre, radius)

    # Quadrilaterals only where consecutive discs leave a gap between them.
    # pygame's polygon fill includes its boundary pixels and truncates
    # coordinates; half a pixel of shift centres it on the true outline.
    gap = moving & (lengths > 0.5 * np.minimum(radii[:-1], radii[1:]))
    if np.any(gap):
        start, end = points[:-1][gap], points[1:][gap]
        normal = segment_normals[gap]
        start_radius = radii[:-1][gap, None]
        end_radius = radii[1:][gap, None]
        quads = _POLYGON_OFFSET + np.stack(
            [
                start + normal * start_radius,
                end + normal * end_radius,
                end - normal * end_radius,
                start - normal * start_radius,
            ],
            axis=1,
        )
        for quad in quads.tolist():
            pygame.draw.polygon(surface, color, quad)

    # Anti-aliased edges along both outlines.
    vertex_normals = _vertex_normals(segment_normals)
    offsets = vertex_normals * radii[:, None]
    _aa_polyline(surface, color, (points + offsets).tolist())
    _aa_polyline(surface, color, (points - offsets).tolist())
    _dot(surface, color, points[0], float(radii[0]))
    _dot(surface, color, points[-1], float(radii[-1]))


def _aa_polyline(
    surface: pygame.Surface,
    color: tuple[int, int, int] | tuple[int, int, int, int],
    points: list[list[float]],
) -> None:
    """An open anti-aliased polyline through ``points`` (at least 2).

    pygame-ce's ``aalines`` reads one value past its buffer when given exactly
    two points (it looks at a third point to decide an extra joint pixel), so
    its output then depends on stray memory and the same stroke can differ
    from one run to the next; two points go to ``aaline``, which has no joints.
    """
    if len(points) == 2:
        pygame.draw.aaline(surface, color, points[0], points[1])
    else:
        pygame.draw.aalines(surface, color, False, points)


def _vertex_normals(segment_normals: np.ndarray) -> np.ndarray:
    """``(N, 2)`` unit normals at the points from the ``(N-1, 2)`` segment normals.

    Interior points take the normalised mean of their two segments' normals
    (a segment of zero length contributes nothing); where they cancel (the pen
    turned back) the earlier segment's normal is used.
    """
    count = len(segment_normals) + 1
    summed = np.zeros((count, 2))
    summed[:-1] += segment_normals
    summed[1:] += segment_normals
    norms = np.hypot(summed[:, 0], summed[:, 1])
    fallback = np.zeros((count, 2))
    fallback[:-1] = segment_normals
    fallback[-1] = segment_normals[-1]
    small = norms < 1e-6
    result = np.where(small[:, None], fallback, summed / np.where(small, 1.0, norms)[:, None])
    return result


def _dot(
    surface: pygame.Surface,
    color: tuple[int, int, int] | tuple[int, int, int, int],
    center: np.ndarray,
    radius: float,
) -> None:
    """A filled disc with an anti-aliased rim (a closed ``aalines`` polygon)."""
    x, y = float(center[0]), float(center[1])
    pygame.draw.circle(
        surface, color, (x + _CIRCLE_OFFSET, y + _CIRCLE_OFFSET), max(radius + 0.5, 1.0)
    )
    if radius >= 1.0:
        sides = int(np.clip(2.0 * np.pi * radius / 2.0, 8, 48))
        angles = np.linspace(0.0, 2.0 * np.pi, sides, endpoint=False)
        rim = np.stack([x + radius * np.cos(angles), y + radius * np.sin(angles)], axis=1)
        pygame.draw.aalines(surface, color, True, rim.tolist())
