"""The drawing read off the loop thread: :class:`SketchReader`, one worker and a deadline.

Reading a drawing (the live labels of every stroke, then the recognition of
the whole animal) takes tens of milliseconds for twelve strokes and grows
with the square of the strokes: run on the loop thread at a pen-up it would
hold a frame (or, with many strokes, the watchdog). The visit hands each new
version of its strokes to :meth:`SketchReader.submit` and picks up the reading
with :meth:`SketchReader.poll` on a later tick; only the newest version is
read (a version overtaken while waiting is never started), and a reading that
takes longer than ``deadline`` seconds is given up: :meth:`poll` says so once,
and its late result is dropped.

Headless replays read in the loop thread instead (``KioskApp(...,
background_reading=False)``), so the same input gives the same frames.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from kiosk.sketch.progress import SketchProgress
from kiosk.strokes import Stroke

__all__ = ["Reading", "SketchReader"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Reading:
    """What the worker found for one ``version`` of the strokes.

    ``progress`` is the live reading; ``failure`` the exception the full
    recognition raised (None when the animal was recognised, or when there
    were too few strokes to try); ``extra`` whatever else the job made off
    the loop thread (the visit: the recognised animal's skin); ``timed_out``
    True for a reading given up at its deadline (then ``progress`` is None).
    """

    version: int
    progress: SketchProgress | None
    failure: BaseException | None = None
    extra: object = None
    timed_out: bool = False


Job = Callable[[Sequence[Stroke]], tuple[SketchProgress, BaseException | None, object]]


class SketchReader:
    """One worker thread that reads the newest submitted strokes with ``job``."""

    def __init__(
        self, job: Job, *, deadline: float = 3.0, clock: Callable[[], float] = time.monotonic
    ) -> None:
        self._job = job
        self.deadline = deadline
        self._clock = clock
        self._lock = threading.Lock()
        self._wake = threading.Condition(self._lock)
        self._pending: tuple[int, list[Stroke]] | None = None
        self._running: tuple[int, float] | None = None  # version, started
        self._done: Reading | None = None
        self._abandoned: set[int] = set()
        self._closed = False
        self._thread = threading.Thread(target=self._work, name="sketch reader", daemon=True)
        self._thread.start()

    def submit(self, version: int, strokes: Sequence[Stroke]) -> None:
        """Read ``strokes`` as ``version`` (replacing a version not yet started)."""
        with self._wake:
            self._pending = (version, list(strokes))
            self._done = None
            self._wake.notify()

    def busy(self) -> bool:
        """True while a version is waiting or being read."""
        with self._lock:
            return self._pending is not None or self._running is not None

    def poll(self) -> Reading | None:
        """The newest finished reading not yet taken, or a timed-out one; else None."""
        with self._lock:
            done, self._done = self._done, None
            if done is not None:
                return done
            if self._running is not None and self._pending is None:
                version, started = self._running
                if version not in self._abandoned and self._clock() - started > self.deadline:
                    self._abandoned.add(version)
                    log.warning("reading the drawing took over %.1f s: given up", self.deadline)
                    return Reading(version, None, timed_out=True)
        return None

    def wait(self, timeout: float = 10.0) -> bool:
        """Block until nothing is waiting or being read (tests, shutdown); False on timeout.

        The reading stays for :meth:`poll` to take.
        """
        end = time.monotonic() + timeout
        while self.busy():
            if time.monotonic() >= end:
                return False
            time.sleep(0.002)
        return True

    def close(self) -> None:
        with self._wake:
            self._closed = True
            self._pending = None
            self._wake.notify()
        self._thread.join(timeout=1.0)

    def _work(self) -> None:
        while True:
            with self._wake:
                while self._pending is None and not self._closed:
                    self._wake.wait()
                if self._closed:
                    return
                assert self._pending is not None
                version, strokes = self._pending
                self._pending = None
                self._running = (version, self._clock())
            try:
                progress, failure, extra = self._job(strokes)
                reading = Reading(version, progress, failure, extra)
            except Exception as error:  # the visit decides; the worker lives on
                log.exception("reading the drawing failed")
                reading = Reading(version, None, error)
            with self._lock:
                self._running = None
                if version in self._abandoned:
                    self._abandoned.discard(version)
                elif self._pending is None:  # a newer version waits: this one is stale
                    self._done = reading
