"""A synthetic visitor for the kiosk tests and the soak benchmark: pen samples, time by hand.

:class:`Visitor` drives a :class:`~kiosk.app.visit.KioskApp` the way the loop
does (samples, then one update per tick, a render now and then) with the
clock advanced by hand. :class:`CatPipeline` stands in for the recogniser with
the hand-built cat of ``tests/characters.py``, so a visit can be completed
before (or without) the real recogniser.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pygame

from drivers.sample import PenSample
from kiosk.app.pipeline import Pipeline
from kiosk.app.visit import KioskApp
from kiosk.errors import NotInterpretable
from kiosk.sketch.model import Character
from kiosk.strokes import Stroke
from tests.characters import make_cat

TICK = 1 / 120


class CatPipeline(Pipeline):
    """The real stages where they exist, but recognition is the hand-built cat's."""

    def __init__(self, scale: float = 1.0, offset: tuple[float, float] = (0.0, 0.0)) -> None:
        super().__init__()
        self.scale = scale
        self.offset = offset

    def recognize(self, strokes: Sequence[Stroke], *args: object, **kwargs: object) -> Character:
        if len(strokes) < 12:
            raise NotInterpretable("Some parts are missing: draw all 12.", "too_few_parts")
        cat = make_cat(self.scale, self.offset)
        cat.strokes = list(strokes)
        cat.annotations = {i: "head" for i in range(12, len(strokes))}
        return cat


class Visitor:
    """Pen samples and ticks into ``app``; ``surface`` gets a frame every ``render_every`` ticks."""

    def __init__(
        self,
        app: KioskApp,
        now: float = 0.0,
        surface: pygame.Surface | None = None,
        render_every: int = 4,
        scale: float = 1.0,
        offset: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        self.app = app
        self.cat = make_cat(scale, offset)
        self.now = now
        self.surface = surface
        self.render_every = render_every
        self._ticks = 0

    def tick(self) -> None:
        self.now += TICK
        self.app.update(self.now, TICK)
        self._ticks += 1
        if self.surface is not None and self._ticks % self.render_every == 0:
            self.app.render(self.surface)

    def wait(self, seconds: float) -> None:
        for _ in range(max(1, round(seconds / TICK))):
            self.tick()

    def sample(self, x: float, y: float, down: bool, pressure: float = 0.8) -> None:
        self.app.handle_sample(
            PenSample(
                self.now, float(x), float(y), pressure if down else 0.0, down, True, source="test"
            )
        )

    def stroke(self, points: np.ndarray | Sequence[Sequence[float]], rate: float = 240.0) -> None:
        """One pen-down ... pen-up along ``points``, one sample per 1/``rate`` s."""
        pts = np.asarray(points, dtype=float)
        step = 1.0 / rate
        elapsed = 0.0
        for x, y in pts:
            self.sample(x, y, True)
            elapsed += step
            while elapsed >= TICK:
                elapsed -= TICK
                self.tick()
        self.sample(pts[-1, 0], pts[-1, 1], False)
        # A hand lifts the pen for more than the segmenter's chatter time between strokes.
        for _ in range(6):
            self.tick()
            self.sample(pts[-1, 0], pts[-1, 1] - 5, False)

    def tap(self, x: float, y: float) -> None:
        self.stroke([(x, y), (x, y)])

    def press(self, name: str) -> None:
        """Tap the button called ``name`` on the current screen."""
        for button in self.app.buttons():
            if button.name == name:
                self.tap(*button.rect.center)
                return
        raise AssertionError(
            f"no button {name!r} on {self.app.phase}: {[b.name for b in self.app.buttons()]}"
        )

    def draw_cat(self, pause: float = 0.05) -> None:
        for stroke in self.cat.strokes:
            self.stroke(stroke.points)
            self.wait(pause)

    def walk_points(self) -> np.ndarray:
        """Three bumps along the ground from the cat forward: a walk (or trot)."""
        cat = self.cat
        h = cat.standing_height
        x0 = float(cat.joint("spine_3")[0]) + 0.15 * h
        length = 2.3 * h
        x = np.linspace(x0, x0 + length, 150)
        y = cat.ground_y - 0.08 * h - 0.24 * h * np.abs(np.sin((x - x0) / length * 3 * np.pi))
        return np.c_[x, y]

    def draw_walk(self) -> None:
        self.stroke(self.walk_points(), rate=120.0)
