"""A tiny stand-in for ``motion-doodles run --windowed``: the KioskApp in a real window.

Used by the Xvfb test when the real loop (``kiosk.app.loop``) is not in this
build. Mouse events become pen samples; the app ticks at 120 Hz with
``time.monotonic()`` as its clock; after ``--exit-after`` seconds the last
frame is saved to ``--frame-out`` and the program exits 0.

    python tests/app/window_runner.py --config FILE --exit-after 8 --frame-out last.png
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import pygame

from drivers.sample import PenSample
from kiosk.app.visit import KioskApp
from kiosk.config import load_config
from kiosk.gallery import Gallery


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--config", type=Path)
    parser.add_argument("--exit-after", type=float, default=10.0)
    parser.add_argument("--frame-out", type=Path)
    parser.add_argument("--gallery", type=Path)
    args = parser.parse_args()
    config = load_config(args.config)
    pygame.display.init()
    pygame.font.init()
    size = (config.display.width, config.display.height)
    window = pygame.display.set_mode(size)
    pygame.display.set_caption("Motion Doodles")
    gallery = Gallery(args.gallery) if args.gallery else None
    start = time.monotonic()
    app = KioskApp(config, size, now=0.0, gallery=gallery, use_gallery=gallery is not None)
    dt = 1 / 120
    simulated = 0.0
    down = False
    while time.monotonic() - start < args.exit_after and not app.finished:
        for event in pygame.event.get():
            if event.type in (pygame.MOUSEBUTTONDOWN, pygame.MOUSEBUTTONUP, pygame.MOUSEMOTION):
                if event.type == pygame.MOUSEBUTTONDOWN and event.button == 1:
                    down = True
                elif event.type == pygame.MOUSEBUTTONUP and event.button == 1:
                    down = False
                x, y = event.pos
                app.handle_sample(
                    PenSample(
                        time.monotonic() - start,
                        x,
                        y,
                        1.0 if down else 0.0,
                        down,
                        True,
                        source="mouse",
                    )
                )
            else:
                app.handle_event(event)
        while simulated + dt <= time.monotonic() - start:
            simulated += dt
            app.update(simulated, dt)
        app.render(window)
        pygame.display.flip()
        time.sleep(0.005)
    if args.frame_out is not None:
        pygame.image.save(window, str(args.frame_out))
    pygame.quit()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
