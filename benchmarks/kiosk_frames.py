"""Frame cost of each kiosk screen at 1920 x 1080: what one render takes, per screen.

Drives one visit with the hand-built cat (the real pipeline where built),
then renders each screen 200 times to an off-screen surface and prints the
median and 95th percentile, against the baseline of filling the surface
once (the least any frame costs). A 60 Hz display leaves 16.7 ms per frame.

    .venv/bin/python benchmarks/kiosk_frames.py
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import pygame  # noqa: E402

from kiosk.app.visit import KioskApp  # noqa: E402
from kiosk.config import KioskConfig  # noqa: E402
from kiosk.gallery import Gallery  # noqa: E402
from tests.app.visitor import Visitor  # noqa: E402

SIZE = (1920, 1080)
REPEATS = 200


def timed(function: object, repeats: int = REPEATS) -> tuple[float, float]:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        function()  # type: ignore[operator]
        times.append((time.perf_counter() - started) * 1000)
    times.sort()
    return statistics.median(times), times[int(len(times) * 0.95) - 1]


def main() -> None:
    pygame.font.init()
    surface = pygame.Surface(SIZE)
    gallery = Gallery(Path(tempfile.mkdtemp(prefix="motion-doodles-frames-")))
    app = KioskApp(KioskConfig(), SIZE, now=0.0, gallery=gallery)
    visitor = Visitor(app, surface=surface)
    baseline, _ = timed(lambda: surface.fill((250, 248, 240)))
    print(f"baseline (one fill): {baseline:.2f} ms")
    print("screen       median ms   p95 ms   x baseline")

    def report(name: str) -> None:
        median, p95 = timed(lambda: app.render(surface))
        print(f"{name:<12} {median:9.2f} {p95:8.2f} {median / baseline:10.1f}")

    visitor.wait(1.0)
    report("attract")
    for stroke in visitor.cat.strokes[:7]:
        visitor.stroke(stroke.points)
    report("draw")
    for stroke in visitor.cat.strokes[7:]:
        visitor.stroke(stroke.points)
    report("decorate")
    visitor.press("make_it_move")
    visitor.draw_walk()
    report("motion")
    visitor.press("play")
    visitor.wait(0.3)
    report("play")
    gallery.close()


if __name__ == "__main__":
    main()
