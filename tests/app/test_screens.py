"""Frames of every screen, rendered to a Surface during a visit, saved and compared."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pygame

from kiosk.app.visit import Phase
from kiosk.gallery import Gallery
from tests.app.conftest import SIZE, make_app, small_config
from tests.app.test_visit import visitor_for
from tests.app.visitor import Visitor


def frame(visitor: Visitor, surface: pygame.Surface, folder: Path, name: str) -> np.ndarray:
    visitor.app.render(surface)
    pygame.image.save(surface, str(folder / f"{name}.png"))
    return pygame.surfarray.array3d(surface).copy()


def differs(a: np.ndarray, b: np.ndarray, fraction: float = 0.002) -> bool:
    return bool(np.mean(np.any(a != b, axis=2)) > fraction)


def region(image: np.ndarray, rect: pygame.Rect) -> np.ndarray:
    return image[rect.left : rect.right, rect.top : rect.bottom]


def test_every_screen_looks_different(
    visitor: Visitor, surface: pygame.Surface, tmp_path: Path
) -> None:
    app = visitor.app
    shots: dict[str, np.ndarray] = {}
    visitor.wait(1.0)
    shots["attract"] = frame(visitor, surface, tmp_path, "attract")
    for stroke in visitor.cat.strokes[:6]:
        visitor.stroke(stroke.points)
    shots["draw6"] = frame(visitor, surface, tmp_path, "draw6")
    visitor.stroke(visitor.cat.strokes[6].points)
    shots["draw7"] = frame(visitor, surface, tmp_path, "draw7")
    assert app.phase is Phase.DRAW and app.progress.links == 7
    for stroke in visitor.cat.strokes[7:]:
        visitor.stroke(stroke.points)
    shots["decorate"] = frame(visitor, surface, tmp_path, "decorate")
    visitor.press("make_it_move")
    shots["motion_empty"] = frame(visitor, surface, tmp_path, "motion_empty")
    visitor.draw_walk()
    shots["motion"] = frame(visitor, surface, tmp_path, "motion")
    visitor.press("play")
    visitor.wait(0.4)
    shots["play_early"] = frame(visitor, surface, tmp_path, "play_early")
    visitor.wait(0.6)
    shots["play_later"] = frame(visitor, surface, tmp_path, "play_later")
    visitor.wait(app.config.idle.play_warning_after + 2.0)
    shots["countdown"] = frame(visitor, surface, tmp_path, "countdown")
    visitor.wait(app.config.idle.countdown)
    assert app.phase is Phase.ATTRACT
    # The finished animation is saved on the gallery's thread; wait for it, so that
    # both kiosks below show the same gallery whatever the machine's load.
    if app.gallery is not None:
        app.gallery.wait()
    shots["attract_again"] = frame(visitor, surface, tmp_path, "attract_again")

    names = list(shots)
    close = {("draw6", "draw7"), ("play_early", "play_later")}  # compared by region below
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            if (a, b) not in close:
                assert differs(shots[a], shots[b]), f"{a} and {b} look the same"
    # The counter moved from 6 to 7 in the checklist panel.
    panel = app.layout.panel
    assert differs(region(shots["draw6"], panel), region(shots["draw7"], panel), 0.001)
    # The play screen animates: the stage changes between two moments of the animation.
    canvas = app.layout.canvas
    assert differs(region(shots["play_early"], canvas), region(shots["play_later"], canvas), 0.001)
    # The countdown dims the screen.
    assert shots["countdown"].mean() < shots["play_later"].mean()
    # After the idle reset nothing of the visitor's drawing is left on screen: the frame is
    # the one a kiosk that never had a visitor shows at the same moment of attract mode.
    fresh = make_app(app.gallery)
    fresh.update(app.now - app.attract_since, 1 / 120)
    fresh.render(surface)
    assert np.array_equal(pygame.surfarray.array3d(surface), shots["attract_again"])


def test_ink_shows_where_the_pen_drew(visitor: Visitor, surface: pygame.Surface) -> None:
    app = visitor.app
    visitor.stroke([(300, 200 + i) for i in range(0, 120, 2)])
    app.render(surface)
    pixels = pygame.surfarray.array3d(surface)
    assert pixels[300, 260].max() < 80  # dark ink on the line
    assert pixels[340, 260].min() > 200  # paper beside it


def test_live_stroke_is_drawn_before_the_pen_lifts(
    visitor: Visitor, surface: pygame.Surface
) -> None:
    app = visitor.app
    for i in range(40):
        visitor.sample(400 + 5 * i, 300, True)
        visitor.tick()
    app.render(surface)
    assert app.phase is Phase.DRAW
    assert pygame.surfarray.array3d(surface)[450, 300].max() < 230


def test_language_changes_the_texts(gallery: Gallery, surface: pygame.Surface) -> None:
    frames = {}
    for language in ("en", "de", "fr"):
        app = make_app(gallery, small_config(display={"language": language}))
        app.update(0.5, 0.01)
        app.render(surface)
        bar = app.layout.bottom_bar
        frames[language] = pygame.surfarray.array3d(surface)[:, bar.top : bar.bottom].copy()
    assert differs(frames["en"], frames["de"]) and differs(frames["de"], frames["fr"])


def test_overlays(gallery: Gallery, surface: pygame.Surface, tmp_path: Path) -> None:
    app = make_app(gallery, small_config(lockdown={"pin": "1234"}))
    visitor = visitor_for(app, surface)
    plain = frame(visitor, surface, tmp_path, "plain")
    for _ in range(3):
        visitor.tap(10, 10)
    assert app.keypad.is_open
    keypad = frame(visitor, surface, tmp_path, "keypad")
    panel = app.layout.keypad_panel
    assert differs(region(plain, panel), region(keypad, panel), 0.2)
    assert surface.get_size() == SIZE
