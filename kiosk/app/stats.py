"""Latency and frame figures of the loop: :class:`LoopStats`.

What is measured, all in seconds:

- *added latency* of a pen sample: from its ``arrival`` (stamped by
  :class:`~drivers.queue.SampleQueue` when a reader thread put it) to the
  moment the first frame that shows it was presented (after
  ``pygame.display.flip``). That is the delay the kiosk adds on top of the
  device and the display.
- *tick CPU*: thread CPU time (``time.thread_time``) of one fixed tick
  (samples handed to the application plus its update).
- *render CPU*: thread CPU time of drawing and presenting one frame.
- *frame interval*: time between consecutive presented frames.

It only collects numbers; it never touches pygame or a clock of its own.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = ["LoopStats", "percentiles"]


def percentiles(values: Sequence[float], quantiles: Sequence[float] = (50, 99)) -> list[float]:
    """The ``quantiles`` (percent) of ``values``; NaN for no values."""
    if not values:
        return [float("nan")] * len(quantiles)
    return [float(v) for v in np.percentile(np.asarray(values, dtype=np.float64), quantiles)]


@dataclass
class LoopStats:
    """Figures collected by :class:`~kiosk.app.loop.FixedRateLoop` while it runs."""

    latencies: list[float] = field(default_factory=list)
    tick_cpu: list[float] = field(default_factory=list)
    render_cpu: list[float] = field(default_factory=list)
    frame_intervals: list[float] = field(default_factory=list)
    ticks: int = 0
    frames: int = 0
    #: Ticks given up after a stall (the catch-up cap), and the time they stood for.
    dropped_ticks: int = 0
    dropped_time: float = 0.0
    samples_dropped: int = 0
    elapsed: float = 0.0
    _last_present: float | None = None

    def record_tick(self, cpu_seconds: float) -> None:
        self.ticks += 1
        self.tick_cpu.append(cpu_seconds)

    def record_frame(
        self, presented_at: float, render_cpu: float, arrivals: Sequence[float]
    ) -> None:
        """A frame was presented at ``presented_at``; ``arrivals`` are its newly shown samples."""
        self.frames += 1
        self.render_cpu.append(render_cpu)
        if self._last_present is not None:
            self.frame_intervals.append(presented_at - self._last_present)
        self._last_present = presented_at
        self.latencies.extend(presented_at - arrival for arrival in arrivals)

    def record_dropped(self, ticks: int, seconds: float) -> None:
        self.dropped_ticks += ticks
        self.dropped_time += seconds

    def summary(self) -> dict[str, float | int]:
        """The figures as one flat dictionary (milliseconds for times)."""
        latency_50, latency_99 = percentiles(self.latencies)
        tick_50, tick_99 = percentiles(self.tick_cpu)
        render_50, render_99 = percentiles(self.render_cpu)
        interval_50, interval_99 = percentiles(self.frame_intervals)
        return {
            "ticks": self.ticks,
            "frames": self.frames,
            "samples_shown": len(self.latencies),
            "latency_p50_ms": latency_50 * 1e3,
            "latency_p99_ms": latency_99 * 1e3,
            "tick_cpu_p50_ms": tick_50 * 1e3,
            "tick_cpu_p99_ms": tick_99 * 1e3,
            "render_cpu_p50_ms": render_50 * 1e3,
            "render_cpu_p99_ms": render_99 * 1e3,
            "frame_interval_p50_ms": interval_50 * 1e3,
            "frame_interval_p99_ms": interval_99 * 1e3,
            "dropped_ticks": self.dropped_ticks,
            "dropped_time_ms": self.dropped_time * 1e3,
            "samples_dropped": self.samples_dropped,
            "elapsed_s": self.elapsed,
        }

    def format(self) -> str:
        """A few human-readable lines for ``--stats``."""
        s = self.summary()
        return "\n".join(
            [
                f"frames {s['frames']}, ticks {s['ticks']}, samples shown {s['samples_shown']}, "
                f"elapsed {s['elapsed_s']:.2f} s",
                f"added latency (sample arrival to frame shown): "
                f"p50 {s['latency_p50_ms']:.2f} ms, p99 {s['latency_p99_ms']:.2f} ms",
                f"CPU per tick: p50 {s['tick_cpu_p50_ms']:.3f} ms, "
                f"p99 {s['tick_cpu_p99_ms']:.3f} ms",
                f"CPU per frame (render and present): p50 {s['render_cpu_p50_ms']:.2f} ms, "
                f"p99 {s['render_cpu_p99_ms']:.2f} ms",
                f"frame interval: p50 {s['frame_interval_p50_ms']:.2f} ms, "
                f"p99 {s['frame_interval_p99_ms']:.2f} ms",
                f"dropped: {s['dropped_ticks']} ticks ({s['dropped_time_ms']:.1f} ms) "
                f"after stalls, {s['samples_dropped']} samples from a full queue",
            ]
        )
