"""One controller per motion type, registered in :data:`kiosk.animation.plan.CONTROLLERS`.

Importing this package imports the ``animator`` module of every motion in
:data:`kiosk.motions.MOTIONS`, and each registers itself with
:func:`~kiosk.animation.plan.controller`. A new motion is one more module
(here or anywhere) and its entry in the table.
"""

from __future__ import annotations

import importlib

from kiosk import motions
from kiosk.animation.plan import CONTROLLERS

__all__ = ["CONTROLLERS", "load_animators"]


def load_animators() -> dict[str, object]:
    """Import every motion's animator; :data:`CONTROLLERS` then has each (idempotent)."""
    for entry in motions.MOTIONS:
        importlib.import_module(entry.animator)
        if entry.name not in CONTROLLERS:
            raise ImportError(
                f"{entry.animator} registers no animation controller called {entry.name!r}"
            )
    return dict(CONTROLLERS)


load_animators()
