"""An animation drawn off-screen at full quality, frame by frame, for saving to a file.

:func:`footage` turns a recognised character and its animation into a
:class:`~kiosk.export.FrameSource` for :func:`kiosk.export.write_animation`:
each frame is drawn from the skeleton when the encoder asks for it, with the
canvas's own pen (:func:`kiosk.app.draw.draw_stroke`, width following the
drawing's pen pressure as on screen), the far legs shaded behind the
paper-filled body and the ground line, the whole animation fitted into the
image (:func:`kiosk.app.render.fit_view`).

A transparent background is exact, anti-aliased edges included: each frame is
drawn twice, on black and on white, and the two give coverage and colour
(``alpha = 1 - (white - black)``, ``colour = black / alpha``).

Needs pygame but no display.
"""

from __future__ import annotations

import numpy as np
import pygame
from PIL import Image

from kiosk.animation.model import Animation
from kiosk.animation.skinning import Skin, bind
from kiosk.app.render import fit_view, render_frame
from kiosk.export import FrameSource
from kiosk.sketch.model import Character

__all__ = ["PAPER", "footage", "parse_background"]

Colour = tuple[int, int, int]

#: The kiosk's paper.
PAPER: Colour = (250, 248, 240)
#: The pen's width in drawing pixels (the kiosk's ``display.stroke_width``).
STROKE_WIDTH = 6.0
#: Thinnest line on the image, pixels, however small the drawing is shown. Clear of
#: :mod:`kiosk.app.draw`'s hairline radius (0.75): at exactly 1.5 the last bits of the
#: scale chose between a 2-pixel stroke and a grey hairline, so the same drawing came
#: out bold at one frame rate and faint at another.
MIN_LINE = 2.0

_NAMED: dict[str, Colour] = {"paper": PAPER, "white": (255, 255, 255), "black": (0, 0, 0)}


def parse_background(text: str) -> Colour | None:
    """``transparent`` (``None``), a name (paper, white, black), ``#rrggbb``, ``#rgb`` or ``r,g,b``.

    Raises ``ValueError`` with a short reason otherwise.
    """
    value = text.strip().lower()
    if value in ("transparent", "none"):
        return None
    if value in _NAMED:
        return _NAMED[value]
    try:
        if value.startswith("#") and len(value) in (4, 7):
            digits = value[1:]
            if len(digits) == 3:
                digits = "".join(c * 2 for c in digits)
            red, green, blue = (int(digits[i : i + 2], 16) for i in (0, 2, 4))
            return (red, green, blue)
        parts = [int(p) for p in value.split(",")]
    except ValueError:
        parts = []
    if len(parts) == 3 and all(0 <= p <= 255 for p in parts):
        return (parts[0], parts[1], parts[2])
    raise ValueError(f"not a colour: {text!r} (transparent, paper, white, black, #rrggbb, r,g,b)")


def footage(
    character: Character,
    animation: Animation,
    size: tuple[int, int],
    background: Colour | None = PAPER,
    *,
    skeleton: bool = False,
    stroke_width: float = STROKE_WIDTH,
    skin: Skin | None = None,
) -> FrameSource:
    """The frames of ``animation`` at ``size`` on ``background`` (``None``: transparent, RGBA)."""
    skin = bind(character) if skin is None else skin
    scale, offset = fit_view(character, skin, animation, size)
    width = max(stroke_width, MIN_LINE / max(scale, 1e-6))
    fill = PAPER if background is None else background

    def draw(index: int, paper: Colour) -> pygame.Surface:
        surface = pygame.Surface(size)
        surface.fill(paper)
        render_frame(
            surface,
            character,
            skin,
            animation.frames[index],
            show_skeleton=skeleton,
            scale=scale,
            offset=offset,
            width=width,
            body_fill=fill,
            fast=False,
        )
        return surface

    def frame(index: int) -> Image.Image:
        if background is not None:
            surface = draw(index, background)
            return Image.frombytes("RGB", size, pygame.image.tobytes(surface, "RGB"))
        on_black = pygame.surfarray.array3d(draw(index, (0, 0, 0))).astype(np.float32)
        on_white = pygame.surfarray.array3d(draw(index, (255, 255, 255))).astype(np.float32)
        alpha = np.clip(1.0 - (on_white - on_black).mean(axis=2) / 255.0, 0.0, 1.0)
        colour = on_black / np.maximum(alpha, 1e-6)[:, :, None]
        rgba = np.dstack([np.clip(colour, 0, 255), alpha * 255.0])
        # surfarray is (x, y): back to rows of pixels.
        return Image.fromarray(np.rint(rgba).astype(np.uint8).transpose(1, 0, 2), mode="RGBA")

    return FrameSource(len(animation.frames), size, animation.fps, frame)
