"""Motion Doodles: draw a quadruped in twelve strokes, doodle its motion, watch it move.

Layout (data flows one way, top to bottom):

- ``kiosk.strokes``: pen samples to strokes (pure); ``kiosk.peaks``: peaks of a signal (pure).
- ``kiosk.sketch``: twelve strokes to a labelled 26-joint skeleton (pure).
- ``kiosk.doodle``: the motion doodle to a queue of controller segments (pure).
- ``kiosk.animation``: key frames, splines, IK and skinning to poses (pure).
- ``kiosk.files``: InkML, session recordings, reading any drawing file.
- ``kiosk.app``: the pygame loop, screens and rendering.
- ``kiosk.cli``: the ``motion-doodles`` command.

The pure packages import numpy and scipy (and msgspec, to declare their
settings) only: no pygame, no files, no clocks. ``lint-imports`` checks this
(the contracts are in ``pyproject.toml``). What scripts may rely on (formats,
names, JSON, exit codes) is ``docs/contract.md``.
"""

import os as _os

# pygame prints a banner on stdout when imported; command output must stay clean.
_os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")


__version__ = "0.1.0"
