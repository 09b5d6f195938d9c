"""Loading the doodle controllers the settings name, in the configured order.

Which module defines a motion's controller is written in the one table of
motions, :data:`kiosk.motions.MOTIONS` (its ``doodle`` module exposes
``CONTROLLER``); the ``doodle.controllers`` setting says which are asked and
in what order. Imports no controller at module level, so that settings can
check names without pulling the controllers in.
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from typing import TYPE_CHECKING

from kiosk import motions
from kiosk.errors import UnusableInput

if TYPE_CHECKING:
    from kiosk.doodle.controllers.base import Controller

__all__ = ["controller_module", "load_controllers"]

#: Controllers loaded so far, by (name, module).
_loaded: dict[tuple[str, str], Controller] = {}


def controller_module(name: str) -> str:
    """The module defining the doodle controller of motion ``name`` (``UnusableInput``: none)."""
    entry = motions.motion(name)
    if entry is None:
        known = " ".join(motions.names())
        raise UnusableInput(f"unknown doodle controller {name!r} (known: {known})")
    return entry.doodle


def load_controllers(names: Sequence[str]) -> tuple[Controller, ...]:
    """The controllers called ``names``, in that order (``UnusableInput`` for an unknown name)."""
    out = []
    for name in names:
        module_name = controller_module(name)
        key = (name, module_name)
        if key not in _loaded:
            controller = importlib.import_module(module_name).CONTROLLER
            if controller.name != name:
                raise UnusableInput(
                    f"doodle controller module {module_name} is called {controller.name!r}, "
                    f"not {name!r}"
                )
            _loaded[key] = controller
        out.append(_loaded[key])
    return tuple(out)
