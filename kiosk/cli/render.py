"""``motion-doodles render CAT DOODLE -o OUT.gif|OUT.png|DIR``: the animation as the kiosk shows it.

The drawn strokes ride on the animated skeleton (far legs behind, shaded),
on paper with the ground line, scaled to fit ``--width`` x ``--height``.
``OUT.gif`` is a looping GIF at ``--fps`` (default 25: GIF frame times are
whole centiseconds); ``OUT.png`` a still of the frame at ``--time`` seconds
(default: the middle of the animation); any other ``OUT`` a folder of
numbered PNG frames (``frame_00000.png`` ...), made if missing.
``--skeleton`` draws the bones over the drawing. Exit codes as the contract (``docs/contract.md``)
says.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from kiosk.cli.animate import add_inputs, load
from kiosk.errors import UnusableInput

PAPER = (250, 248, 240)


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "render",
        help="render the animated drawing to a GIF, a PNG still or a folder of PNG frames",
        description="Animate the cat along its doodle and save what the kiosk shows.",
    )
    add_inputs(parser, 25.0)
    parser.add_argument(
        "-o", "--output", required=True, metavar="OUT", help="OUT.gif, OUT.png or a folder"
    )
    parser.add_argument("--width", type=int, default=960, help="image width (default 960)")
    parser.add_argument("--height", type=int, default=540, help="image height (default 540)")
    parser.add_argument("--time", type=float, default=None, help="seconds into it, for a PNG")
    parser.add_argument("--skeleton", action="store_true", help="draw the skeleton on top")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    if not (16 <= args.width <= 7680 and 16 <= args.height <= 4320):
        raise UnusableInput(f"image size {args.width}x{args.height} is out of range")
    output = Path(args.output)
    character, animation = load(args)
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    import pygame

    from kiosk.animation.skinning import bind
    from kiosk.app.gif import save_gif
    from kiosk.app.render import fit_view, render_frame

    skin = bind(character)
    size = (args.width, args.height)
    scale, offset = fit_view(character, skin, animation, size)
    # Six drawing pixels wide, but never thinner than two on the image.
    width = max(6.0, 2.0 / max(scale, 1e-6))

    def draw(index: int) -> pygame.Surface:
        surface = pygame.Surface(size)
        surface.fill(PAPER)
        render_frame(
            surface,
            character,
            skin,
            animation.frames[index],
            show_skeleton=args.skeleton,
            scale=scale,
            offset=offset,
            width=width / max(scale, 1e-6),
            body_fill=PAPER,
        )
        return surface

    frames = range(len(animation.frames))
    suffix = output.suffix.lower()
    try:
        if suffix == ".gif":
            count = save_gif(output, (draw(i) for i in frames), animation.fps)
            print(f"wrote {count} frames to {output}")
        elif suffix == ".png":
            time = animation.duration / 2.0 if args.time is None else args.time
            index = min(max(0, round(time * animation.fps)), len(animation.frames) - 1)
            pygame.image.save(draw(index), str(output))
            print(f"wrote frame {index} ({animation.frames[index].t:.2f} s) to {output}")
        else:
            output.mkdir(parents=True, exist_ok=True)
            for i in frames:
                pygame.image.save(draw(i), str(output / f"frame_{i:05d}.png"))
            print(f"wrote {len(animation.frames)} frames to {output}/")
    except (OSError, pygame.error) as error:
        raise UnusableInput(f"{output}: cannot write: {error}") from None
    return 0
