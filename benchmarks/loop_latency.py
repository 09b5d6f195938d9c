"""Added sample-to-frame latency and CPU per tick of the kiosk loop, headless at 1920x1080.

Targets (issue 2): latency p99 <= one frame period at 60 Hz (16.7 ms); CPU per
tick p99 <= 2 ms, while the canvas shows 12 strokes of 300 samples.

Set-up: SDL's dummy video driver, the real :class:`~kiosk.app.loop.FixedRateLoop`
on the real clock at 120 ticks/s, the :class:`~kiosk.app.drawing_app.DrawingApp`
at 1920x1080. Eight strokes of 300 samples are on the canvas before the run;
a reader thread then draws four more, 300 samples each at 233 Hz with
jitter (a tablet's report rate) and 20 hover samples between strokes,
putting them into the :class:`~drivers.queue.SampleQueue` like a device
driver. Run twice: frames paced at 60 Hz (like a 60 Hz display
without vsync) and unpaced (a frame after every iteration that ticked).

Baseline, same process and same loop: an application that does nothing
(no canvas, a fill per frame), fed the same samples.

    .venv/bin/python benchmarks/loop_latency.py
"""

from __future__ import annotations

import os
import threading
import time

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import numpy as np
import pygame

from drivers.notice import Notice
from drivers.queue import SampleQueue
from drivers.sample import PenSample
from kiosk.app.draw import draw_stroke
from kiosk.app.drawing_app import DrawingApp
from kiosk.app.loop import FixedRateLoop, WindowDisplay
from kiosk.app.stats import LoopStats

SIZE = (1920, 1080)
SAMPLES_PER_STROKE = 300
HOVER_SAMPLES = 20
PREFILLED = 8
LIVE = 4
#: Not a multiple of the frame or tick rate, and jittered, so arrivals fall at every phase
#: of the frame (a rate locked to the frame would measure only a few lucky phases).
RATE = 233.0
JITTER = 0.0015


def stroke_samples(index: int, start_time: float = 0.0) -> list[PenSample]:
    """A wavy stroke across the surface: 300 samples pen-down to pen-up, then 20 hovering.

    The hover samples keep the pen up long enough (86 ms) for the stroke
    segmenter to settle the pen-up, as between a visitor's strokes.
    """
    t = np.linspace(0.0, 1.0, SAMPLES_PER_STROKE)
    x = 100 + 1700 * t
    y = 80 + 80 * index + 40 * np.sin(t * 9 + index)
    pressure = 0.3 + 0.7 * np.sin(np.pi * t)
    samples = [
        PenSample(
            time=start_time + k / RATE,
            x=float(x[k]),
            y=float(y[k]),
            pressure=float(pressure[k]),
            tip_down=k < SAMPLES_PER_STROKE - 1,
            source="bench",
        )
        for k in range(SAMPLES_PER_STROKE)
    ]
    for k in range(HOVER_SAMPLES):
        samples.append(
            PenSample(
                time=start_time + (SAMPLES_PER_STROKE + k) / RATE,
                x=float(x[-1]) - 80.0 * k,
                y=float(y[-1]) + 4.0 * k,
                source="bench",
            )
        )
    return samples


def stroke_start(index: int) -> float:
    return index * (SAMPLES_PER_STROKE + HOVER_SAMPLES) / RATE


class NullApp:
    """The baseline: takes samples, draws nothing but a fill."""

    def __init__(self) -> None:
        self.samples = 0

    def handle_sample(self, sample: PenSample) -> None:
        self.samples += 1

    def handle_event(self, event: pygame.event.Event) -> None:
        pass

    def command(self, name: str) -> None:
        pass

    def show_notice(self, notice: Notice) -> None:
        pass

    @property
    def kiosk_mode(self) -> bool:
        return False

    def update(self, now: float, dt: float) -> None:
        pass

    def render(self, surface: pygame.Surface) -> None:
        surface.fill((250, 248, 240))

    @property
    def finished(self) -> bool:
        return False


