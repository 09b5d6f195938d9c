"""CPU per loop iteration of attract mode while it cycles through the gallery, 1920x1080.

Target (issue 15): the gallery's previews are decoded off the loop's thread,
ahead of their turn, so no iteration waits for a file: tick CPU p99 under
4 ms and no render much longer than its neighbours when the next entry's
turn comes.

Set-up: a gallery in a temporary folder with three kept animations (the
example cat doing ``examples/doodle_sequence.inkml``, 6.7 s, rendered once at
the gallery's 960x540 and 25 fps in its default WebP, then copied twice);
the real :class:`~kiosk.app.visit.KioskApp` at 1920x1080 in attract mode,
``gallery.attract_seconds`` 2 s, run for 7 s on the real clock, ticking at
120 Hz and rendering every other tick. Measured with ``time.thread_time`` on
the loop's thread: each ``update`` (a tick) and each ``render``, and each
iteration's wall time (a worker holding the GIL would show there). Two runs:
previews decoded in line (as before this issue: the render that first shows
an entry decodes it) and on the previews' worker (``background_previews``).

    .venv/bin/python benchmarks/attract_gallery.py
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import msgspec
import numpy as np
import pygame

from kiosk.app.visit import KioskApp
from kiosk.config import KioskConfig
from kiosk.doodle.interpret import interpret
from kiosk.files.drawing import read_drawing
from kiosk.gallery import Gallery, GalleryAnimation
from kiosk.sketch.recognize import recognize

REPO = Path(__file__).resolve().parents[1]
SIZE = (1920, 1080)
TICK = 1.0 / 120.0
SECONDS = 7.0


def make_gallery(folder: Path) -> Gallery:
    gallery = Gallery(folder)
    cat = recognize(read_drawing(REPO / "examples" / "cat.inkml"))
    segments = interpret(read_drawing(REPO / "examples" / "doodle_sequence.inkml"), cat)
    entry = gallery.save(GalleryAnimation(cat, segments), None)
    assert entry is not None
    for copy in ("a", "b"):
        shutil.copytree(entry, entry.with_name(entry.name + copy))
    gallery.version += 1
    return gallery


def run(gallery: Gallery, background: bool) -> tuple[list[float], list[float], list[float], int]:
    """Tick and render CPU seconds, iteration wall seconds; how many previews were shown."""
    base = KioskConfig()
    config = msgspec.structs.replace(
        base, gallery=msgspec.structs.replace(base.gallery, attract_seconds=2.0)
    )
    app = KioskApp(config, SIZE, now=0.0, gallery=gallery, background_previews=background)
    surface = pygame.Surface(SIZE)
    ticks, frames, walls, shown = [], [], [], set()
    start = time.perf_counter()
    tick = 0
    while tick * TICK <= SECONDS:
        now = tick * TICK
        delay = start + now - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        wall = time.perf_counter()
        cpu = time.thread_time()
        app.update(now, TICK)
        ticks.append(time.thread_time() - cpu)
        if tick % 2 == 0:
            cpu = time.thread_time()
            app.render(surface)
            frames.append(time.thread_time() - cpu)
            if app.painter.gallery_shown is not None:
                shown.add(id(app.painter.gallery_shown))
        walls.append(time.perf_counter() - wall)
        tick += 1
    if app.painter.previews is not None:
        app.painter.previews.close()
    return ticks, frames, walls, len(shown)


def main() -> None:
    pygame.init()
    folder = Path(tempfile.mkdtemp(prefix="motion-doodles-attract-"))
    try:
        gallery = make_gallery(folder)
        entries = gallery.entries()
        kept = gallery.animation_file(entries[0])
        assert kept is not None
        print(
            f"{SIZE[0]}x{SIZE[1]}, ticks at 120 Hz, frames at 60 Hz, attract mode for "
            f"{SECONDS:g} s, {len(entries)} gallery entries ({kept.suffix}, "
            f"{kept.stat().st_size // 1024} KB each), a new one every 2 s\n"
        )
        for label, background in (("decoded in line", False), ("decoded on the worker", True)):
            ticks, frames, walls, shown = run(gallery, background)
            t = np.array(ticks) * 1e3
            f = np.array(frames) * 1e3
            w = np.array(walls) * 1e3
            worst = np.sort(f)[-4:][::-1]
            verdict = "met" if np.percentile(t, 99) < 4.0 else "MISSED"
            print(f"previews {label}: {len(t)} ticks, {len(f)} frames, previews shown: {shown}")
            print(
                f"  tick CPU   p50 {np.percentile(t, 50):6.3f} ms  p99 {np.percentile(t, 99):6.3f}"
                f" ms  max {t.max():6.2f} ms   target p99 < 4 ms: {verdict}"
            )
            print(
                f"  render CPU p50 {np.percentile(f, 50):6.3f} ms  p99 {np.percentile(f, 99):6.3f}"
                f" ms  worst {', '.join(f'{x:.1f}' for x in worst)} ms"
            )
            print(
                f"  iteration wall p99 {np.percentile(w, 99):6.2f} ms  max {w.max():7.1f} ms"
                f"  (over 16.7 ms: {int((w > 1000 / 60).sum())})\n"
            )
        gallery.close()
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
