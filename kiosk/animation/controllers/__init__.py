"""One controller per motion type, registered in :data:`kiosk.animation.plan.CONTROLLERS`.

Importing this package registers them all; a new motion is one more module
here (and its name in ``_MODULES``).
"""

from __future__ import annotations

import importlib

from kiosk.animation.plan import CONTROLLERS

__all__ = ["CONTROLLERS"]

_MODULES = ("stand", "walk", "trot", "gallop", "jump", "sit")

for _name in _MODULES:
    importlib.import_module(f"{__name__}.{_name}")
