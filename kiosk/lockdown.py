"""Kiosk lockdown, the pure logic: what may quit the kiosk, and how the hidden exit works.

In kiosk mode (fullscreen) nothing a visitor can do exits: window-close
requests and every key combination are ignored. Quitting needs the hidden
gesture (``gesture_taps`` quick taps in the top-left corner within
``gesture_window`` seconds) followed by the PIN from the configuration on an
on-screen keypad, or a signal from the service manager (SIGTERM, SIGINT).
An empty PIN disables the gesture altogether. Windowed (development) mode
quits on a window close or Escape.

Wrong PINs are counted across keypad openings by a :class:`PinGuard`: each is
logged (a warning, without the digits typed), and after ``max_attempts`` in a
row the keypad refuses every PIN for ``lockout_seconds``.

No pygame here: the keypad's screen is ``kiosk.app.screens.overlays``; time is
passed in.
"""

from __future__ import annotations

import logging
import math
import signal
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from kiosk.config import LockdownSettings

__all__ = [
    "KEYPAD_KEYS",
    "CornerGesture",
    "PinGuard",
    "PinOutcome",
    "PinPad",
    "QuitSignals",
    "cursor_visible",
    "event_requests_quit",
]

log = logging.getLogger(__name__)

#: The keypad's keys, row by row: digits, then "back" and "ok".
KEYPAD_KEYS: tuple[tuple[str, ...], ...] = (
    ("1", "2", "3"),
    ("4", "5", "6"),
    ("7", "8", "9"),
    ("back", "0", "ok"),
)


@dataclass
class CornerGesture:
    """Counts quick taps in the top-left ``corner_size`` square; complete after ``taps`` in time."""

    taps: int = 3
    window: float = 2.0
    corner_size: float = 90.0
    _times: list[float] = field(default_factory=list)

    @classmethod
    def from_settings(cls, settings: LockdownSettings) -> CornerGesture:
        return cls(settings.gesture_taps, settings.gesture_window, float(settings.corner_size))

    def in_corner(self, x: float, y: float) -> bool:
        return 0.0 <= x < self.corner_size and 0.0 <= y < self.corner_size

    def tap(self, x: float, y: float, now: float) -> bool:
        """Record a tap at ``now``; True when it completes the gesture (which then starts over)."""
        if not self.in_corner(x, y):
            self._times.clear()
            return False
        self._times = [t for t in self._times if now - t <= self.window]
        self._times.append(now)
        if len(self._times) >= self.taps:
            self._times.clear()
            return True
        return False

    def reset(self) -> None:
        self._times.clear()


class PinOutcome(Enum):
    PENDING = "pending"
    ACCEPTED = "accepted"
    WRONG = "wrong"
    CANCELLED = "cancelled"
    #: Too many wrong PINs: nothing is accepted until :meth:`PinGuard.locked_for` is 0.
    LOCKED = "locked"


@dataclass
class PinGuard:
    """Wrong PINs in a row, across keypad openings; a lockout after ``max_attempts``."""

    max_attempts: int = 5
    lockout: float = 300.0
    failures: int = 0
    locked_until: float = -math.inf

    @classmethod
    def from_settings(cls, settings: LockdownSettings) -> PinGuard:
        return cls(settings.max_attempts, settings.lockout_seconds)

    def locked_for(self, now: float) -> float:
        """Seconds the keypad stays locked (0 when it is not)."""
        return max(0.0, self.locked_until - now)

    def wrong(self, now: float) -> bool:
        """Count a wrong PIN at ``now`` (logged); True when it locks the keypad."""
        self.failures += 1
        log.warning("lockdown: wrong PIN entered (%d of %d)", self.failures, self.max_attempts)
        if self.failures < self.max_attempts:
            return False
        self.locked_until = now + self.lockout
        log.warning(
            "lockdown: keypad locked for %.0f s after %d wrong PINs", self.lockout, self.failures
        )
        self.failures = 0
        return True

    def accepted(self) -> None:
        self.failures = 0


@dataclass
class PinPad:
    """The PIN being typed on the keypad; :meth:`press` takes a key of :data:`KEYPAD_KEYS`.

    ``guard`` counts wrong PINs across openings (a fresh one per pad if not given).
    """

    pin: str
    opened_at: float
    timeout: float = 20.0
    entered: str = ""
    last_press: float = 0.0
    guard: PinGuard = field(default_factory=PinGuard)

    def __post_init__(self) -> None:
        self.last_press = self.opened_at

    def press(self, key: str, now: float) -> PinOutcome:
        self.last_press = now
        if key.isdigit() and len(key) == 1:
            if len(self.entered) < 12:
                self.entered += key
            return PinOutcome.PENDING
        if key == "back":
            if not self.entered:
                return PinOutcome.CANCELLED
            self.entered = self.entered[:-1]
            return PinOutcome.PENDING
        if key == "ok":
            entered, self.entered = self.entered, ""
            if self.guard.locked_for(now) > 0:
                log.warning("lockdown: PIN entered while the keypad is locked")
                return PinOutcome.LOCKED
            if self.pin and entered == self.pin:
                self.guard.accepted()
                return PinOutcome.ACCEPTED
            return PinOutcome.LOCKED if self.guard.wrong(now) else PinOutcome.WRONG
        return PinOutcome.PENDING

    def expired(self, now: float) -> bool:
        return now - self.last_press > self.timeout


def event_requests_quit(event_type: str, key: str | None, kiosk_mode: bool) -> bool:
    """Whether a window event quits: never in kiosk mode; close or Escape when windowed.

    ``event_type`` is ``"quit"`` (window close), ``"key"`` or anything else;
    ``key`` the key's name for key events.
    """
    if kiosk_mode:
        return False
    return event_type == "quit" or (event_type == "key" and key == "escape")


def cursor_visible(source: str, hide_cursor: bool, kiosk_mode: bool) -> bool:
    """Show the pointer for the mouse fallback and in a window; hide it while a pen draws."""
    if not hide_cursor:
        return True
    if source.startswith("mouse"):
        return True
    return not kiosk_mode and not source


class QuitSignals:
    """SIGTERM and SIGINT (the service manager stopping us) set :attr:`requested`.

    Install only from the main thread; :meth:`restore` puts the old handlers back.
    """

    SIGNALS = (signal.SIGTERM, signal.SIGINT)

    def __init__(self, callback: Callable[[], None] | None = None) -> None:
        self.requested = threading.Event()
        self._callback = callback
        self._old: dict[int, Any] = {}

    def install(self) -> QuitSignals:
        for number in self.SIGNALS:
            self._old[number] = signal.signal(number, self._handle)
        return self

    def _handle(self, number: int, frame: Any) -> None:
        self.requested.set()
        if self._callback is not None:
            self._callback()

    def restore(self) -> None:
        for number, handler in self._old.items():
            signal.signal(number, handler)
        self._old.clear()
