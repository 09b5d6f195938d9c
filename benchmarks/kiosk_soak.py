"""Soak: 1,000 visits through the kiosk at top speed; memory growth and start-up time.

Each visit draws the hand-built cat in twelve strokes (the real segmenter and
recogniser where they are built), doodles a walk, watches it play, and ends
one of three ways in turn: walking away (idle countdown and reset), "new
animal", or an exception injected into the animation (recovery to attract).
Time is advanced by hand at the loop's tick rate; frames are rendered to an
off-screen surface every few ticks; finished animations go to a real gallery
in a temporary folder. Memory is measured with tracemalloc (Python objects)
and as the process's resident set (RSS).

Targets: memory growth flat, under 5 MB over 1,000 visits (measured from
the end of a warm-up of a tenth of the visits, at most 100, while caches
fill); start-up to the first frame at most 2 s (measured in a fresh process, against the bare
``import pygame`` start-up of the same interpreter as the baseline).

Also (issue 14): what syncing the session file (``os.fsync`` at every pen-up
and phase change) costs per pen-up; ``--sync-only`` prints just that.

    .venv/bin/python benchmarks/kiosk_soak.py [--visits 1000] [--render-every 30] [--sync-only]
"""

from __future__ import annotations

import argparse
import gc
import logging
import os
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import msgspec

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import pygame  # noqa: E402

from kiosk.app.pipeline import Pipeline  # noqa: E402
from kiosk.app.visit import KioskApp, Phase  # noqa: E402
from kiosk.config import KioskConfig  # noqa: E402
from kiosk.gallery import Gallery  # noqa: E402
from tests.app.visitor import Visitor  # noqa: E402

SIZE = (1280, 720)
SCALE, OFFSET = 0.6, (60.0, 50.0)


