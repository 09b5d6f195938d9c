"""Animated GIF export of pygame surfaces or Pillow images: a thin front to :mod:`kiosk.export`.

:func:`save_gif` takes pygame surfaces or Pillow images and writes one GIF
that loops forever, with the project's one GIF writer
(:func:`kiosk.export.write_animation`: one palette for the whole animation,
frame times in whole centiseconds adding up to the animation's length, at
most 50 fps, written atomically).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import pygame
from PIL import Image

from kiosk.errors import UnusableInput
from kiosk.export import FrameSource, write_animation

__all__ = ["frame_duration_ms", "save_gif", "surface_to_image"]


def surface_to_image(surface: pygame.Surface) -> Image.Image:
    """A Pillow RGB copy of ``surface``."""
    return Image.frombytes("RGB", surface.get_size(), pygame.image.tobytes(surface, "RGB"))


def frame_duration_ms(fps: float) -> int:
    """Milliseconds per GIF frame for ``fps``: whole centiseconds, at least 20 ms."""
    if not fps > 0:
        raise UnusableInput(f"frames per second must be positive, got {fps}")
    return max(20, round(100.0 / fps) * 10)


def save_gif(path: str | Path, frames: Iterable[pygame.Surface | Image.Image], fps: float) -> int:
    """Write ``frames`` as a looping GIF at ``fps``; returns how many frames were given."""
    images = [
        frame.convert("RGB") if isinstance(frame, Image.Image) else surface_to_image(frame)
        for frame in frames
    ]
    if not images:
        raise UnusableInput("no frames to write")
    size = images[0].size
    if any(image.size != size for image in images):
        raise UnusableInput("the frames are not all the same size")
    return write_animation(
        Path(path), FrameSource(len(images), size, fps, images.__getitem__), "gif"
    )
