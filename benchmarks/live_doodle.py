"""CPU per tick and per frame of the kiosk while a doodle is drawn and played live, 1920x1080.

Target (issue 15): CPU time per tick p99 under 4 ms while doodling, the
animal playing along the doodle (:class:`kiosk.app.live.LivePlayer`).

Set-up: the real :class:`~kiosk.app.visit.KioskApp` at 1920x1080 with the
real stages, ``examples/cat.inkml`` recognised and the motion screen open;
``examples/doodle_sequence.inkml`` (three strokes, six segments, 6.7 s) is
drawn on the real clock at its recorded pace, the app ticking at 120 Hz and
rendering every other tick (60 Hz); ``animation.play_delay`` is raised so
that play waits for the whole doodle. The doodle is read and re-animated on the live player's
worker thread, as in the kiosk. Measured with ``time.thread_time`` on the
loop's thread: each ``update`` (a tick) and each ``render``. Baseline, same
run: the same doodle with the live player switched off (the motion screen
as before this issue, less its live colouring).

    .venv/bin/python benchmarks/live_doodle.py
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import msgspec
import numpy as np
import pygame

from kiosk.app.replay import samples_from_strokes
from kiosk.app.state import Phase
from kiosk.app.visit import KioskApp
from kiosk.config import KioskConfig
from kiosk.files.drawing import read_drawing

REPO = Path(__file__).resolve().parents[1]
SIZE = (1920, 1080)
TICK = 1.0 / 120.0


def run(live: bool) -> tuple[list[float], list[float], bool]:
    """Tick and render CPU seconds while the doodle is drawn; whether the animal played."""
    base = KioskConfig()
    # Play waits until the whole doodle is drawn (not in the pauses between strokes).
    config = msgspec.structs.replace(
        base, animation=msgspec.structs.replace(base.animation, play_delay=30.0)
    )
    app = KioskApp(config, SIZE, now=0.0, use_gallery=False, live_in_thread=True)
    app._start_visit()
    app.strokes.extend(read_drawing(REPO / "examples" / "cat.inkml"))
    app._after_strokes_changed()
    app._recognize(force=True)
    assert app.character is not None
    app._go_to_motion()
    if not live:
        app._drop_live_player()
    samples = samples_from_strokes(read_drawing(REPO / "examples" / "doodle_sequence.inkml"))
    surface = pygame.Surface(SIZE)
    first = samples[0].time
    length = samples[-1].time - first
    ticks, frames = [], []
    index, played, tick = 0, False, 0
    start = time.perf_counter()
    while tick * TICK <= length + 0.2:
        now = tick * TICK
        delay = start + now - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        while index < len(samples) and samples[index].time - first <= now:
            app.handle_sample(samples[index])
            index += 1
        cpu = time.thread_time()
        app.update(now, TICK)
        ticks.append(time.thread_time() - cpu)
        if tick % 2 == 0:
            cpu = time.thread_time()
            app.render(surface)
            frames.append(time.thread_time() - cpu)
        player = app.live_player
        played = played or (player is not None and player.t > 0.5)
        tick += 1
    assert app.phase is Phase.MOTION
    if app.live_player is not None:
        app.live_player.close()
    return ticks, frames, played


def main() -> None:
    pygame.init()
    print(f"{SIZE[0]}x{SIZE[1]}, ticks at 120 Hz, frames at 60 Hz, doodle_sequence drawn live\n")
    rows = [("live player off (no live reading)", run(live=False))]
    rows.append(("live player on (the animal plays along)", run(live=True)))
    for label, (ticks, frames, played) in rows:
        t = np.array(ticks) * 1e3
        f = np.array(frames) * 1e3
        verdict = "met" if np.percentile(t, 99) < 4.0 else "MISSED"
        print(f"{label}: {len(t)} ticks, {len(f)} frames, animal played: {played}")
        print(
            f"  tick CPU   p50 {np.percentile(t, 50):6.3f} ms  p99 {np.percentile(t, 99):6.3f} ms"
            f"  max {t.max():6.2f} ms   target p99 < 4 ms: {verdict}"
        )
        print(
            f"  render CPU p50 {np.percentile(f, 50):6.3f} ms  p99 {np.percentile(f, 99):6.3f} ms"
            f"  max {f.max():6.2f} ms\n"
        )


if __name__ == "__main__":
    main()
