"""Which application the loop runs: :func:`make_application`.

The full kiosk (``kiosk.app.visit.KioskApp``: attract, draw, decorate,
motion and play screens) when it is importable, otherwise the plain
:class:`~kiosk.app.drawing_app.DrawingApp`, so ``run`` and ``replay`` work
in every build. Both are constructed the same way here and nowhere else.
"""

from __future__ import annotations

import importlib
import inspect
import logging
from pathlib import Path
from typing import Any

from kiosk.app.application import Application
from kiosk.app.drawing_app import DrawingApp
from kiosk.config import KioskConfig

__all__ = ["CORE_MODULES", "make_application", "preload_core"]

log = logging.getLogger(__name__)


#: The pure core the kiosk's screens call into. Importing them (and scipy with them)
#: takes seconds on a slow machine; done lazily it would stall the first doodle.
CORE_MODULES = ("kiosk.sketch.recognize", "kiosk.doodle.interpret", "kiosk.animation")


def preload_core() -> list[str]:
    """Import :data:`CORE_MODULES` now, before the loop runs; the names that imported."""
    loaded = []
    for name in CORE_MODULES:
        try:
            importlib.import_module(name)
        except ImportError as error:
            log.info("%s is not available: %s", name, error)
        except Exception:  # a half-built module must not stop the kiosk starting
            log.warning("importing %s failed", name, exc_info=True)
        else:
            loaded.append(name)
    return loaded


def make_application(
    config: KioskConfig,
    surface_size: tuple[int, int],
    now: float,
    *,
    notifier: Any = None,
    gallery: Any = None,
    session_dir: Path | None = None,
    finish_after_play: bool = False,
    source: str = "",
    use_gallery: bool = True,
    prefer_simple: bool = False,
) -> Application:
    """The kiosk application for ``config`` on a ``surface_size`` surface, at simulated ``now``.

    ``finish_after_play`` makes the application report ``finished`` once an
    animation has played through (replays); ``source`` names the pen device;
    ``use_gallery`` False keeps nothing and shows no earlier visitors' work
    (replays: their frames must not depend on what earlier runs left behind);
    ``prefer_simple`` forces the :class:`DrawingApp` (tests, benchmarks).
    The kiosk's pure core is imported first (:func:`preload_core`), so no
    first-use import stalls the loop later.
    """
    if not prefer_simple:
        try:
            visit = importlib.import_module("kiosk.app.visit")
        except ModuleNotFoundError as error:
            if error.name != "kiosk.app.visit":
                raise
            log.info("the kiosk screens are not part of this build; running the drawing canvas")
        else:
            preload_core()
            options: dict[str, Any] = {
                "now": now,
                "notifier": notifier,
                "gallery": gallery,
                "session_dir": session_dir,
                "finish_after_play": finish_after_play,
                "source": source,
                "use_gallery": use_gallery,
            }
            accepted = inspect.signature(visit.KioskApp).parameters
            kiosk_app: Application = visit.KioskApp(
                config,
                surface_size,
                **{key: value for key, value in options.items() if key in accepted},
            )
            return kiosk_app
    return DrawingApp(config, surface_size, now=now)
