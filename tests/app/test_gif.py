"""GIF export: the frames, their timing, the loop, and a cat that moves in it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pygame
import pytest
from PIL import Image, ImageSequence

from kiosk.animation import animate
from kiosk.animation.skinning import bind
from kiosk.app.gif import frame_duration_ms, save_gif
from kiosk.app.render import fit_view, render_frame
from kiosk.doodle.model import Segment
from kiosk.errors import UnusableInput
from tests.characters import make_cat


def test_frame_durations() -> None:
    assert frame_duration_ms(25.0) == 40
    assert frame_duration_ms(50.0) == 20
    assert frame_duration_ms(60.0) == 20
    assert frame_duration_ms(10.0) == 100
    with pytest.raises(UnusableInput):
        frame_duration_ms(0.0)


def test_surfaces_and_images_make_one_looping_gif(tmp_path: Path) -> None:
    frames: list[pygame.Surface | Image.Image] = []
    for k in range(6):
        surface = pygame.Surface((60, 40))
        surface.fill((255, 255, 255))
        pygame.draw.rect(surface, (200, 0, 0), (k * 8, 10, 10, 10))
        frames.append(surface)
    frames.append(Image.new("RGB", (60, 40), (0, 0, 255)))
    path = tmp_path / "out.gif"
    assert save_gif(path, frames, 25.0) == 7
    with Image.open(path) as gif:
        assert gif.n_frames == 7
        assert gif.info["loop"] == 0
        assert gif.info["duration"] == 40


def test_empty_or_unwritable(tmp_path: Path) -> None:
    with pytest.raises(UnusableInput):
        save_gif(tmp_path / "a.gif", [], 25.0)
    (tmp_path / "file").write_text("not a folder")
    with pytest.raises(UnusableInput):
        save_gif(tmp_path / "file" / "a.gif", [pygame.Surface((4, 4))], 25.0)


def test_a_rendered_walk_has_every_frame_and_the_cat_moves(tmp_path: Path) -> None:
    cat = make_cat()
    skin = bind(cat)
    animation = animate(cat, [Segment("walk", 0.0, 1.6, 650.0, 1100.0)], fps=25.0)
    scale, offset = fit_view(cat, skin, animation, (320, 180))
    surfaces = []
    for pose in animation.frames:
        surface = pygame.Surface((320, 180))
        surface.fill((255, 255, 255))
        render_frame(surface, cat, skin, pose, scale=scale, offset=offset, width=3.0)
        surfaces.append(surface)
    path = tmp_path / "walk.gif"
    save_gif(path, surfaces, 25.0)
    with Image.open(path) as gif:
        images = [np.asarray(frame.convert("L")) for frame in ImageSequence.Iterator(gif)]
    assert len(images) == len(animation.frames) == 41
    ink = [np.argwhere(image < 100)[:, 1].mean() for image in images]
    assert ink[-1] - ink[0] > 0.8 * 450 * scale


def test_a_colour_seen_in_one_frame_only_keeps_its_hue(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from PIL import Image

    from kiosk.app.gif import save_gif

    frames = [Image.new("RGB", (40, 30), (250, 248, 240)) for _ in range(9)]
    frames[1].paste((220, 40, 40), (5, 5, 25, 25))  # red only in the second frame
    path = tmp_path / "one.gif"
    save_gif(path, frames, fps=10)
    with Image.open(path) as gif:
        gif.seek(1)
        r, g, b = gif.convert("RGB").getpixel((10, 10))
    assert r > 180 and g < 90 and b < 90
