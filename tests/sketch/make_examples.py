"""Write the example drawings ``examples/cat.inkml``, ``cat_left.inkml``, ``cat_with_ears.inkml``.

Run from the repository root: ``python -m tests.sketch.make_examples [FOLDER]``.
The drawings come from the synthetic generator (:mod:`tests.sketch.synthetic`)
with fixed seeds, so the files are reproducible; they are written with the
small InkML writer here (channels X, Y, T in ms, explicit values) so they do
not depend on the project's own InkML code they help to test.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from kiosk.strokes import Stroke
from tests.sketch.synthetic import PRESETS, SyntheticDrawing, make_drawing

__all__ = ["EXAMPLES", "example_drawing", "inkml_text", "write_examples"]

#: File name -> (seed, keyword arguments of make_drawing). Each fits the default
#: 1920 x 1080 drawing surface with its ground line near y = 820.
EXAMPLES: dict[str, tuple[int, dict[str, object]]] = {
    "cat.inkml": (11, {"offset": (900.0, 520.0)}),
    "cat_left.inkml": (12, {"facing": "left", "offset": (1000.0, 520.0)}),
    "cat_with_ears.inkml": (
        13,
        {"annotations": ("ear", "ear", "whisker", "whisker", "eye"), "offset": (900.0, 520.0)},
    ),
}


def inkml_text(strokes: Sequence[Stroke]) -> str:
    """A W3C InkML document of ``strokes``: channels X, Y (pixels) and T (ms from the start)."""
    origin = float(strokes[0].times[0])
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<ink xmlns="http://www.w3.org/2003/InkML">',
        "  <traceFormat>",
        '    <channel name="X" type="decimal"/>',
        '    <channel name="Y" type="decimal"/>',
        '    <channel name="T" type="decimal" units="ms"/>',
        "  </traceFormat>",
    ]
    for stroke in strokes:
        points = ", ".join(
            f"{x:.2f} {y:.2f} {1000.0 * (t - origin):.1f}"
            for (x, y), t in zip(stroke.points, stroke.times, strict=True)
        )
        lines.append(f"  <trace>{points}</trace>")
    lines.append("</ink>")
    return "\n".join(lines) + "\n"


def example_drawing(name: str) -> SyntheticDrawing:
    """The synthetic drawing behind the example file ``name``."""
    seed, options = EXAMPLES[name]
    rng = np.random.default_rng(seed)
    return make_drawing(
        rng,
        PRESETS["cat"],
        styles=("line", "ellipse"),
        **options,  # type: ignore[arg-type]
    )


def write_examples(folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name in EXAMPLES:
        path = folder / name
        path.write_text(inkml_text(example_drawing(name).strokes), encoding="utf-8")
        written.append(path)
    return written


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples")
    for path in write_examples(target):
        print(path)
