"""A simple :class:`~kiosk.app.application.Application`: a canvas to draw on.

Not the kiosk (that is ``kiosk.app.visit.KioskApp``): tests and benchmarks
use it to exercise the loop without the recogniser and the screens: pen
samples become strokes on a :class:`~kiosk.app.canvas.Canvas`, a ring shows
where a hovering pen is, ``command("motion")`` switches to the doodle ink,
``command("play")`` ends the run shortly after, ``command("reset")`` clears.
Key ``Delete`` or ``C`` clears the canvas too.

Strokes are split by :class:`~kiosk.strokes.StrokeSegmenter` (pressure
hysteresis, a minimum pen-up time), so a chattering tip continues its
stroke on the canvas instead of starting a new one.
"""

from __future__ import annotations

import math

import pygame

from drivers.notice import Notice
from drivers.sample import PenSample
from kiosk.app.canvas import Canvas
from kiosk.config import KioskConfig
from kiosk.strokes import StrokeSegmenter

__all__ = ["DOODLE_INK", "DrawingApp"]

#: Ink of the motion doodle, so it stands apart from the character.
DOODLE_INK = (196, 64, 48)
_CHARACTER_INK = (24, 24, 32)
_HOVER_RING = (120, 120, 140)


class DrawingApp:
    """Draw with the pen; nothing is recognised. ``linger`` is seconds shown after ``play``."""

    def __init__(
        self,
        config: KioskConfig | None = None,
        surface_size: tuple[int, int] = (1920, 1080),
        *,
        now: float = 0.0,
        linger: float = 1.0,
    ) -> None:
        self.config = config or KioskConfig()
        self.canvas = Canvas(surface_size, stroke_width=self.config.display.stroke_width)
        self.ink = _CHARACTER_INK
        self.now = now
        self.linger = linger
        self.samples_handled = 0
        self.segmenter = StrokeSegmenter()
        self._hover: tuple[float, float] | None = None
        self._play_at: float | None = None
        self._play_requested = False
        # The surface the last frame went to and where the hover ring was drawn on it:
        # a display surface keeps its pixels, so the next frame only repairs changes.
        self._shown_on: pygame.Surface | None = None
        self._ring_area: pygame.Rect | None = None

    # Application protocol ------------------------------------------------

    def handle_sample(self, sample: PenSample) -> None:
        self.samples_handled += 1
        if not (math.isfinite(sample.x) and math.isfinite(sample.y)):
            return
        if self.segmenter.feed(sample) is not None:
            self.canvas.end_stroke()  # the stroke on the canvas is complete: its pen-up settled
        if self.segmenter.pen_down:
            if not self.canvas.drawing:
                self.canvas.begin_stroke(self.ink)
            # A device without pressure (the mouse, some digitizers) draws at full width.
            pressure = sample.pressure if sample.pressure > 0 else 1.0
            self.canvas.add_point(sample.x, sample.y, min(pressure, 1.0))
            self._hover = None
        else:
            self._hover = (sample.x, sample.y) if sample.in_range else None

    def handle_event(self, event: pygame.event.Event) -> None:
        if event.type == pygame.KEYDOWN and event.key in (pygame.K_DELETE, pygame.K_c):
            self.canvas.clear()

    def command(self, name: str) -> None:
        if name in ("motion", "play", "reset"):
            self.segmenter.reset()
            self.canvas.end_stroke()
        if name == "motion":
            self.ink = DOODLE_INK
        elif name == "play":
            self._play_requested = True
        elif name == "reset":
            self.canvas.clear()
            self.ink = _CHARACTER_INK
            self._play_at = None
            self._play_requested = False

    def show_notice(self, notice: Notice) -> None:
        """Notices are not shown on the plain canvas."""

    @property
    def kiosk_mode(self) -> bool:
        return False

    def update(self, now: float, dt: float) -> None:
        self.now = now
        if self._play_requested and self._play_at is None:
            self._play_at = now

    def render(self, surface: pygame.Surface) -> None:
        if surface is self._shown_on and surface.get_size() == self.canvas.size:
            self.canvas.render_changes(surface, [self._ring_area] if self._ring_area else [])
        else:
            self.canvas.render(surface)
        self._shown_on = surface
        self._ring_area = None
        if self._hover is not None:
            radius = max(3.0, self.canvas.stroke_width)
            self._ring_area = pygame.draw.circle(
                surface, _HOVER_RING, self._hover, radius, width=1
            ).inflate(4, 4)

    @property
    def finished(self) -> bool:
        return self._play_at is not None and self.now - self._play_at >= self.linger
