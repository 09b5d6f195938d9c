"""Pen samples from reader threads to the loop, bounded and thread-safe: :class:`SampleQueue`.

Each device's reader thread calls :meth:`SampleQueue.put`, which never blocks
and stamps the sample's ``arrival`` (``time.perf_counter()`` seconds, for the
latency figures). The loop's tick calls :meth:`SampleQueue.drain`.

When the queue is full something must go, and what goes is chosen so that
strokes keep their shape: first the oldest *hover* sample (tip up, not a
transition), then the oldest *move* sample inside a stroke. A *transition*
(the tip going down or coming up, judged against the previous sample put by
the same source) is never dropped, even if that means holding more than
``capacity`` samples for a moment: a lost pen-up would glue two strokes
together, a lost pen-down would swallow a stroke.

This module must not import pygame or touch any device.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

from drivers.sample import PenSample

__all__ = ["QueueCounts", "SampleKind", "SampleQueue", "classify"]


class SampleKind:
    """How a queued sample may be treated when the queue is full."""

    HOVER = 0  # tip up, no transition: dropped first
    MOVE = 1  # tip down, no transition: dropped only when there is no hover left
    TRANSITION = 2  # pen-down or pen-up: never dropped


def classify(sample: PenSample, previous_tip_down: bool) -> int:
    """The :class:`SampleKind` of ``sample`` given the tip state of its source's last sample."""
    if sample.tip_down != previous_tip_down:
        return SampleKind.TRANSITION
    return SampleKind.MOVE if sample.tip_down else SampleKind.HOVER


@dataclass(frozen=True, slots=True)
class QueueCounts:
    """What a :class:`SampleQueue` has seen since it was made."""

    put: int
    drained: int
    dropped_hover: int
    dropped_moves: int
    #: Times a transition was kept although the queue already held ``capacity`` samples.
    overfilled: int

    @property
    def dropped(self) -> int:
        return self.dropped_hover + self.dropped_moves


class SampleQueue:
    """A bounded FIFO of :class:`~drivers.sample.PenSample` for several producer threads.

    ``capacity`` is the number of samples held before dropping starts (at least 1);
    ``clock`` stamps ``arrival`` (injectable for tests).
    """

    def __init__(
        self, capacity: int = 4096, *, clock: Callable[[], float] = time.perf_counter
    ) -> None:
        if capacity < 1:
            raise ValueError(f"SampleQueue capacity must be at least 1, not {capacity}")
        self.capacity = capacity
        self._clock = clock
        self._lock = threading.Lock()
        # (sample, kind) in arrival order.
        self._items: deque[tuple[PenSample, int]] = deque()
        self._hover_count = 0
        self._move_count = 0
        self._tip_down_by_source: dict[str, bool] = {}
        self._put = 0
        self._drained = 0
        self._dropped_hover = 0
        self._dropped_moves = 0
        self._overfilled = 0

    def put(self, sample: PenSample) -> None:
        """Queue ``sample`` (stamped with its arrival time); never blocks."""
        stamped = sample.with_arrival(self._clock())
        with self._lock:
            previous = self._tip_down_by_source.get(sample.source, False)
            self._tip_down_by_source[sample.source] = sample.tip_down
            kind = classify(sample, previous)
            self._put += 1
            if len(self._items) >= self.capacity and not self._make_room(kind):
                return
            self._items.append((stamped, kind))
            if kind == SampleKind.HOVER:
                self._hover_count += 1
            elif kind == SampleKind.MOVE:
                self._move_count += 1

    def _make_room(self, incoming: int) -> bool:
        """Drop one queued sample for an ``incoming`` one; False if the incoming one is dropped.

        Called with the lock held and the queue full.
        """
        if self._hover_count:
            self._remove_oldest(SampleKind.HOVER)
            self._hover_count -= 1
            self._dropped_hover += 1
            return True
        if incoming == SampleKind.HOVER:
            # Everything queued outranks it: it is the oldest hover there is.
            self._dropped_hover += 1
            return False
        if self._move_count:
            self._remove_oldest(SampleKind.MOVE)
            self._move_count -= 1
            self._dropped_moves += 1
            return True
        if incoming == SampleKind.MOVE:
            self._dropped_moves += 1
            return False
        self._overfilled += 1
        return True

    def _remove_oldest(self, kind: int) -> None:
        # Dropping is rare (the loop drains 120 times a second), so a linear scan is fine.
        for index, (_, queued_kind) in enumerate(self._items):
            if queued_kind == kind:
                del self._items[index]
                return

    def drain(self, max_items: int | None = None) -> list[PenSample]:
        """Take the queued samples, oldest first (at most ``max_items`` when given)."""
        with self._lock:
            count = len(self._items) if max_items is None else min(max_items, len(self._items))
            taken: list[PenSample] = []
            for _ in range(count):
                sample, kind = self._items.popleft()
                if kind == SampleKind.HOVER:
                    self._hover_count -= 1
                elif kind == SampleKind.MOVE:
                    self._move_count -= 1
                taken.append(sample)
            self._drained += count
            return taken

    def __len__(self) -> int:
        with self._lock:
            return len(self._items)

    @property
    def counts(self) -> QueueCounts:
        with self._lock:
            return QueueCounts(
                put=self._put,
                drained=self._drained,
                dropped_hover=self._dropped_hover,
                dropped_moves=self._dropped_moves,
                overfilled=self._overfilled,
            )

    @property
    def dropped(self) -> int:
        """Samples dropped so far (hover and moves)."""
        return self.counts.dropped
