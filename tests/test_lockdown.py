"""Lockdown logic: the corner gesture, the PIN pad, what may quit, signals."""

from __future__ import annotations

import logging
import os
import signal

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.config import LockdownSettings
from kiosk.lockdown import (
    CornerGesture,
    PinGuard,
    PinOutcome,
    PinPad,
    QuitSignals,
    cursor_visible,
    event_requests_quit,
)


def test_three_quick_corner_taps_complete_the_gesture() -> None:
    gesture = CornerGesture(taps=3, window=2.0, corner_size=90)
    assert not gesture.tap(10, 10, 0.0)
    assert not gesture.tap(20, 30, 0.5)
    assert gesture.tap(5, 80, 1.9)
    # It starts over after completing.
    assert not gesture.tap(10, 10, 2.0)


def test_slow_taps_or_taps_elsewhere_do_not() -> None:
    gesture = CornerGesture(taps=3, window=2.0, corner_size=90)
    assert not gesture.tap(10, 10, 0.0)
    assert not gesture.tap(10, 10, 1.0)
    assert not gesture.tap(10, 10, 3.5)  # the first two are too old now
    assert not gesture.tap(500, 10, 3.6)  # a tap elsewhere breaks the sequence
    assert not gesture.tap(10, 10, 3.7)
    assert not gesture.tap(10, 10, 3.8)
    assert gesture.tap(10, 10, 3.9)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 2000), st.floats(0, 2000), st.floats(0, 0.9)), max_size=30))
def test_gesture_never_completes_outside_the_corner(taps: list[tuple[float, float, float]]) -> None:
    gesture = CornerGesture(taps=3, window=2.0, corner_size=90)
    now = 0.0
    for x, y, dt in taps:
        now += dt
        if gesture.tap(x, y, now):
            assert gesture.in_corner(x, y)


def test_pin_pad() -> None:
    pad = PinPad("4711", opened_at=0.0, timeout=20.0)
    for key in "4712":
        assert pad.press(key, 1.0) is PinOutcome.PENDING
    assert pad.press("back", 1.0) is PinOutcome.PENDING
    assert pad.press("1", 1.0) is PinOutcome.PENDING
    assert pad.entered == "4711"
    assert pad.press("ok", 2.0) is PinOutcome.ACCEPTED
    wrong = PinPad("4711", opened_at=0.0)
    wrong.press("1", 0.5)
    assert wrong.press("ok", 1.0) is PinOutcome.WRONG and wrong.entered == ""
    assert wrong.press("back", 1.0) is PinOutcome.CANCELLED
    assert not wrong.expired(20.0) and wrong.expired(21.5)


def test_empty_pin_never_accepts() -> None:
    pad = PinPad("", opened_at=0.0)
    assert pad.press("ok", 0.1) is PinOutcome.WRONG


def type_pin(pad: PinPad, digits: str, now: float) -> PinOutcome:
    for key in digits:
        pad.press(key, now)
    return pad.press("ok", now)


def test_repeated_wrong_pins_lock_the_keypad_and_are_logged(
    caplog: pytest.LogCaptureFixture,
) -> None:
    guard = PinGuard.from_settings(LockdownSettings(pin="4711", max_attempts=3, lockout_seconds=60))
    caplog.set_level(logging.WARNING, logger="kiosk.lockdown")
    # Wrong entries count across keypad openings.
    assert type_pin(PinPad("4711", 0.0, guard=guard), "1111", 1.0) is PinOutcome.WRONG
    assert type_pin(PinPad("4711", 2.0, guard=guard), "2222", 3.0) is PinOutcome.WRONG
    assert type_pin(PinPad("4711", 4.0, guard=guard), "3333", 5.0) is PinOutcome.LOCKED
    assert guard.locked_for(5.0) == 60.0
    # While locked even the right PIN is refused.
    assert type_pin(PinPad("4711", 10.0, guard=guard), "4711", 30.0) is PinOutcome.LOCKED
    assert guard.locked_for(64.0) > 0 and guard.locked_for(65.0) == 0
    assert type_pin(PinPad("4711", 70.0, guard=guard), "4711", 71.0) is PinOutcome.ACCEPTED
    warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert sum("wrong PIN entered" in w for w in warnings) == 3
    assert any("locked" in w for w in warnings)
    assert not any("1111" in w or "4711" in w for w in warnings)  # no digits in the log


def test_a_right_pin_resets_the_count() -> None:
    guard = PinGuard(max_attempts=2, lockout=60.0)
    assert type_pin(PinPad("4711", 0.0, guard=guard), "1", 1.0) is PinOutcome.WRONG
    assert type_pin(PinPad("4711", 0.0, guard=guard), "4711", 2.0) is PinOutcome.ACCEPTED
    assert type_pin(PinPad("4711", 0.0, guard=guard), "1", 3.0) is PinOutcome.WRONG


def test_nothing_quits_in_kiosk_mode() -> None:
    for event_type, key in [("quit", None), ("key", "escape"), ("key", "f4"), ("key", "q")]:
        assert not event_requests_quit(event_type, key, kiosk_mode=True)
    assert event_requests_quit("quit", None, kiosk_mode=False)
    assert event_requests_quit("key", "escape", kiosk_mode=False)
    assert not event_requests_quit("key", "q", kiosk_mode=False)


def test_cursor_hidden_while_a_pen_is_used() -> None:
    assert not cursor_visible("hid:056a:0374", hide_cursor=True, kiosk_mode=True)
    assert cursor_visible("mouse", hide_cursor=True, kiosk_mode=True)
    assert cursor_visible("hid:056a:0374", hide_cursor=False, kiosk_mode=True)


def test_sigterm_requests_quit() -> None:
    called = []
    signals = QuitSignals(lambda: called.append(True)).install()
    try:
        os.kill(os.getpid(), signal.SIGTERM)
        assert signals.requested.wait(2.0)
        assert called == [True]
    finally:
        signals.restore()
