"""FixedRateLoop: fixed ticks follow the clock, a slow tick never spirals, input and stops work."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pygame
import pytest

from drivers.mouse import PointerInput
from drivers.notice import Notice
from drivers.queue import SampleQueue
from drivers.sample import PenSample
from kiosk.app.loop import (
    Display,
    FixedRateLoop,
    FrameWriter,
    LoopHooks,
    SimulatedClock,
    stop_on_signals,
)


class Recorder:
    """An application that records what the loop does to it."""

    def __init__(self, clock: SimulatedClock | None = None, tick_cost: float = 0.0) -> None:
        self.clock = clock
        self.tick_cost = tick_cost
        self.updates: list[tuple[float, float]] = []
        self.samples: list[tuple[int, PenSample]] = []
        self.events: list[int] = []
        self.commands: list[str] = []
        self.renders = 0
        self.finish_after_ticks: int | None = None

    def handle_sample(self, sample: PenSample) -> None:
        self.samples.append((len(self.updates), sample))

    def handle_event(self, event: pygame.event.Event) -> None:
        self.events.append(event.type)

    def command(self, name: str) -> None:
        self.commands.append(name)

    def show_notice(self, notice: Notice) -> None:
        pass

    @property
    def kiosk_mode(self) -> bool:
        return False

    def update(self, now: float, dt: float) -> None:
        self.updates.append((now, dt))
        if self.clock is not None and self.tick_cost:
            self.clock.sleep(self.tick_cost)  # a deliberately slow tick

    def render(self, surface: pygame.Surface) -> None:
        self.renders += 1
        surface.fill((self.renders % 256, 0, 0))

    @property
    def finished(self) -> bool:
        return self.finish_after_ticks is not None and len(self.updates) >= self.finish_after_ticks


def make_loop(app: Recorder, clock: SimulatedClock, **options: object) -> FixedRateLoop:
    return FixedRateLoop(
        app,
        SampleQueue(64),
        Display(pygame.Surface((64, 48))),
        clock=clock,
        sleep=clock.sleep,
        pump_events=False,
        **options,  # type: ignore[arg-type]
    )


def test_tick_count_matches_elapsed_time() -> None:
    clock = SimulatedClock(100.0)
    app = Recorder()
    result = make_loop(app, clock, tick_rate=120.0, frame_rate=60.0).run(exit_after=2.0)
    assert result.reason == "exit-after"
    assert result.ticks == 240
    # A first frame at once, then one every 1/60 s up to and including t = 2 s.
    assert result.frames == 121
    assert [now for now, _ in app.updates] == pytest.approx([k / 120 for k in range(240)])
    assert {dt for _, dt in app.updates} == {1 / 120}
    assert result.stats.dropped_ticks == 0


def test_slow_tick_catches_up_without_spiralling() -> None:
    # Each tick takes 50 ms of clock time but stands for 8.3 ms: without a cap every
    # iteration would owe more ticks than the last.
    clock = SimulatedClock()
    app = Recorder(clock, tick_cost=0.05)
    loop = make_loop(app, clock, tick_rate=120.0, max_catch_up_ticks=4, frame_rate=None)
    ticks_per_iteration: list[int] = []
    original_tick = loop.tick

    def counting_tick() -> int:
        ran = original_tick()
        ticks_per_iteration.append(ran)
        return ran

    loop.tick = counting_tick  # type: ignore[method-assign]
    result = loop.run(exit_after=3.0)
    assert max(ticks_per_iteration) == 4
    # The clock moved 3 s; each tick cost 50 ms, so about 60 ticks ran, never more.
    assert 55 <= result.ticks <= 61
    assert result.stats.dropped_ticks > 0
    # What ran plus what was dropped accounts for the elapsed time, less at most the
    # last iteration's backlog (4 ticks of 50 ms) that was still owed at the stop.
    accounted = (result.ticks + result.stats.dropped_ticks) / 120
    assert 3.0 - 0.2 - 1 / 120 <= accounted <= 3.0
    # It kept rendering: the first frame, then one after every iteration that ticked.
    assert result.frames == 1 + sum(1 for ran in ticks_per_iteration if ran)


def test_one_stall_is_dropped_then_normal_pace_resumes() -> None:
    clock = SimulatedClock()
    app = Recorder()
    stalled = False

    def stall(now: float) -> None:
        nonlocal stalled
        if now >= 0.5 and not stalled:
            stalled = True
            clock.sleep(1.0)  # the machine froze for a second

    loop = make_loop(
        app, clock, tick_rate=100.0, max_catch_up_ticks=5, hooks=LoopHooks(before_tick=stall)
    )
    result = loop.run(exit_after=2.0)
    assert 95 <= result.stats.dropped_ticks <= 101
    assert result.ticks + result.stats.dropped_ticks == pytest.approx(200, abs=2)


def test_samples_are_handled_before_the_update_of_their_tick() -> None:
    clock = SimulatedClock()
    app = Recorder()
    loop = make_loop(app, clock, tick_rate=100.0)

    def feed(now: float) -> None:
        if len(app.updates) == 3:
            loop.queue.put(PenSample(time=now, x=1, y=2, tip_down=True, pressure=1.0))

    loop.hooks.before_tick = feed
    loop.run(exit_after=0.1)
    assert [(index, sample.x) for index, sample in app.samples] == [(3, 1)]
    assert app.samples[0][1].arrival > 0  # stamped by the queue
    assert len(loop.stats.latencies) == 1


def test_finished_application_stops_the_loop() -> None:
    clock = SimulatedClock()
    app = Recorder()
    app.finish_after_ticks = 10
    result = make_loop(app, clock).run(exit_after=60.0)
    assert result.reason == "application finished"
    assert result.ticks == 10


def test_request_stop_and_signals() -> None:
    import os
    import signal

    clock = SimulatedClock()
    app = Recorder()
    loop = make_loop(app, clock)

    def send_sigterm(now: float) -> None:
        if len(app.updates) == 5:
            os.kill(os.getpid(), signal.SIGTERM)

    loop.hooks.before_tick = send_sigterm
    previous = signal.getsignal(signal.SIGTERM)
    with stop_on_signals(loop):
        result = loop.run(exit_after=60.0)
    assert result.reason == "SIGTERM"
    assert signal.getsignal(signal.SIGTERM) is previous


def test_first_frame_and_iteration_hooks() -> None:
    clock = SimulatedClock()
    calls: list[str] = []
    hooks = LoopHooks(
        on_first_frame=lambda: calls.append("ready"),
        on_iteration=lambda now: calls.append("iteration"),
    )
    make_loop(Recorder(), clock, hooks=hooks).run(exit_after=0.1)
    assert calls.count("ready") == 1
    assert calls.index("ready") < len(calls) - 1
    assert calls.count("iteration") >= 12


@pytest.fixture
def window() -> Iterator[pygame.Surface]:
    pygame.display.init()
    surface = pygame.display.set_mode((64, 48))
    pygame.event.clear()
    yield surface
    pygame.display.quit()


def test_pygame_events_go_to_the_pointer_and_the_app(window: pygame.Surface) -> None:
    clock = SimulatedClock()
    app = Recorder()
    queue = SampleQueue(64)
    loop = FixedRateLoop(
        app,
        queue,
        Display(window),
        clock=clock,
        sleep=clock.sleep,
        pointer=PointerInput((64, 48)),
    )
    pygame.event.post(pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(3, 4), button=1))
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_SPACE))
    pygame.event.post(pygame.event.Event(pygame.MOUSEBUTTONUP, pos=(5, 6), button=1))
    result = loop.run(exit_after=0.05)
    assert [(s.x, s.y, s.tip_down) for _, s in app.samples] == [(3, 4, True), (5, 6, False)]
    assert pygame.KEYDOWN in app.events
    assert pygame.MOUSEBUTTONDOWN not in app.events
    assert result.ticks == 6


def test_window_close_stops(window: pygame.Surface) -> None:
    clock = SimulatedClock()
    loop = FixedRateLoop(
        Recorder(), SampleQueue(8), Display(window), clock=clock, sleep=clock.sleep
    )
    pygame.event.post(pygame.event.Event(pygame.QUIT))
    assert loop.run(exit_after=10.0).reason == "window closed"


def test_in_kiosk_mode_a_window_close_goes_to_the_app_only(window: pygame.Surface) -> None:
    clock = SimulatedClock()
    app = Recorder()
    loop = FixedRateLoop(
        app, SampleQueue(8), Display(window), clock=clock, sleep=clock.sleep, quit_stops=False
    )
    pygame.event.post(pygame.event.Event(pygame.QUIT))
    assert loop.run(exit_after=0.5).reason == "exit-after"
    assert pygame.QUIT in app.events


def test_real_clock_runs_about_in_time() -> None:
    app = Recorder()
    loop = FixedRateLoop(app, SampleQueue(8), Display(pygame.Surface((8, 8))), pump_events=False)
    result = loop.run(exit_after=0.2)
    # Not a timing assertion: only that ticks follow the clock at all (0.2 s at 120 Hz).
    assert 10 <= result.ticks <= 30


def test_frame_writer_numbers_frames_and_copies_repeats(tmp_path: Path) -> None:
    writer = FrameWriter(tmp_path / "frames")
    surface = pygame.Surface((16, 8))
    surface.fill((10, 20, 30))
    writer.write(surface)
    writer.write(surface)  # unchanged: copied, not encoded
    surface.fill((200, 0, 0))
    writer.write(surface)
    writer.close()
    files = sorted((tmp_path / "frames").iterdir())
    assert [f.name for f in files] == ["frame_000001.png", "frame_000002.png", "frame_000003.png"]
    assert writer.encoded == 2
    assert files[0].read_bytes() == files[1].read_bytes() != files[2].read_bytes()
    assert tuple(pygame.image.load(str(files[2])).get_at((3, 3)))[:3] == (200, 0, 0)
