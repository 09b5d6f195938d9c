"""How big the gallery's kept animations are per second of animation, in each format.

The gallery renders each finished animation from the skeleton (not a screen
capture) at ``gallery.gif_width`` (default 960, 16:9) and ``gallery.gif_fps``
(default 25) and keeps it as ``gallery.format``. This renders
``examples/cat.inkml`` along ``examples/doodle_sequence.inkml`` (walk, jump,
trot ...) through the gallery's own writer for every format and prints the
file size per second of animation and the time it took (CPU-bound: drawing
every frame with the kiosk's pen, then encoding). No target: the figures
are for choosing a format and a ``keep_last``.
Run: ``.venv/bin/python benchmarks/gallery_size.py [WIDTH [FPS]]``.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kiosk.config import GallerySettings
from kiosk.doodle.interpret import interpret
from kiosk.files.drawing import read_drawing
from kiosk.gallery import SUFFIXES, GalleryAnimation, frame_size, render_animation
from kiosk.sketch.recognize import recognize

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    defaults = GallerySettings()
    width = int(sys.argv[1]) if len(sys.argv) > 1 else defaults.gif_width
    fps = float(sys.argv[2]) if len(sys.argv) > 2 else defaults.gif_fps
    character = recognize(read_drawing(REPO / "examples" / "cat.inkml"))
    segments = interpret(read_drawing(REPO / "examples" / "doodle_sequence.inkml"), character)
    animation = GalleryAnimation(character, segments)
    seconds = sum(s.duration for s in segments)
    size = frame_size(width)
    print(f"{len(segments)} segments, {seconds:.2f} s, {size[0]}x{size[1]} at {fps:g} fps")
    print(f"{'format':8} {'frames':>6} {'KB':>8} {'KB/s':>8} {'render s':>9}")
    with tempfile.TemporaryDirectory() as folder:
        for fmt, suffix in SUFFIXES.items():
            path = Path(folder) / f"animation{suffix}"
            start = time.process_time()
            count = render_animation(path, animation, fmt, width, fps)
            spent = time.process_time() - start
            kilobytes = path.stat().st_size / 1024.0
            played = count / fps
            print(
                f"{fmt:8} {count:6d} {kilobytes:8.0f} {kilobytes / played:8.0f} {spent:9.1f}"
                + ("  (the default)" if fmt == defaults.format else "")
            )


if __name__ == "__main__":
    main()
