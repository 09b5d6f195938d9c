"""Animated GIF (and PNG) export of rendered frames, with Pillow, for the gallery.

:func:`save_gif` takes pygame surfaces or Pillow images and writes one GIF
that loops forever. GIF frame times are whole centiseconds, and viewers
stretch anything under 20 ms, so the frame time is rounded to 10 ms with a
floor of 20 ms: render at 50 fps or less for true timing. Pillow folds
identical consecutive frames into one longer frame.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import pygame
from PIL import Image

from kiosk.errors import UnusableInput

__all__ = ["frame_duration_ms", "save_gif", "surface_to_image"]


def surface_to_image(surface: pygame.Surface) -> Image.Image:
    """A Pillow RGB copy of ``surface``."""
    return Image.frombytes("RGB", surface.get_size(), pygame.image.tobytes(surface, "RGB"))


def frame_duration_ms(fps: float) -> int:
    """Milliseconds per GIF frame for ``fps``: whole centiseconds, at least 20 ms."""
    if not fps > 0:
        raise UnusableInput(f"frames per second must be positive, got {fps}")
    return max(20, round(100.0 / fps) * 10)


def shared_palette(images: list[Image.Image], samples: int = 8, colours: int = 64) -> Image.Image:
    """One palette for the whole animation, so colours do not flicker between frames.

    Built from up to ``samples`` frames spread over the animation side by side,
    so a colour that shows only in some frames (a segment's label, the far legs
    at one moment) is kept.
    """
    step = max(1, len(images) // samples)
    chosen = [image.convert("RGB") for image in images[::step][:samples]]
    width = max(image.width for image in chosen)
    height = sum(image.height for image in chosen)
    sheet = Image.new("RGB", (width, height))
    y = 0
    for image in chosen:
        sheet.paste(image, (0, y))
        y += image.height
    return sheet.quantize(colors=colours)


def save_gif(path: str | Path, frames: Iterable[pygame.Surface | Image.Image], fps: float) -> int:
    """Write ``frames`` as a looping GIF at ``fps``; returns how many frames were given."""
    duration = frame_duration_ms(fps)
    images = [
        frame if isinstance(frame, Image.Image) else surface_to_image(frame) for frame in frames
    ]
    if not images:
        raise UnusableInput("no frames to write")
    palette = shared_palette(images)
    paletted = [
        image.convert("RGB").quantize(palette=palette, dither=Image.Dither.NONE) for image in images
    ]
    try:
        paletted[0].save(
            Path(path),
            save_all=True,
            append_images=paletted[1:],
            duration=duration,
            loop=0,
            disposal=1,
        )
    except OSError as error:
        raise UnusableInput(f"{path}: cannot write: {error.strerror or error}") from None
    return len(images)