def feeder(queue: SampleQueue, stop: threading.Event) -> threading.Thread:
    def run() -> None:
        start = time.perf_counter()
        sent = 0
        rng = np.random.default_rng(7)
        for index in range(PREFILLED, PREFILLED + LIVE):
            for sample in stroke_samples(index, stroke_start(index)):
                due = start + sent / RATE + float(rng.uniform(0.0, JITTER))
                delay = due - time.perf_counter()
                if delay > 0:
                    time.sleep(delay)
                if stop.is_set():
                    return
                queue.put(sample)
                sent += 1

    thread = threading.Thread(target=run, name="bench feeder", daemon=True)
    thread.start()
    return thread


def measure(app: object, display: WindowDisplay, frame_rate: float | None) -> LoopStats:
    queue = SampleQueue(4096)
    stop = threading.Event()
    loop = FixedRateLoop(app, queue, display, frame_rate=frame_rate)  # type: ignore[arg-type]
    thread = feeder(queue, stop)
    duration = LIVE * (SAMPLES_PER_STROKE + HOVER_SAMPLES) / RATE + 0.3
    result = loop.run(exit_after=duration)
    stop.set()
    thread.join()
    return result.stats


def drawing_app() -> DrawingApp:
    app = DrawingApp(surface_size=SIZE)
    for index in range(PREFILLED):
        for sample in stroke_samples(index, stroke_start(index) - 100.0):
            app.handle_sample(sample)
    app.canvas.flush()
    return app


def full_redraw_ms(repeats: int = 5) -> float:
    """Milliseconds to draw all 12 strokes from scratch (what an animation frame costs)."""
    surface = pygame.Surface(SIZE)
    strokes = []
    for index in range(PREFILLED + LIVE):
        samples = stroke_samples(index)
        strokes.append(
            (np.array([[s.x, s.y] for s in samples]), np.array([s.pressure for s in samples]))
        )
    best = float("inf")
    for _ in range(repeats):
        surface.fill((250, 248, 240))
        start = time.perf_counter()
        for points, pressure in strokes:
            draw_stroke(surface, points, pressure, (24, 24, 32), 6.0)
        best = min(best, time.perf_counter() - start)
    return best * 1e3


def blit_ms(repeats: int = 20) -> float:
    surface = pygame.Surface(SIZE)
    target = pygame.Surface(SIZE)
    start = time.perf_counter()
    for _ in range(repeats):
        target.blit(surface, (0, 0))
    return (time.perf_counter() - start) / repeats * 1e3


def main() -> None:
    pygame.display.init()
    display = WindowDisplay(SIZE, headless=True)
    print(f"loop at 120 ticks/s, {SIZE[0]}x{SIZE[1]}, {PREFILLED} strokes drawn + {LIVE} live")
    print(f"({SAMPLES_PER_STROKE} samples each at {RATE:.0f} Hz from a reader thread)\n")
    rows = []
    for label, frame_rate in (("frames paced at 60 Hz", 60.0), ("frames unpaced", None)):
        baseline = measure(NullApp(), display, frame_rate).summary()
        app = drawing_app()
        figures = measure(app, display, frame_rate).summary()
        assert len(app.canvas.strokes) == PREFILLED + LIVE
        rows.append((label, baseline, figures))
    for label, baseline, figures in rows:
        print(f"{label}:")
        for key, target in (
            ("latency_p50_ms", None),
            ("latency_p99_ms", 1000 / 60),
            ("tick_cpu_p50_ms", None),
            ("tick_cpu_p99_ms", 2.0),
            ("render_cpu_p99_ms", None),
            ("frame_interval_p50_ms", None),
        ):
            value, base = figures[key], baseline[key]
            ratio = value / base if base else float("nan")
            verdict = ""
            if target is not None:
                verdict = f"  target <= {target:.1f}: {'met' if value <= target else 'MISSED'}"
            print(f"  {key:24s} {value:8.3f}   baseline {base:8.3f}   ratio {ratio:5.2f}{verdict}")
        print(
            f"  frames {figures['frames']}, ticks {figures['ticks']}, "
            f"samples shown {figures['samples_shown']}, dropped ticks {figures['dropped_ticks']}, "
            f"dropped samples {figures['samples_dropped']}\n"
        )
    redraw, blit = full_redraw_ms(), blit_ms()
    print(
        f"draw_stroke, all 12 strokes from scratch: {redraw:.2f} ms "
        f"(a full-surface blit: {blit:.2f} ms, ratio {redraw / blit:.1f})"
    )
    display.close()


if __name__ == "__main__":
    main()
