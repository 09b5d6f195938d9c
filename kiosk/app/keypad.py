"""The hidden PIN keypad that lets staff quit the kiosk from the screen.

:class:`Keypad` opens on the corner gesture (only when a PIN is configured),
takes the keys the pen taps, closes by itself after
``lockdown.keypad_timeout`` seconds without a tap, and says when the right
PIN was entered. The digits themselves live in :class:`kiosk.lockdown.PinPad`;
wrong PINs are counted across openings by one :class:`kiosk.lockdown.PinGuard`,
which locks the keypad for ``lockdown.lockout_seconds`` after
``lockdown.max_attempts`` wrong ones in a row.
"""

from __future__ import annotations

import logging
import math

from kiosk.app.state import KeypadView
from kiosk.app.texts import Texts
from kiosk.config import LockdownSettings
from kiosk.lockdown import PinGuard, PinOutcome, PinPad

__all__ = ["Keypad"]

log = logging.getLogger(__name__)


class Keypad:
    """The keypad's state: closed (``pad`` None) or open with the digits typed."""

    def __init__(self, settings: LockdownSettings, texts: Texts) -> None:
        self.settings = settings
        self.texts = texts
        self.pad: PinPad | None = None
        self.message: str | None = None
        self.guard = PinGuard.from_settings(settings)

    @property
    def is_open(self) -> bool:
        return self.pad is not None

    def open(self, now: float) -> None:
        """Show the keypad; nothing happens without a configured PIN."""
        if not self.settings.pin:
            return
        self.pad = PinPad(self.settings.pin, now, self.settings.keypad_timeout, guard=self.guard)
        self.message = self._locked_message(now)

    def _locked_message(self, now: float) -> str | None:
        seconds = self.guard.locked_for(now)
        if seconds <= 0:
            return None
        return self.texts.get("lockdown.locked", minutes=max(1, math.ceil(seconds / 60)))

    def close(self) -> None:
        self.pad = None
        self.message = None

    def press(self, key: str, now: float) -> bool:
        """Tap ``key``; True when that completed the right PIN (the keypad closes)."""
        if self.pad is None:
            return False
        outcome = self.pad.press(key, now)
        if outcome is PinOutcome.ACCEPTED:
            log.info("quit with the PIN from the screen")
            self.close()
            return True
        if outcome is PinOutcome.WRONG:
            self.message = self.texts.get("lockdown.wrong")
        elif outcome is PinOutcome.LOCKED:
            self.message = self._locked_message(now)
        elif outcome is PinOutcome.CANCELLED:
            self.close()
        else:
            self.message = None
        return False

    def expire(self, now: float) -> None:
        """Close the keypad when it has waited too long for a tap."""
        if self.pad is not None and self.pad.expired(now):
            self.close()

    def view(self) -> KeypadView | None:
        if self.pad is None:
            return None
        return KeypadView(entered=len(self.pad.entered), message=self.message)
