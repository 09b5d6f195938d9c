"""Canvas, draw_stroke and DrawingApp: ink lands where the stroke is, and only there."""

from __future__ import annotations

import itertools

import numpy as np
import pygame
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.sample import PenSample
from kiosk.app.canvas import BACKGROUND, Canvas
from kiosk.app.draw import draw_stroke
from kiosk.app.drawing_app import DOODLE_INK, DrawingApp


def inked(surface: pygame.Surface, background: tuple[int, int, int] = BACKGROUND) -> np.ndarray:
    """``(H, W) bool``: pixels that differ from the background."""
    pixels = pygame.surfarray.pixels3d(surface).transpose(1, 0, 2)
    return np.any(pixels != np.array(background, dtype=np.uint8), axis=2)


def distance_to_polyline(shape: tuple[int, int], points: np.ndarray) -> np.ndarray:
    """``(H, W)`` distance of every pixel centre to the polyline ``points`` ``(N, 2)``."""
    ys, xs = np.mgrid[0 : shape[0], 0 : shape[1]]
    pixels = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(float)
    best = np.full(len(pixels), np.inf)
    for start, end in itertools.pairwise(points):
        step = end - start
        length_squared = float(step @ step) or 1.0
        t = np.clip(((pixels - start) @ step) / length_squared, 0.0, 1.0)
        nearest = start + t[:, None] * step
        best = np.minimum(best, np.linalg.norm(pixels - nearest, axis=1))
    return best.reshape(shape)


def test_stroke_pixels_are_along_the_stroke_and_only_there() -> None:
    surface = pygame.Surface((200, 120))
    surface.fill(BACKGROUND)
    points = np.array([[20.0, 20.0], [100.0, 90.0], [180.0, 30.0]])
    draw_stroke(surface, points, None, (0, 0, 0), 8.0)
    ink = inked(surface)
    distance = distance_to_polyline(ink.shape, points)
    assert ink[distance <= 2.5].all()  # the core is solid
    assert not ink[distance >= 6.0].any()  # nothing strays beyond the edge (radius 4 + AA)
    # Fully dark pixels exist, and anti-aliased ones in between at the edge.
    pixels = pygame.surfarray.array3d(surface).transpose(1, 0, 2)[..., 0]
    edge = (distance > 3.0) & (distance < 5.0)
    assert np.any((pixels[edge] > 0) & (pixels[edge] < BACKGROUND[0]))


def test_width_follows_pressure() -> None:
    widths = []
    for pressure in (0.2, 1.0):
        surface = pygame.Surface((200, 60))
        surface.fill(BACKGROUND)
        draw_stroke(
            surface,
            np.array([[20.0, 30.0], [180.0, 30.0]]),
            np.array([pressure] * 2),
            (0, 0, 0),
            20.0,
        )
        widths.append(int(inked(surface)[:, 100].sum()))
    assert widths[0] < widths[1]
    assert widths[1] == pytest.approx(20, abs=2)
    assert widths[0] == pytest.approx(4, abs=2)


def test_single_point_is_a_dot() -> None:
    surface = pygame.Surface((40, 40))
    surface.fill(BACKGROUND)
    draw_stroke(surface, np.array([[20.0, 20.0]]), None, (0, 0, 0), 10.0)
    ink = inked(surface)
    assert ink[20, 20] and not ink[2, 2]
    assert 50 <= ink.sum() <= 130  # about pi * 5^2


@settings(max_examples=40, deadline=None)
@given(
    points=st.lists(st.tuples(st.floats(10, 150), st.floats(10, 90)), min_size=1, max_size=30),
    width=st.floats(1.0, 16.0),
)
def test_ink_never_far_from_the_points(points: list[tuple[float, float]], width: float) -> None:
    surface = pygame.Surface((160, 100))
    surface.fill(BACKGROUND)
    array = np.array(points)
    draw_stroke(surface, array, None, (0, 0, 0), width)
    ink = inked(surface)
    assert ink.any()
    if len(array) > 1:
        distance = distance_to_polyline(ink.shape, array)
    else:
        ys, xs = np.mgrid[0:100, 0:160]
        distance = np.hypot(xs - array[0, 0], ys - array[0, 1])
    assert not ink[distance > width / 2 + 2.5].any()


