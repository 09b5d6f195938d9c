"""The application the loop runs for ``run`` and ``replay``: :func:`make_application`.

Always the full kiosk (:class:`kiosk.app.visit.KioskApp`); its stages are
imported directly (:mod:`kiosk.app.pipeline`), so a build that lacks one
fails here, at start, not in the middle of a visit.
"""

from __future__ import annotations

from pathlib import Path

from kiosk.app.visit import KioskApp
from kiosk.config import KioskConfig
from kiosk.gallery import Gallery
from kiosk.service import Notifier

__all__ = ["make_application"]


def make_application(
    config: KioskConfig,
    surface_size: tuple[int, int],
    now: float,
    *,
    notifier: Notifier | None = None,
    gallery: Gallery | None = None,
    session_dir: Path | None = None,
    finish_after_play: bool = False,
    source: str = "",
    use_gallery: bool = True,
    live_in_thread: bool = True,
    background_reading: bool = False,
    background_previews: bool = False,
    species: str = "guess",
) -> KioskApp:
    """The kiosk for ``config`` on a ``surface_size`` surface, at simulated ``now``.

    ``finish_after_play`` makes the application report ``finished`` once an
    animation has played through (replays); ``source`` names the pen device;
    ``use_gallery`` False keeps nothing and shows no earlier visitors' work
    (replays: their frames must not depend on what earlier runs left behind);
    ``live_in_thread`` False plays the doodle while it is drawn without a worker
    thread (a replay on a simulated clock: the same input, the same frames).
    ``species`` the play screen's first choice of how the animal moves;
    ``background_reading`` reads the drawing off the loop thread (the live
    kiosk on the real clock; a simulated clock reads in line, deterministically);
    ``background_previews`` likewise decodes attract mode's gallery previews.
    """
    return KioskApp(
        config,
        surface_size,
        now=now,
        notifier=notifier,
        gallery=gallery,
        session_dir=session_dir,
        finish_after_play=finish_after_play,
        source=source,
        use_gallery=use_gallery,
        live_in_thread=live_in_thread,
        background_reading=background_reading,
        background_previews=background_previews,
        species=species,
    )
