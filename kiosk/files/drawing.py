"""Read any drawing file the contract lists into strokes, choosing the reader by its name.

``.inkml`` -> :mod:`kiosk.files.inkml`; ``.jsonl`` -> :mod:`kiosk.files.session`;
``.hid`` (hid-recorder) and ``.events`` / ``.ev`` / ``.evemu`` (evemu) ->
decoded through the driver code (:mod:`drivers.recordings`), device units
mapped onto the drawing surface. Every problem is an
:class:`~kiosk.errors.UnusableInput` naming the file.
"""

from __future__ import annotations

from pathlib import Path

from kiosk.strokes import Stroke

__all__ = ["read_drawing"]


def read_drawing(path: str | Path) -> list[Stroke]:
    """The strokes of ``path`` in file order (at least one), or ``UnusableInput``."""
    raise NotImplementedError
