"""How long drawing one frame of the animated drawing takes at 1920x1080.

Target: at most 4 ms per frame (skinning plus drawing every stroke, far legs
included), measured against clearing the surface alone, in the same run;
with render_frame's default fast pen and with the canvas's draw_stroke.
Uses the test cat and, when present, ``examples/cat.inkml`` read by the
recogniser (a real tablet drawing with many more points).
Run: ``.venv/bin/python benchmarks/animation_render.py``.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import pygame

from kiosk.animation import animate
from kiosk.animation.skinning import bind
from kiosk.app.render import render_frame
from kiosk.doodle.model import Segment
from kiosk.sketch.model import Character
from tests.characters import make_cat

PAPER = (250, 248, 240)


def measure(name: str, character: Character, fast: bool, repeats: int = 300) -> None:
    centre = float((character.joint("root")[0] + character.joint("spine_3")[0]) / 2.0)
    animation = animate(character, [Segment("walk", 0.0, 2.0, centre, centre + 500.0)])
    skin = bind(character)
    surface = pygame.Surface((1920, 1080))
    poses = animation.frames
    clear = []
    draw = []
    deform = []
    for k in range(repeats):
        pose = poses[k % len(poses)]
        start = time.perf_counter()
        surface.fill(PAPER)
        middle = time.perf_counter()
        render_frame(surface, character, skin, pose, body_fill=PAPER, fast=fast)
        end = time.perf_counter()
        skin.deform(pose)
        after = time.perf_counter()
        clear.append(middle - start)
        draw.append(end - middle)
        deform.append(after - end)
    points = sum(skin.sizes)
    fill, frame = statistics.median(clear), statistics.median(draw)
    pen = "fast pen" if fast else "draw_stroke"
    print(
        f"{name} ({len(skin.layers)} strokes, {points} points after thinning), {pen}: "
        f"render_frame {frame * 1e3:.2f} ms median at 1920x1080 (target <= 4 ms), "
        f"of which skinning {statistics.median(deform) * 1e3:.2f} ms; "
        f"clearing the surface {fill * 1e3:.2f} ms; frame / clear = {frame / fill:.1f}"
    )


def main() -> None:
    for fast in (True, False):
        measure("hand-built test cat", make_cat(), fast)
    example = Path(__file__).resolve().parents[1] / "examples" / "cat.inkml"
    try:
        from kiosk.files.drawing import read_drawing
        from kiosk.sketch.recognize import recognize

        character = recognize(read_drawing(example))
    except (ImportError, NotImplementedError, OSError):
        return
    for fast in (True, False):
        measure("examples/cat.inkml", character, fast)


if __name__ == "__main__":
    main()
