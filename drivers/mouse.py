"""The mouse and touch fallback: pygame pointer events become :class:`~drivers.sample.PenSample`.

Unlike the tablet drivers there is no reader thread: pygame delivers mouse and
finger events on the main thread, so the loop hands each event to
:meth:`PointerInput.convert` and puts the sample it returns into the same
:class:`~drivers.queue.SampleQueue` the tablets use.

- Left button: ``MOUSEBUTTONDOWN`` is a pen-down (pressure 1), ``MOUSEMOTION``
  with the button held a move, ``MOUSEBUTTONUP`` a pen-up; motion with no
  button is a hover sample. The middle and right buttons set the barrel bits.
- Fingers: the first finger down draws; its coordinates arrive normalised to
  the window (0..1) and are mapped like mouse pixels. Other fingers are
  ignored until it lifts. Once a finger has been seen, mouse events SDL
  synthesises from touch (``event.touch``) are ignored, or every touch would
  be drawn twice.
- Window pixels are mapped onto the drawing surface with :class:`SurfaceMapping`
  (the surface is shown scaled to fit the window, centred, aspect kept).

This module reads pygame events only; it never opens a window.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import pygame

from drivers.sample import BUTTON_BARREL, BUTTON_BARREL_2, PenSample

__all__ = ["POINTER_EVENT_TYPES", "PointerInput", "SurfaceMapping"]

#: Every pygame event type :meth:`PointerInput.convert` understands.
POINTER_EVENT_TYPES = frozenset(
    {
        pygame.MOUSEBUTTONDOWN,
        pygame.MOUSEBUTTONUP,
        pygame.MOUSEMOTION,
        pygame.FINGERDOWN,
        pygame.FINGERUP,
        pygame.FINGERMOTION,
    }
)

_LEFT, _MIDDLE, _RIGHT = 1, 2, 3


@dataclass(frozen=True, slots=True)
class SurfaceMapping:
    """Where the drawing surface sits in the window: scaled to fit, centred, aspect kept.

    ``scale`` is window pixels per surface pixel; ``offset_x``/``offset_y`` the
    window position of the surface's top-left corner.
    """

    surface_size: tuple[int, int]
    window_size: tuple[int, int]
    scale: float
    offset_x: float
    offset_y: float

    @classmethod
    def fit(cls, surface_size: tuple[int, int], window_size: tuple[int, int]) -> SurfaceMapping:
        surface_width, surface_height = surface_size
        window_width, window_height = window_size
        scale = min(window_width / surface_width, window_height / surface_height)
        return cls(
            surface_size=(surface_width, surface_height),
            window_size=(window_width, window_height),
            scale=scale,
            offset_x=(window_width - surface_width * scale) / 2,
            offset_y=(window_height - surface_height * scale) / 2,
        )

    @property
    def identity(self) -> bool:
        return self.surface_size == self.window_size

    @property
    def rect(self) -> pygame.Rect:
        """The window rectangle the surface is shown in (whole pixels)."""
        width = round(self.surface_size[0] * self.scale)
        height = round(self.surface_size[1] * self.scale)
        return pygame.Rect(round(self.offset_x), round(self.offset_y), width, height)

    def window_to_surface(self, x: float, y: float) -> tuple[float, float]:
        """Surface pixels for window pixels, clamped onto the surface."""
        surface_x = (x - self.offset_x) / self.scale
        surface_y = (y - self.offset_y) / self.scale
        width, height = self.surface_size
        return min(max(surface_x, 0.0), float(width - 1)), min(
            max(surface_y, 0.0), float(height - 1)
        )


class PointerInput:
    """Turns pygame mouse and finger events into pen samples (see the module docstring).

    ``clock`` gives :attr:`PenSample.time` (``time.monotonic`` by default,
    like the tablet drivers); ``source`` names the samples' device.
    """

    def __init__(
        self,
        surface_size: tuple[int, int],
        window_size: tuple[int, int] | None = None,
        *,
        source: str = "mouse",
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.source = source
        self._clock = clock
        self.mapping = SurfaceMapping.fit(surface_size, window_size or surface_size)
        self._button_held = False
        self._barrel_bits = 0
        self._finger: int | None = None
        self._fingers_seen = False

    def set_window_size(self, window_size: tuple[int, int]) -> None:
        """The window was resized (or went fullscreen): map with the new size."""
        self.mapping = SurfaceMapping.fit(self.mapping.surface_size, window_size)

    @property
    def pressed(self) -> bool:
        """True while the button or the drawing finger is down."""
        return self._button_held or self._finger is not None

    def convert(self, event: pygame.event.Event) -> PenSample | None:
        """The sample for ``event``, or None if it is not pen input (or is ignored)."""
        kind = event.type
        if kind in (pygame.FINGERDOWN, pygame.FINGERUP, pygame.FINGERMOTION):
            return self._convert_finger(event)
        if kind not in (pygame.MOUSEBUTTONDOWN, pygame.MOUSEBUTTONUP, pygame.MOUSEMOTION):
            return None
        if self._fingers_seen and getattr(event, "touch", False):
            return None
        x, y = self.mapping.window_to_surface(*event.pos)
        if kind == pygame.MOUSEMOTION:
            return self._sample(x, y, self._button_held)
        button = getattr(event, "button", 0)
        if button in (_MIDDLE, _RIGHT):
            bit = BUTTON_BARREL if button == _RIGHT else BUTTON_BARREL_2
            if kind == pygame.MOUSEBUTTONDOWN:
                self._barrel_bits |= bit
            else:
                self._barrel_bits &= ~bit
            return self._sample(x, y, self._button_held)
        if button != _LEFT:
            return None  # wheel buttons and extra buttons are not pen input
        self._button_held = kind == pygame.MOUSEBUTTONDOWN
        return self._sample(x, y, self._button_held)

    def _convert_finger(self, event: pygame.event.Event) -> PenSample | None:
        self._fingers_seen = True
        finger = int(event.finger_id)
        if event.type == pygame.FINGERDOWN:
            if self._finger is not None:
                return None
            self._finger = finger
        elif finger != self._finger:
            return None
        width, height = self.mapping.window_size
        x, y = self.mapping.window_to_surface(float(event.x) * width, float(event.y) * height)
        if event.type == pygame.FINGERUP:
            self._finger = None
            return self._sample(x, y, False, in_range=False)
        return self._sample(x, y, True)

    def _sample(self, x: float, y: float, tip_down: bool, *, in_range: bool = True) -> PenSample:
        return PenSample(
            time=self._clock(),
            x=x,
            y=y,
            pressure=1.0 if tip_down else 0.0,
            tip_down=tip_down,
            in_range=in_range,
            buttons=self._barrel_bits,
            source=self.source,
        )