def test_canvas_draws_incrementally_and_matches_ink_positions() -> None:
    canvas = Canvas((320, 200), stroke_width=6.0)
    canvas.begin_stroke()
    for x in range(20, 301, 4):
        canvas.add_point(float(x), 100.0 + 40.0 * np.sin(x / 30.0), 1.0)
        if x % 40 == 0:
            canvas.flush()
    assert canvas.flush() > 0
    assert canvas.flush() == 0  # nothing new
    frame = pygame.Surface((320, 200))
    canvas.render(frame)
    ink = inked(frame)
    assert ink[int(100 + 40 * np.sin(100 / 30.0)), 100]
    assert not ink[10, 10] and not ink[190, 300]


def test_canvas_at_another_size_and_clear() -> None:
    canvas = Canvas((1920, 1080))
    canvas.add_point(1900.0, 1070.0)
    canvas.add_point(1910.0, 1075.0)
    canvas.flush()
    assert inked(canvas.layer)[1072, 1905]
    canvas.clear()
    assert not inked(canvas.layer).any()


def pen(t: float, x: float, y: float, down: bool) -> PenSample:
    return PenSample(time=t, x=x, y=y, pressure=0.8 if down else 0.0, tip_down=down)


def test_drawing_app_keeps_a_chattering_stroke_whole() -> None:
    app = DrawingApp(surface_size=(200, 100))
    samples = [pen(i * 0.005, 10 + 4 * i, 50, True) for i in range(20)]
    samples[8] = pen(0.04, 42, 50, False)  # the tip lifts for 5 ms mid-stroke
    for sample in samples:
        app.handle_sample(sample)
    app.handle_sample(pen(0.2, 100, 50, False))
    app.handle_sample(pen(0.3, 100, 80, False))  # the pen-up has settled
    for i in range(5):
        app.handle_sample(pen(0.4 + i * 0.005, 20 + 5 * i, 80, True))
    assert len(app.canvas.strokes) == 2
    assert len(app.canvas.strokes[0].points) == 19


def test_drawing_app_draws_strokes_and_switches_ink_for_the_doodle() -> None:
    app = DrawingApp(surface_size=(200, 100), linger=0.5)
    for i, x in enumerate(range(10, 90, 5)):
        app.handle_sample(pen(i / 100, x, 30, True))
    app.handle_sample(pen(0.2, 90, 30, False))
    app.command("motion")
    for i, x in enumerate(range(10, 90, 5)):
        app.handle_sample(pen(1 + i / 100, x, 70, True))
    app.handle_sample(pen(1.2, 90, 70, False))
    app.update(0.0, 1 / 120)
    frame = pygame.Surface((200, 100))
    app.render(frame)
    assert len(app.canvas.strokes) == 2
    assert tuple(frame.get_at((50, 70)))[:3] == DOODLE_INK
    assert inked(frame)[30, 50]
    assert not app.finished
    app.command("play")
    app.update(1.0, 1 / 120)
    assert not app.finished
    app.update(1.6, 1 / 120)
    assert app.finished


def test_aalines_is_never_given_two_points(monkeypatch: pytest.MonkeyPatch) -> None:
    # pygame-ce's aalines reads one value past its buffer for exactly two points, so
    # its pixels then depend on stray memory and replays stop being byte-identical
    # (seen: one frame in three runs differed). draw_stroke must route around it.
    real = pygame.draw.aalines
    sizes: list[int] = []

    def checked(surface: pygame.Surface, color: object, closed: bool, points: list) -> object:
        sizes.append(len(points))
        return real(surface, color, closed, points)  # type: ignore[arg-type]

    monkeypatch.setattr(pygame.draw, "aalines", checked)
    surface = pygame.Surface((320, 240))
    for points in (
        [[232.23764683, 97.8], [232.12845628, 98.86629564]],
        [[10.0, 10.0], [200.0, 120.0]],
        [[10.0, 10.0], [10.4, 10.2], [30.0, 40.0]],
        [[50.0, 50.0]],
    ):
        for width in (0.8, 1.2, 6.0):
            draw_stroke(surface, np.array(points), None, (25, 25, 35), width)
    assert sizes and min(sizes) >= 3
