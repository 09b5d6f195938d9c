"""The window on a desktop smaller than the drawing surface: all of it shows, the mouse maps back.

:func:`~kiosk.app.loop.plan_window` is pure; :class:`~kiosk.app.loop.WindowDisplay`
is opened on SDL's dummy driver with the desktop size given, so the scaling
into the window is checked pixel by pixel without an X server (the Xvfb test
does it on a real one).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pygame
import pytest

from drivers.mouse import PointerInput
from kiosk.app.loop import WINDOW_SHARE, WindowDisplay, plan_window

SURFACE = (1920, 1080)


@pytest.mark.parametrize(
    ("desktop", "fullscreen", "size", "sdl_scaled"),
    [
        ((3840, 2160), False, SURFACE, True),
        ((1920, 1200), True, SURFACE, True),
        ((1920, 1080), True, SURFACE, True),
        ((1920, 1080), False, (1728, 972), False),  # room for the title bar and the panels
        ((1600, 1000), False, (1440, 810), False),
        ((1280, 720), False, (1152, 648), False),
        ((1600, 1000), True, (1600, 1000), False),
        ((1280, 720), True, (1280, 720), False),
        (None, False, SURFACE, True),
    ],
)
def test_the_window_fits_the_desktop(
    desktop: tuple[int, int] | None,
    fullscreen: bool,
    size: tuple[int, int],
    sdl_scaled: bool,
) -> None:
    plan = plan_window(SURFACE, desktop, fullscreen)
    assert plan.size == size and plan.sdl_scaled is sdl_scaled and plan.fullscreen is fullscreen
    if desktop is not None and not fullscreen:
        assert (
            plan.size[0] <= desktop[0] * WINDOW_SHARE and plan.size[1] <= desktop[1] * WINDOW_SHARE
        )
        assert abs(plan.size[0] / plan.size[1] - 16 / 9) < 0.01


@pytest.fixture
def video() -> Iterator[None]:
    pygame.display.init()
    yield
    pygame.display.quit()


def _surface_pattern(surface: pygame.Surface) -> None:
    """Quarters in four colours, so where each lands in the window is plain."""
    width, height = surface.get_size()
    surface.fill((200, 0, 0), (0, 0, width // 2, height // 2))
    surface.fill((0, 200, 0), (width // 2, 0, width - width // 2, height // 2))
    surface.fill((0, 0, 200), (0, height // 2, width // 2, height - height // 2))
    surface.fill((200, 200, 0), (width // 2, height // 2, width - width // 2, height))


@pytest.mark.parametrize(("desktop", "fullscreen"), [((1280, 720), False), ((1600, 1000), True)])
def test_the_surface_is_scaled_down_letterboxed_and_the_mouse_mapped(
    video: None, desktop: tuple[int, int], fullscreen: bool
) -> None:
    display = WindowDisplay(SURFACE, fullscreen=fullscreen, desktop=desktop)
    assert display.surface.get_size() == SURFACE  # the app draws on the full-size surface
    window = pygame.display.get_surface()
    assert window.get_size() == plan_window(SURFACE, desktop, fullscreen).size
    assert display.pointer_window == window.get_size()
    _surface_pattern(display.surface)
    display.present()
    shown = pygame.surfarray.array3d(window).transpose(1, 0, 2)
    mapping = display.mapping
    assert mapping is not None and mapping.scale < 1.0
    rect = mapping.rect
    assert rect.width <= window.get_width() and rect.height <= window.get_height()
    # Each quarter shows inside the window, all four corners of the surface included.
    for (x, y), colour in {
        (rect.left + 2, rect.top + 2): (200, 0, 0),
        (rect.right - 3, rect.top + 2): (0, 200, 0),
        (rect.left + 2, rect.bottom - 3): (0, 0, 200),
        (rect.right - 3, rect.bottom - 3): (200, 200, 0),
    }.items():
        assert np.abs(shown[y, x].astype(int) - colour).max() <= 4, (x, y, shown[y, x])
    if rect.top > 0:  # letterboxed: black above and below
        assert shown[: rect.top].max() == 0 and shown[rect.bottom :].max() == 0
    # A click in the window lands on the surface where it shows.
    pointer = PointerInput(SURFACE, display.pointer_window)
    x, y = pointer.mapping.window_to_surface(rect.left + rect.width * 0.75, rect.centery)
    assert np.allclose((x, y), (1440, 540), atol=2)
    display.close()


def test_a_surface_that_fits_keeps_sdls_own_scaling(video: None) -> None:
    display = WindowDisplay((640, 480), desktop=(1280, 720))
    assert display.plan.sdl_scaled and display.mapping is None and display.pointer_window is None
    assert display.surface is pygame.display.get_surface()
    display.close()
