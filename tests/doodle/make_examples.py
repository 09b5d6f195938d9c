"""Write the example motion doodles in ``examples/`` for the example cat (``examples/cat.inkml``).

The cat stands on the ground line y = 800 with its torso top at 505 (H = 295)
and spans x 350..950, as ``tests/characters.py``'s ``make_cat()``; each
doodle starts beside it and goes right (one goes left). Run from the
repository root::

    .venv/bin/python -m tests.doodle.make_examples

The files are W3C InkML with channels X, Y (pixels) and T (milliseconds from
the doodle's first sample), written by the small writer here so that the
examples do not depend on the reader they help to test.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from xml.sax.saxutils import escape

from kiosk.strokes import Stroke
from tests.doodle.synthetic import DoodleBuilder, SyntheticDoodle

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def inkml(strokes: Sequence[Stroke], title: str) -> str:
    """InkML text for ``strokes``: one trace each, X Y in pixels and T in ms, two decimals."""
    origin = float(strokes[0].times[0])
    traces = []
    for stroke in strokes:
        samples = ", ".join(
            f"{x:.2f} {y:.2f} {(t - origin) * 1000:.2f}"
            for (x, y), t in zip(stroke.points, stroke.times, strict=True)
        )
        traces.append(f"  <trace>{samples}</trace>")
    return "\n".join(
        [
            '<?xml version="1.0" encoding="UTF-8"?>',
            '<ink xmlns="http://www.w3.org/2003/InkML">',
            f'  <annotation type="description">{escape(title)}</annotation>',
            "  <traceFormat>",
            '    <channel name="X" type="decimal" units="px"/>',
            '    <channel name="Y" type="decimal" units="px"/>',
            '    <channel name="T" type="decimal" units="ms"/>',
            "  </traceFormat>",
            *traces,
            "</ink>",
            "",
        ]
    )


def _builder(**more: float) -> DoodleBuilder:
    return DoodleBuilder(x=more.pop("x", 650.0), jitter=1.0, seed=2003, speed=500.0, **more)


#: File name -> (description, how it is drawn, the segment types it reads as).
DOODLES: dict[str, tuple[str, Callable[[], SyntheticDoodle], tuple[str, ...]]] = {
    "walk.inkml": (
        "walk: four arcs between the ground band and the jump line",
        lambda: _builder(height=0.3 * 295).walk(steps=4, stride=150).build(),
        ("walk",),
    ),
    "trot.inkml": (
        "trot: bumps touching the ground 200 px apart",
        lambda: _builder().trot(steps=4, stride=200).build(),
        ("trot",),
    ),
    "gallop.inkml": (
        "gallop: bumps touching the ground 400 px apart",
        lambda: _builder(x=600.0).gallop(steps=3, stride=400).build(),
        ("gallop",),
    ),
    "jump.inkml": (
        "jump: one tall arc, 1.5 H high, from the ground back to it",
        lambda: _builder().jump(length=450, apex=1.5).build(),
        ("jump",),
    ),
    "sit.inkml": (
        "sit: a short trot, a loop, a short trot",
        lambda: _builder().trot(steps=1).sit(size=0.3).trot(steps=1).build(),
        ("trot", "sit", "trot"),
    ),
    "doodle_sequence.inkml": (
        "a sequence in three strokes (two short lifts): stand, trot, jump, walk, sit, trot",
        lambda: (
            _builder(x=420.0)
            .stand(0.8)
            .trot(steps=2, stride=180)
            .break_stroke(8)
            .jump(length=320, apex=1.4)
            .walk(steps=2, stride=130)
            .lift(0.2)
            .sit(size=0.25)
            .trot(steps=1, stride=150)
            .build()
        ),
        ("stand", "trot", "jump", "walk", "sit", "trot"),
    ),
    "doodle_right_to_left.inkml": (
        "drawn right to left: trot then jump, the cat turns and goes left",
        lambda: _builder(x=950.0, heading=-1.0).trot(steps=2, stride=150).jump(length=250).build(),
        ("trot", "jump"),
    ),
}


def main() -> int:
    EXAMPLES.mkdir(exist_ok=True)
    for name, (title, draw, _) in DOODLES.items():
        path = EXAMPLES / name
        path.write_text(inkml(draw().strokes, title), encoding="utf-8")
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
