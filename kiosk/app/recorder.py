"""The gallery's GIF of a visitor's animation: small copies of the stage while it plays.

:class:`GifRecorder` keeps at most ``max_frames`` frames of ``width`` pixels
wide, one every ``1 / fps`` seconds of the loop's clock, as RGB bytes (memory
stays bounded on a long animation); :meth:`GifRecorder.take` hands them over
as :class:`~kiosk.gallery.GalleryFrames` and starts afresh.
"""

from __future__ import annotations

import pygame

from kiosk.gallery import GalleryFrames

__all__ = ["MAX_GIF_FRAMES", "GifRecorder"]

#: Most GIF frames kept for the gallery.
MAX_GIF_FRAMES = 150


class GifRecorder:
    """Frames of a stage rectangle at ``fps``, scaled to ``width`` pixels wide."""

    def __init__(self, width: int, fps: float, max_frames: int = MAX_GIF_FRAMES) -> None:
        self.width = width
        self.fps = fps
        self.max_frames = max_frames
        self._frames: list[bytes] = []
        self._size = (0, 0)
        self._last = -1e9

    def __len__(self) -> int:
        return len(self._frames)

    def clear(self) -> None:
        """Forget every frame (a new animation, or a visit wiped)."""
        self._frames = []
        self._last = -1e9

    def capture(self, surface: pygame.Surface, stage: pygame.Rect, now: float) -> bool:
        """Keep a copy of ``stage`` on ``surface`` if one is due at ``now``; whether it was."""
        if len(self._frames) >= self.max_frames or now - self._last < 1.0 / self.fps - 1e-9:
            return False
        self._last = now
        area = surface.subsurface(stage.clip(surface.get_rect()))
        height = max(1, round(area.get_height() * self.width / area.get_width()))
        small = pygame.transform.smoothscale(area, (self.width, height))
        self._size = (self.width, height)
        self._frames.append(pygame.image.tobytes(small, "RGB"))
        return True

    def take(self) -> GalleryFrames:
        """The frames so far (possibly none), and an empty recorder."""
        frames = GalleryFrames(self._size, self.fps, self._frames)
        self.clear()
        return frames
