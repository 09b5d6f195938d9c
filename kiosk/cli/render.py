"""``motion-doodles render CAT DOODLE -o OUT``: the animation as the kiosk shows it, to keep.

The drawn strokes ride on the animated skeleton (far legs behind, shaded),
drawn with the kiosk's pen, whose width follows the drawing's own pen
pressure, on ``--background`` (the kiosk's paper by default; ``transparent``
for GIF, WebP, APNG and PNG) with the ground line, the whole animation fitted
into ``--size`` (default 960x540) at ``--fps`` (default 25). ``OUT``'s suffix
picks the format, or ``--format`` does:

* ``.mp4``: H.264 video (even width and height);
* ``.webp``: animated WebP; ``.apng``: animated PNG; ``.gif``: GIF (at most 50 fps);
* ``.png``: a still of the frame at ``--time`` seconds (default: the middle);
* no suffix: a folder of numbered PNG frames (``frame_00000.png`` ...).

Several doodles, a folder of them, or a folder of session recordings make a
batch (see :mod:`kiosk.cli.batch`): ``-o`` is then a folder, each animation
is named after its doodle (or visit), and the drawings are rendered on all
cores. A long render shows its progress on a terminal. Files are written
under a temporary name and moved into place, so a failed write leaves
nothing half-written. ``--skeleton`` draws the bones over the drawing.
Bad arguments (unknown format, size out of range, a folder that cannot be
written) exit 2 with one line; other exit codes as the contract
(``docs/contract.md``) says.
"""

from __future__ import annotations

import argparse
import os
from dataclasses import replace
from pathlib import Path
from typing import Any

from kiosk.cli.animate import add_inputs, check_species, load
from kiosk.cli.batch import Job, Progress, jobs_for, run_jobs
from kiosk.errors import UnusableInput
from kiosk.export import FORMATS, check_writable, format_for, suffix_of

#: Image sizes accepted, (low, high) for width and for height.
WIDTHS = (16, 7680)
HEIGHTS = (16, 4320)
#: Frames above which a single render shows its progress (on a terminal).
PROGRESS_FRAMES = 50


def size(text: str) -> tuple[int, int]:
    """argparse type: ``WIDTHxHEIGHT`` in whole pixels."""
    parts = text.lower().replace("*", "x").split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not WIDTHxHEIGHT: {text!r}") from None
    return width, height


def background(text: str) -> str:
    """argparse type: a colour :func:`kiosk.app.footage.parse_background` takes (checked late)."""
    from kiosk.app.footage import parse_background

    try:
        parse_background(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None
    return text


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "render",
        help="render the animated drawing to MP4, WebP, APNG, GIF, a PNG still or PNG frames",
        description="Animate the cat along its doodle and save what the kiosk shows.",
    )
    add_inputs(parser, 25.0)
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT",
        help="OUT.mp4, OUT.webp, OUT.apng, OUT.gif, OUT.png or a folder (a batch: a folder)",
    )
    parser.add_argument(
        "--format", choices=FORMATS, default=None, help="the format (default: from OUT's suffix)"
    )
    parser.add_argument(
        "--size", type=size, default=None, metavar="WxH", help="image size (default 960x540)"
    )
    parser.add_argument("--width", type=int, default=960, help=argparse.SUPPRESS)
    parser.add_argument("--height", type=int, default=540, help=argparse.SUPPRESS)
    parser.add_argument(
        "--background",
        type=background,
        default="paper",
        metavar="COLOUR",
        help="paper (default), white, black, #rrggbb, r,g,b or transparent",
    )
    parser.add_argument("--time", type=float, default=None, help="seconds into it, for a PNG")
    parser.add_argument("--skeleton", action="store_true", help="draw the skeleton on top")
    parser.set_defaults(handler=run)


def _plan(args: argparse.Namespace) -> list[tuple[Job, Path, str]]:
    """Each job with its output path and format, every argument checked first."""
    width, height = args.size if args.size is not None else (args.width, args.height)
    if not (WIDTHS[0] <= width <= WIDTHS[1] and HEIGHTS[0] <= height <= HEIGHTS[1]):
        raise UnusableInput(
            f"image size {width}x{height} is out of range "
            f"({WIDTHS[0]}..{WIDTHS[1]} x {HEIGHTS[0]}..{HEIGHTS[1]})"
        )
    args.size = (width, height)
    check_species(args)
    output = Path(args.output)
    jobs = jobs_for(args.cat, args.doodles)
    if len(jobs) == 1:
        fmt = format_for(output, args.format)
        plan = [(jobs[0], output, fmt)]
        folder = output if fmt == "frames" else output.parent
    else:
        if output.suffix and not output.is_dir():
            raise UnusableInput(f"{output}: with {len(jobs)} drawings, -o names a folder")
        fmt = args.format or "gif"
        plan = [(job, output / f"{job.name}{suffix_of(fmt)}", fmt) for job in jobs]
        folder = output
    from kiosk.app.footage import parse_background
    from kiosk.export import GIF_MAX_FPS

    transparent = parse_background(args.background) is None
    if fmt == "mp4" and transparent:
        raise UnusableInput("MP4 has no transparency: give --background a colour")
    if fmt == "mp4" and (width % 2 or height % 2):
        raise UnusableInput(f"MP4 (H.264) needs an even width and height, not {width}x{height}")
    if fmt == "gif" and args.fps > GIF_MAX_FPS:
        raise UnusableInput(f"GIF plays at most {GIF_MAX_FPS:g} fps, not {args.fps:g}")
    check_writable(folder)
    return plan


def render_one(args: argparse.Namespace) -> str:
    """Render the one animation ``args`` names to ``args.output_path``; what was written."""
    character, animation = load(args)
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from kiosk.app.footage import footage, parse_background
    from kiosk.export import write_animation, write_png

    output: Path = args.output_path
    source = footage(
        character,
        animation,
        args.size,
        parse_background(args.background),
        skeleton=args.skeleton,
    )
    if args.fmt == "png":
        time = animation.duration / 2.0 if args.time is None else args.time
        index = min(max(0, round(time * animation.fps)), source.count - 1)
        write_png(output, source.frame(index))
        return f"wrote frame {index} ({animation.frames[index].t:.2f} s) to {output}"
    progress = Progress(f"rendering {output.name}")
    if not args.show_progress or source.count < PROGRESS_FRAMES:
        progress.enabled = False
    try:
        count = write_animation(output, source, args.fmt, progress=progress)
    finally:
        progress.close()
    where = f"{output}/" if args.fmt == "frames" else str(output)
    return f"wrote {count} frames ({source.duration:.2f} s at {animation.fps:g} fps) to {where}"


def run(args: argparse.Namespace) -> int:
    plan = _plan(args)
    args.show_progress = len(plan) == 1
    jobs = [replace(job, extra=(("output_path", path), ("fmt", fmt))) for job, path, fmt in plan]
    return run_jobs(render_one, args, jobs, "render", label="rendering")
