"""ReaderThread: the shared reader-thread life of the serial and evdev sources."""

from __future__ import annotations

import threading

import pytest

from drivers.source import ReaderThread


class _Source(ReaderThread):
    def __init__(self, fail: bool) -> None:
        super().__init__()
        self.fail = fail
        self.running = threading.Event()

    def start(self) -> None:
        self._check_not_started("test source")
        self._start_reader(self._loop, (), "test-reader")

    def _loop(self) -> None:
        self.running.set()
        if self.fail:
            self._reason = "the device went away"
            return
        self._stopping.wait(5.0)


def test_alive_until_stopped_and_started_only_once() -> None:
    source = _Source(fail=False)
    assert not source.alive
    source.start()
    assert source.running.wait(2.0) and source.alive and source.reason is None
    with pytest.raises(RuntimeError, match="already started"):
        source.start()
    source._join_reader()
    assert not source.alive and source.reason is None


def test_a_failing_reader_is_not_alive_and_says_why() -> None:
    source = _Source(fail=True)
    source.start()
    source._join_reader()
    assert not source.alive and source.reason == "the device went away"
