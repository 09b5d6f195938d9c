"""How an input source looks to the application: :class:`PenSource`, :class:`DeviceCandidate`.

A source owns one reader thread that reads its device, turns each report
into a :class:`~drivers.sample.PenSample` (time taken at read) and hands it
to ``put`` (normally :meth:`drivers.queue.SampleQueue.put`). Discovery
returns :class:`DeviceCandidate` values; opening one gives a source.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from drivers.sample import PenSample

__all__ = ["DeviceCandidate", "PenSource", "ReaderThread", "SampleSink", "SourceGone"]

SampleSink = Callable[[PenSample], None]


class SourceGone(Exception):
    """Raised by a source whose device disappeared or stopped answering."""


class PenSource(Protocol):
    """A running (or startable) pen input."""

    name: str

    def start(self, put: SampleSink) -> None:
        """Start the reader thread; every sample goes to ``put``."""

    def stop(self) -> None:
        """Stop the reader thread and release the device. Idempotent."""

    @property
    def alive(self) -> bool:
        """False once the device has gone away or the reader has stopped."""
        ...


@dataclass(frozen=True)
class DeviceCandidate:
    """A device found by discovery.

    ``kind`` is one of the preference names (``profiled-hid``, ``evdev``,
    ``generic-hid``, ``serial``, ``mouse``); ``path`` identifies it (hidraw
    path, event node, serial port); ``open`` makes its source.
    """

    kind: str
    name: str
    path: str
    open: Callable[[], PenSource]
    detail: str = ""


class ReaderThread:
    """The reader-thread life of a source: started once, ``alive`` until it stops or fails.

    A source sets ``_reason`` (one line) when its device goes away, checks
    ``_stopping`` in its read loop, and calls :meth:`_join_reader` first in
    ``stop`` before releasing its device.
    """

    def __init__(self) -> None:
        self._thread: threading.Thread | None = None
        self._stopping = threading.Event()
        self._reason: str | None = None

    @property
    def alive(self) -> bool:
        thread = self._thread
        return thread is not None and thread.is_alive() and self._reason is None

    @property
    def reason(self) -> str | None:
        """Why the source stopped, or None while it runs (or was stopped on purpose)."""
        return self._reason

    def _check_not_started(self, name: str) -> None:
        if self._thread is not None:
            raise RuntimeError(f"{name} is already started")

    def _start_reader(self, target: Callable[..., None], args: tuple[Any, ...], name: str) -> None:
        self._thread = threading.Thread(target=target, args=args, name=name, daemon=True)
        self._thread.start()

    def _join_reader(self, timeout: float = 1.0) -> None:
        self._stopping.set()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=timeout)
