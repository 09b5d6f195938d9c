"""Attract mode's gallery previews, decoded ahead of time and off the loop's thread.

Decoding a kept animation (a WebP, GIF, APNG or MP4 of a few hundred
frames, :meth:`kiosk.gallery.Gallery.load`) takes a good part of a second,
and listing the gallery's folder touches the disk: neither may happen in a
loop iteration. :class:`PreviewLoader` does both on a worker thread
(``threaded``): the attract screen asks for the entry it shows and the one
it shows next (:meth:`PreviewLoader.want`), gets whatever is decoded by now
(:meth:`PreviewLoader.preview`, never waiting), and the worker decodes the
wanted ones in order, so the next entry is ready before its turn comes. A
few previews are kept (the wanted ones first), the rest dropped.

In line (``threaded=False``: tests and replays on a simulated clock) the
same calls decode on the caller's thread, so the same input gives the same
frames.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pygame

from kiosk.gallery import Gallery

__all__ = ["Preview", "PreviewLoader"]

log = logging.getLogger(__name__)

#: Entries of the gallery the attract screen cycles through, newest first.
NEWEST = 12


@dataclass(frozen=True)
class Preview:
    """A decoded gallery animation: its frames as surfaces (none: unreadable) and its rate."""

    frames: list[pygame.Surface]
    fps: float


def _decode(gallery: Gallery, entry: Path) -> Preview:
    loaded = gallery.load(entry)
    if loaded is None:
        return Preview([], 25.0)
    frames = [pygame.image.frombytes(f, loaded.size, "RGB") for f in loaded.frames]
    return Preview(frames, loaded.fps)


class PreviewLoader:
    """The gallery's newest entries and their decoded previews (see the module docstring)."""

    def __init__(self, gallery: Gallery, *, threaded: bool = True, keep: int = 3) -> None:
        self.gallery = gallery
        self.keep = max(keep, 2)
        self._threaded = threaded
        self._lock = threading.Lock()
        self._wake = threading.Condition(self._lock)
        self._entries: list[Path] | None = None
        self._listed_version: int | None = None
        self._previews: dict[Path, Preview] = {}
        self._wanted: list[Path] = []
        self._busy = False
        self._closed = False
        self._worker: threading.Thread | None = None

    # --- what the attract screen calls (never waits in threaded mode) ----------------------

    def entries(self) -> list[Path] | None:
        """The newest entries, or ``None`` while the first listing is not there yet."""
        version = self.gallery.version
        if not self._threaded:
            if self._listed_version != version:
                self._entries = self.gallery.entries()[:NEWEST]
                self._listed_version = version
            return self._entries
        with self._lock:
            if self._listed_version != version:
                self._start()
                self._wake.notify_all()
            return self._entries

    def want(self, entries: Sequence[Path]) -> None:
        """Decode ``entries`` (the one shown first), keeping them rather than others."""
        wanted = list(dict.fromkeys(entries))
        if not self._threaded:
            self._wanted = wanted
            for entry in wanted:
                if entry not in self._previews:
                    self._store(entry, _decode(self.gallery, entry))
            return
        with self._lock:
            if wanted == self._wanted:
                return
            self._wanted = wanted
            self._start()
            self._wake.notify_all()

    def preview(self, entry: Path) -> Preview | None:
        """``entry``'s preview if it is decoded (in line: decoded now), else ``None``."""
        if not self._threaded and entry not in self._previews:
            self._store(entry, _decode(self.gallery, entry))
        with self._lock:
            return self._previews.get(entry)

    # --- the worker ---------------------------------------------------------------------

    def _store(self, entry: Path, preview: Preview) -> None:
        with self._lock:
            self._previews[entry] = preview
            # Keep the wanted ones, then the newest decoded, up to ``keep``.
            order = [e for e in self._wanted if e in self._previews]
            order += [e for e in reversed(self._previews) if e not in order]
            for dropped in order[self.keep :]:
                del self._previews[dropped]

    def _start(self) -> None:
        """Start the worker (the lock held)."""
        if self._worker is None and not self._closed:
            self._worker = threading.Thread(target=self._run, name="previews", daemon=True)
            self._worker.start()

    def _next_job(self) -> tuple[str, Path | None] | None:
        """What to do next (the lock held): list the gallery, decode an entry, or nothing."""
        if self._listed_version != self.gallery.version:
            return ("list", None)
        for entry in self._wanted:
            if entry not in self._previews:
                return ("decode", entry)
        return None

    def _run(self) -> None:
        while True:
            with self._lock:
                job = self._next_job()
                while job is None and not self._closed:
                    self._busy = False
                    self._wake.notify_all()
                    self._wake.wait()
                    job = self._next_job()
                if self._closed or job is None:
                    return
                self._busy = True
            kind, entry = job
            try:
                if kind == "list":
                    version = self.gallery.version
                    entries = self.gallery.entries()[:NEWEST]
                    with self._lock:
                        self._entries, self._listed_version = entries, version
                elif entry is not None:
                    self._store(entry, _decode(self.gallery, entry))
            except Exception:  # the attract screen shows the demonstration instead
                log.exception("reading the gallery for attract mode failed")
                with self._lock:
                    if kind == "list":
                        self._entries, self._listed_version = [], self.gallery.version
                    elif entry is not None:
                        self._previews[entry] = Preview([], 25.0)

    def wait(self, timeout: float = 10.0) -> None:
        """Until the worker has done everything asked so far (tests and benchmarks)."""
        if not self._threaded:
            return
        with self._lock:
            self._start()
            self._wake.notify_all()
            self._wake.wait_for(lambda: self._next_job() is None and not self._busy, timeout)

    def close(self) -> None:
        with self._lock:
            self._closed = True
            self._wake.notify_all()
        if self._worker is not None:
            self._worker.join(timeout=5.0)
