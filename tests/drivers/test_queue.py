"""SampleQueue: never blocks, drops hover first, never a pen-down or pen-up, safe across threads."""

from __future__ import annotations

import threading

from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.queue import SampleKind, SampleQueue, classify
from drivers.sample import PenSample


def sample(t: float, tip_down: bool, source: str = "pen", x: float = 0.0) -> PenSample:
    return PenSample(
        time=t, x=x, y=0.0, pressure=0.5 if tip_down else 0.0, tip_down=tip_down, source=source
    )


def test_fifo_and_arrival_stamp() -> None:
    ticks = iter([10.0, 11.0, 12.0])
    queue = SampleQueue(8, clock=lambda: next(ticks))
    for i in range(3):
        queue.put(sample(i, False))
    drained = queue.drain()
    assert [s.time for s in drained] == [0, 1, 2]
    assert [s.arrival for s in drained] == [10.0, 11.0, 12.0]
    assert len(queue) == 0
    assert queue.counts.drained == 3


def test_drain_max_items_keeps_the_rest_in_order() -> None:
    queue = SampleQueue(8)
    for i in range(5):
        queue.put(sample(i, True))
    assert [s.time for s in queue.drain(2)] == [0, 1]
    assert [s.time for s in queue.drain()] == [2, 3, 4]


def test_classify() -> None:
    assert classify(sample(0, True), False) == SampleKind.TRANSITION
    assert classify(sample(0, False), True) == SampleKind.TRANSITION
    assert classify(sample(0, True), True) == SampleKind.MOVE
    assert classify(sample(0, False), False) == SampleKind.HOVER


def test_full_queue_drops_oldest_hover_first() -> None:
    queue = SampleQueue(4)
    queue.put(sample(0, False))  # hover
    queue.put(sample(1, False))  # hover
    queue.put(sample(2, True))  # down
    queue.put(sample(3, True))  # move
    queue.put(sample(4, True))  # move: the queue is full, the oldest hover goes
    assert [s.time for s in queue.drain()] == [1, 2, 3, 4]
    assert queue.counts.dropped_hover == 1
    assert queue.counts.dropped_moves == 0


def test_full_of_strokes_drops_oldest_move_but_never_a_transition() -> None:
    queue = SampleQueue(3)
    queue.put(sample(0, True))  # down
    queue.put(sample(1, True))  # move
    queue.put(sample(2, True))  # move
    queue.put(sample(3, False))  # up: the oldest move goes
    queue.put(sample(4, False))  # hover, nothing droppable left but itself
    assert [s.time for s in queue.drain()] == [0, 2, 3]
    counts = queue.counts
    assert counts.dropped_moves == 1 and counts.dropped_hover == 1


def test_transitions_are_kept_beyond_capacity() -> None:
    queue = SampleQueue(2)
    for i in range(6):
        queue.put(sample(i, i % 2 == 0))  # down, up, down, up ...
    assert [s.time for s in queue.drain()] == list(range(6))
    assert queue.counts.overfilled == 4
    assert queue.dropped == 0


def test_transitions_are_judged_per_source() -> None:
    queue = SampleQueue(2)
    queue.put(sample(0, True, "a"))  # a down
    queue.put(sample(1, True, "b"))  # b down
    queue.put(sample(2, True, "a"))  # a move: dropped, both queued are transitions
    assert [s.source for s in queue.drain()] == ["a", "b"]


def test_many_producer_threads() -> None:
    queue = SampleQueue(64)
    per_thread = 2000
    collected: list[PenSample] = []
    stop = threading.Event()

    def produce(name: str) -> None:
        for i in range(per_thread):
            # strokes of 10 samples with hover between: down, 8 moves, up, hover...
            phase = i % 12
            queue.put(sample(i, 0 <= phase < 10, name, x=i))

    def consume() -> None:
        while not stop.is_set():
            collected.extend(queue.drain(16))
        collected.extend(queue.drain())

    consumer = threading.Thread(target=consume)
    consumer.start()
    producers = [threading.Thread(target=produce, args=(f"pen{k}",)) for k in range(4)]
    for thread in producers:
        thread.start()
    for thread in producers:
        thread.join()
    stop.set()
    consumer.join()
    counts = queue.counts
    assert counts.put == 4 * per_thread
    assert len(collected) + counts.dropped == counts.put
    for k in range(4):
        mine = [s for s in collected if s.source == f"pen{k}"]
        times = [s.time for s in mine]
        assert times == sorted(times)  # per-source order survives
        expected = {i for i in range(per_thread) if i % 12 in (0, 10)}
        assert expected <= set(times)  # every pen-down and pen-up arrived


@settings(max_examples=150, deadline=None)
@given(
    capacity=st.integers(1, 8),
    steps=st.lists(
        st.one_of(
            st.tuples(st.just("put"), st.sampled_from(["a", "b"]), st.booleans()),
            st.tuples(st.just("drain"), st.integers(0, 4), st.just(False)),
        ),
        max_size=120,
    ),
)
def test_every_transition_survives(capacity: int, steps: list[tuple[str, object, bool]]) -> None:
    queue = SampleQueue(capacity)
    last: dict[str, bool] = {}
    transitions: list[tuple[str, int]] = []
    out: list[PenSample] = []
    for index, (action, argument, tip_down) in enumerate(steps):
        if action == "put":
            source = str(argument)
            if tip_down != last.get(source, False):
                transitions.append((source, index))
            last[source] = tip_down
            queue.put(sample(index, tip_down, source))
            assert len(queue) <= max(capacity, len(transitions))
        else:
            out.extend(queue.drain(int(argument) or None))
    out.extend(queue.drain())
    kept = [(s.source, int(s.time)) for s in out]
    assert [k for k in kept if k in set(transitions)] == transitions
    assert kept == sorted(kept, key=lambda item: item[1])  # order kept
    assert len(out) + queue.dropped == sum(1 for step in steps if step[0] == "put")
