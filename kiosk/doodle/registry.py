"""Which controller modules exist, by name, and loading them in the configured order.

A new motion is one module under :mod:`kiosk.doodle.controllers` exposing
``CONTROLLER``, one line in :data:`CONTROLLER_MODULES`, and its name in the
``doodle.controllers`` setting (the order controllers are asked in).

Imports nothing at module level, so that settings can check names against
it without pulling the controllers in.
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from typing import TYPE_CHECKING

from kiosk.errors import UnusableInput

if TYPE_CHECKING:
    from kiosk.doodle.controllers.base import Controller

__all__ = ["CONTROLLER_MODULES", "load_controllers"]

#: Controller name -> module that defines ``CONTROLLER``.
CONTROLLER_MODULES: dict[str, str] = {
    "stand": "kiosk.doodle.controllers.stand",
    "sit": "kiosk.doodle.controllers.sit",
    "jump": "kiosk.doodle.controllers.jump",
    "gallop": "kiosk.doodle.controllers.gallop",
    "trot": "kiosk.doodle.controllers.trot",
    "walk": "kiosk.doodle.controllers.walk",
}

_loaded: dict[str, Controller] = {}


def load_controllers(names: Sequence[str]) -> tuple[Controller, ...]:
    """The controllers called ``names``, in that order (``UnusableInput`` for an unknown name)."""
    out = []
    for name in names:
        if name not in _loaded:
            module_name = CONTROLLER_MODULES.get(name)
            if module_name is None:
                known = " ".join(CONTROLLER_MODULES)
                raise UnusableInput(f"unknown doodle controller {name!r} (known: {known})")
            controller = importlib.import_module(module_name).CONTROLLER
            if controller.name != name:
                raise UnusableInput(
                    f"doodle controller module {module_name} is called {controller.name!r}, "
                    f"not {name!r}"
                )
            _loaded[name] = controller
        out.append(_loaded[name])
    return tuple(out)