def rss_mb() -> float:
    with open("/proc/self/statm") as handle:
        pages = int(handle.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 1e6


class SometimesBroken(Pipeline):
    """The real pipeline, with an animation that fails when asked to."""

    fail_next = False

    def animate(self, character, segments, fps, speed):  # type: ignore[no-untyped-def]
        if self.fail_next:
            self.fail_next = False
            raise RuntimeError("injected controller failure")
        return super().animate(character, segments, fps, speed)


def soak_config() -> KioskConfig:
    config = KioskConfig()
    idle = msgspec.structs.replace(
        config.idle, warning_after=2.0, countdown=1.0, play_warning_after=1.0, message_time=0.5
    )
    animation = msgspec.structs.replace(config.animation, loops=1, play_delay=0.3)
    gallery = msgspec.structs.replace(config.gallery, keep_last=20, gif_fps=8.0, gif_width=240)
    return msgspec.structs.replace(config, idle=idle, animation=animation, gallery=gallery)


def one_visit(visitor: Visitor, pipeline: SometimesBroken, ending: int) -> bool:
    app = visitor.app
    if app.phase is not Phase.ATTRACT:
        app.command("reset")
    visitor.draw_cat(pause=0.04)
    if app.phase is not Phase.DECORATE:
        return False
    visitor.press("make_it_move")
    visitor.draw_walk()
    pipeline.fail_next = ending == 2
    visitor.wait(app.config.animation.play_delay + 0.05)
    if ending == 2:
        visitor.wait(app.config.idle.message_time + 0.1)
        return app.phase is Phase.ATTRACT
    if app.phase is not Phase.PLAY or app.animation is None:
        return False
    visitor.wait(app.animation.duration + 0.1)
    if ending == 0:
        visitor.wait(app.config.idle.play_warning_after + app.config.idle.countdown + 0.1)
        return app.phase is Phase.ATTRACT
    visitor.press("new_animal")
    app.command("reset")
    return app.phase is Phase.ATTRACT


def soak(visits: int, render_every: int) -> None:
    # The injected failures are logged with a traceback each; the count is printed instead.
    logging.getLogger("kiosk").setLevel(logging.CRITICAL)
    pygame.font.init()
    folder = Path(tempfile.mkdtemp(prefix="motion-doodles-soak-"))
    gallery = Gallery(folder, keep_last=20, keep_diagnostics=20)
    pipeline = SometimesBroken()
    app = KioskApp(soak_config(), SIZE, now=0.0, gallery=gallery, pipeline=pipeline)
    surface = pygame.Surface(SIZE)
    visitor = Visitor(app, surface=surface, render_every=render_every, scale=SCALE, offset=OFFSET)
    # Lazy imports, numpy's and the recogniser's caches and the font cache fill during the
    # first few dozen visits; the growth that matters is what comes after.
    warm_up = max(1, min(100, visits // 10))
    ok = 0
    started = time.perf_counter()
    base_traced = base_rss = 0.0
    samples: list[tuple[int, float, float]] = []
    tracemalloc.start()
    for index in range(visits):
        ok += one_visit(visitor, pipeline, index % 3)
        if index + 1 == warm_up:
            gallery.wait()
            gc.collect()
            base_traced = tracemalloc.get_traced_memory()[0] / 1e6
            base_rss = rss_mb()
        if warm_up and (index + 1) % max(1, visits // 10) == 0:
            gallery.wait()
            gc.collect()
            samples.append((index + 1, tracemalloc.get_traced_memory()[0] / 1e6, rss_mb()))
    gallery.wait()
    elapsed = time.perf_counter() - started
    gc.collect()
    traced = tracemalloc.get_traced_memory()[0] / 1e6
    rss = rss_mb()
    tracemalloc.stop()
    print(
        f"visits: {visits} ({ok} went as planned), {elapsed:.1f} s,"
        f" {elapsed / visits * 1000:.0f} ms per visit"
    )
    print(f"simulated kiosk time: {visitor.now / 60:.1f} min; failures recovered: {app.failures}")
    print("after visit   traced MB   RSS MB")
    for count, t, r in samples:
        print(f"{count:>11}   {t:9.2f}   {r:6.1f}")
    print(f"memory growth from the warm-up of {warm_up} visits to the end:")
    print(f"  tracemalloc: {traced - base_traced:+.2f} MB (target < 5 MB)")
    print(f"  RSS:         {rss - base_rss:+.2f} MB (target < 5 MB)")
    if len(samples) >= 4:
        half = samples[len(samples) // 2]
        print(f"second half (visit {half[0]} to {samples[-1][0]}):")
        traced_half = samples[-1][1] - half[1]
        rss_half = samples[-1][2] - half[2]
        print(f"  tracemalloc: {traced_half:+.2f} MB, RSS: {rss_half:+.2f} MB")
    print(f"gallery entries kept: {len(gallery.entries())} (keep_last 20)")
    gallery.close()


_FIRST_FRAME = """
import os, sys, time
sys.path.insert(0, {repo!r})
os.environ["SDL_VIDEODRIVER"] = "dummy"
os.environ["SDL_AUDIODRIVER"] = "dummy"
import pygame
pygame.display.init(); pygame.font.init()
window = pygame.display.set_mode((1920, 1080))
from kiosk.config import load_config
from kiosk.app.visit import KioskApp
from kiosk.gallery import Gallery
import tempfile
config = load_config()
gallery = Gallery(__import__("pathlib").Path(tempfile.mkdtemp()))
app = KioskApp(config, (1920, 1080), now=0.0, gallery=gallery)
app.update(0.0, 1 / 120)
app.render(window)
pygame.display.flip()
print("first frame", flush=True)
"""


def startup() -> None:
    def measure(code: str) -> float:
        started = time.perf_counter()
        process = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        if process.returncode != 0:
            raise SystemExit(process.stderr)
        return time.perf_counter() - started

    baseline = min(measure("import pygame") for _ in range(3))
    first = min(measure(_FIRST_FRAME.format(repo=str(REPO))) for _ in range(3))
    print(f"start-up to first frame: {first:.2f} s (target <= 2 s); ")
    print(
        f"  baseline 'import pygame' in a fresh process: {baseline:.2f} s;"
        f" ratio {first / baseline:.1f}x"
    )


def session_sync_cost(strokes: int = 200, points: int = 60) -> None:
    """What ``os.fsync`` at every pen-up and phase change costs the session writer.

    The same visit (``strokes`` strokes of ``points`` samples, a phase change
    every 20 strokes) written to a session file in a temporary folder on the
    gallery's kind of disk, with and without the sync; the cost per pen-up
    is the difference, and the worst single pen-up with the sync is what one
    tick can be held by it.
    """
    from drivers.sample import PenSample
    from kiosk.files.session import SessionWriter

    folder = Path(tempfile.mkdtemp(prefix="motion-doodles-sync-"))
    figures = {}
    for sync in (False, True):
        worst = 0.0
        started = time.perf_counter()
        with SessionWriter(folder / f"s{sync}.jsonl", "bench", (1920, 1080), fsync=sync) as out:
            clock = 0.0
            for stroke in range(strokes):
                if stroke % 20 == 0:
                    out.phase("character" if stroke % 40 == 0 else "motion", clock)
                for k in range(points):
                    clock += 0.005
                    out.sample(PenSample(clock, 100.0 + k, 200.0 + stroke, 0.5, True, True))
                clock += 0.005
                lift = time.perf_counter()
                out.sample(PenSample(clock, 100.0, 200.0, 0.0, False, True))
                worst = max(worst, time.perf_counter() - lift)
        figures[sync] = (time.perf_counter() - started, worst)
        if sync:
            started = time.perf_counter()
            inline = folder / "inline.jsonl"
            with inline.open("w") as handle:
                for _ in range(strokes):
                    handle.write("x" * 60 * points + "\n")
                    handle.flush()
                    os.fsync(handle.fileno())
            figures["inline"] = (time.perf_counter() - started, 0.0)
    print(
        f"session file, {strokes} strokes of {points} samples, a phase change every 20:"
        f" {figures[False][0] * 1e3:.0f} ms written without fsync, {figures[True][0] * 1e3:.0f} ms"
        f" with it (on the writer's sync thread); worst pen-up seen by the caller"
        f" {figures[False][1] * 1e3:.2f} ms without, {figures[True][1] * 1e3:.2f} ms with;"
        f" one fsync on this disk costs {figures['inline'][0] / strokes * 1e3:.2f} ms"
        " (what a pen-up would wait for in line)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--visits", type=int, default=1000)
    parser.add_argument("--render-every", type=int, default=30, help="ticks between frames")
    parser.add_argument("--sync-only", action="store_true", help="only the session fsync cost")
    args = parser.parse_args()
    session_sync_cost()
    if args.sync_only:
        return
    startup()
    soak(args.visits, args.render_every)


if __name__ == "__main__":
    main()
