"""How an input source looks to the application: :class:`PenSource`, :class:`DeviceCandidate`.

A source owns one reader thread that reads its device, turns each report
into a :class:`~drivers.sample.PenSample` (time taken at read) and hands it
to ``put`` (normally :meth:`drivers.queue.SampleQueue.put`). Discovery
returns :class:`DeviceCandidate` values; opening one gives a source.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

from drivers.sample import PenSample

__all__ = ["DeviceCandidate", "PenSource", "SampleSink", "SourceGone"]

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
