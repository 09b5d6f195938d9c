"""The contract between the fixed-rate loop and what it runs: :class:`Application`.

The loop (``kiosk.app.loop``) owns time, input and the display; an
application owns state and drawing. Each fixed tick the loop hands every
queued sample to :meth:`Application.handle_sample`, then calls
:meth:`Application.update` once with the simulated time and the fixed dt;
at the display rate it calls :meth:`Application.render` with the latest state.
``command`` carries phase changes that do not come from the pen (a replay's
"motion" between the character file and the doodle file, "play" at its end,
"reset" from the idle timer or the service manager).
"""

from __future__ import annotations

from typing import Protocol

import pygame

from drivers.notice import Notice
from drivers.sample import PenSample

__all__ = ["Application"]


class Application(Protocol):
    def handle_sample(self, sample: PenSample) -> None:
        """One pen sample, in arrival order, before this tick's update."""

    def handle_event(self, event: pygame.event.Event) -> None:
        """A pygame event that is not pen input (keys, window, quit request)."""

    def command(self, name: str) -> None:
        """A phase change from outside the pen: ``motion``, ``play``, ``reset``."""

    def show_notice(self, notice: Notice) -> None:
        """A device notice for the screen (a tablet unplugged or connected), from the loop."""

    def update(self, now: float, dt: float) -> None:
        """Advance the state by one fixed tick; ``now`` is simulated seconds."""

    def render(self, surface: pygame.Surface) -> None:
        """Draw the latest state onto ``surface`` (the whole frame)."""

    @property
    def kiosk_mode(self) -> bool:
        """True when a window close must not stop the loop (the kiosk decides, with its PIN)."""
        ...

    @property
    def finished(self) -> bool:
        """True when the loop should stop (the replay has shown everything)."""
        ...
