"""The gallery: finished animations (a GIF and the session recording) kept on this machine.

Layout of the data directory (``gallery.directory``, else ``$STATE_DIRECTORY``
under systemd, else ``$XDG_DATA_HOME/motion-doodles``)::

    current/            the recording of the visit in progress
    entries/<stamp>/    animation.gif, session.jsonl: the last ``keep_last``
    diagnostics/<stamp>/ session.jsonl, error.txt: visits that failed

Privacy: nothing here ever leaves the machine (the service runs with
``PrivateNetwork=yes``). With ``keep_visitor_drawings = false`` no drawing is
kept: no gallery entry, and no recording of a failed visit under
``diagnostics/`` unless ``keep_failed_visits = true`` asks for those (its
default, ``"auto"``, follows ``keep_visitor_drawings``); whatever an earlier
run kept that is no longer allowed is deleted at start. A visit
abandoned before its animation played is deleted, not kept.

Writing a GIF takes a moment, so :meth:`Gallery.save_async` does it on a
worker thread. Frames arrive as RGB bytes (copied off the screen by the
visit) and are written with the project's one GIF writer,
:func:`kiosk.app.gif.save_gif` (one palette for the whole animation).
"""

from __future__ import annotations

import logging
import os
import queue
import shutil
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from PIL import Image

from kiosk.config import GallerySettings

__all__ = ["Gallery", "GalleryFrames", "data_directory"]

log = logging.getLogger(__name__)

GIF_NAME = "animation.gif"
SESSION_NAME = "session.jsonl"


@dataclass(frozen=True)
class GalleryFrames:
    """An animation as RGB frames: ``frames`` are ``width * height * 3`` bytes each."""

    size: tuple[int, int]
    fps: float
    frames: Sequence[bytes]


def data_directory(settings: GallerySettings, environ: Mapping[str, str] | None = None) -> Path:
    """Where the gallery lives: the setting, ``$STATE_DIRECTORY``, or the user data dir."""
    env = os.environ if environ is None else environ
    if settings.directory:
        return Path(settings.directory).expanduser()
    state = env.get("STATE_DIRECTORY", "")
    if state:
        return Path(state.split(":")[0])
    data_home = env.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data_home) / "motion-doodles"


class Gallery:
    """The data directory: recordings in progress, kept animations, diagnostics."""

    def __init__(
        self,
        directory: Path,
        keep_last: int = 20,
        keep_diagnostics: int = 20,
        keep_visitor_drawings: bool = True,
        enabled: bool = True,
        keep_failed_visits: bool | None = None,
    ) -> None:
        self.directory = directory
        self.keep_last = keep_last
        self.keep_diagnostics = keep_diagnostics
        self.keep_visitor_drawings = keep_visitor_drawings
        #: Recordings of failed visits go to diagnostics/ (None: as keep_visitor_drawings).
        self.keep_failed_visits = (
            keep_visitor_drawings if keep_failed_visits is None else keep_failed_visits
        )
        self.enabled = enabled
        self._counter = 0
        self._lock = threading.Lock()
        self._jobs: queue.Queue[tuple[GalleryFrames, Path | None] | None] = queue.Queue()
        self._worker: threading.Thread | None = None
        self.version = 0  # bumped whenever an entry is added, for the attract screen
        self._prepare()

    @classmethod
    def from_settings(
        cls, settings: GallerySettings, environ: Mapping[str, str] | None = None
    ) -> Gallery:
        return cls(
            data_directory(settings, environ),
            keep_last=settings.keep_last,
            keep_diagnostics=settings.keep_diagnostics,
            keep_visitor_drawings=settings.keep_visitor_drawings,
            enabled=settings.enabled,
            keep_failed_visits=settings.failed_visits_kept,
        )

    @property
    def keeps_animations(self) -> bool:
        return self.keep_visitor_drawings and self.enabled and self.keep_last > 0

    def _prepare(self) -> None:
        """Create the folders; recover what a crash left behind; enforce privacy."""
        if not self.keep_visitor_drawings:
            shutil.rmtree(self.directory / "entries", ignore_errors=True)
        if not self.keep_failed_visits:
            shutil.rmtree(self.directory / "diagnostics", ignore_errors=True)
        if not self.keep_recordings_enabled():
            shutil.rmtree(self.directory / "current", ignore_errors=True)
            return
        wanted = {
            "current": True,
            "entries": self.keep_visitor_drawings,
            "diagnostics": self.keep_failed_visits,
        }
        for name, keep in wanted.items():
            if keep:
                (self.directory / name).mkdir(parents=True, exist_ok=True)
        # A recording still in current/ belongs to a visit the process did not finish.
        for leftover in sorted((self.directory / "current").iterdir()):
            if leftover.is_file():
                self.keep_diagnostic(leftover, "the kiosk stopped during this visit")
        if self.keep_visitor_drawings:
            self._prune(self.directory / "entries", self.keep_last)

    def _stamp(self) -> str:
        with self._lock:
            self._counter += 1
            count = self._counter
        return time.strftime("%Y%m%d-%H%M%S", time.gmtime()) + f"-{os.getpid()}-{count:05d}"

    def new_recording(self) -> Path | None:
        """A path for the recording of a new visit (``None`` when nothing may be kept)."""
        if not self.keep_recordings_enabled():
            return None
        return self.directory / "current" / f"{self._stamp()}.jsonl"

    def keep_recordings_enabled(self) -> bool:
        """Whether a visit is recorded at all: for the gallery, or for diagnosis if it fails."""
        for_gallery = self.keeps_animations
        for_diagnosis = self.keep_failed_visits and self.keep_diagnostics > 0
        return for_gallery or for_diagnosis

    def discard(self, recording: Path | None) -> None:
        """Delete an unfinished visit's recording (the visitor walked away)."""
        if recording is not None:
            recording.unlink(missing_ok=True)

    def keep_diagnostic(self, recording: Path | None, error: str) -> Path | None:
        """Move ``recording`` to ``diagnostics/`` with ``error``; the kept folder."""
        if not self.keep_failed_visits or self.keep_diagnostics <= 0:
            self.discard(recording)
            return None
        folder = self.directory / "diagnostics" / self._stamp()
        folder.mkdir(parents=True, exist_ok=True)
        if recording is not None and recording.exists():
            shutil.move(str(recording), folder / SESSION_NAME)
        (folder / "error.txt").write_text(error + "\n", encoding="utf-8")
        self._prune(self.directory / "diagnostics", self.keep_diagnostics)
        return folder

    def save(self, animation: GalleryFrames, recording: Path | None) -> Path | None:
        """Write ``animation`` as a GIF beside ``recording`` into a new entry; the entry folder."""
        if not self.keeps_animations or not animation.frames:
            self.discard(recording)
            return None
        entries = self.directory / "entries"
        name = self._stamp()
        temporary = entries / f".{name}"
        temporary.mkdir(parents=True, exist_ok=True)
        from kiosk.app.gif import save_gif

        width, height = animation.size
        images = [Image.frombytes("RGB", (width, height), data) for data in animation.frames]
        save_gif(temporary / GIF_NAME, images, animation.fps)
        if recording is not None and recording.exists():
            shutil.move(str(recording), temporary / SESSION_NAME)
        final = entries / name
        temporary.rename(final)
        self._prune(entries, self.keep_last)
        with self._lock:
            self.version += 1
        return final

    def save_async(self, animation: GalleryFrames, recording: Path | None) -> None:
        """:meth:`save` on the worker thread, so the visit never waits for it."""
        if self._worker is None or not self._worker.is_alive():
            self._worker = threading.Thread(target=self._work, name="gallery", daemon=True)
            self._worker.start()
        self._jobs.put((animation, recording))

    def _work(self) -> None:
        while True:
            job = self._jobs.get()
            try:
                if job is None:
                    return
                self.save(*job)
            except Exception:
                log.exception("saving to the gallery failed")
            finally:
                self._jobs.task_done()

    def wait(self) -> None:
        """Until every :meth:`save_async` so far is written."""
        self._jobs.join()

    def close(self) -> None:
        if self._worker is not None and self._worker.is_alive():
            self._jobs.put(None)
            self._worker.join(timeout=10)

    def entries(self) -> list[Path]:
        """Kept entries, newest first."""
        folder = self.directory / "entries"
        if not self.keeps_animations or not folder.is_dir():
            return []
        found = [p for p in folder.iterdir() if p.is_dir() and not p.name.startswith(".")]
        return sorted(found, key=lambda p: p.name, reverse=True)

    def load(self, entry: Path, max_frames: int = 200) -> GalleryFrames | None:
        """The entry's GIF as RGB frames (``None`` when it cannot be read)."""
        try:
            with Image.open(entry / GIF_NAME) as image:
                duration = image.info.get("duration", 66) or 66
                frames = []
                for index in range(min(getattr(image, "n_frames", 1), max_frames)):
                    image.seek(index)
                    frames.append(image.convert("RGB").tobytes())
                return GalleryFrames(image.size, 1000 / duration, frames)
        except (OSError, ValueError, EOFError) as error:
            log.warning("gallery entry %s cannot be read: %s", entry.name, error)
            return None

    def _prune(self, folder: Path, keep: int) -> None:
        if not folder.is_dir():
            return
        items = sorted(
            (p for p in folder.iterdir() if not p.name.startswith(".")), key=lambda p: p.name
        )
        for old in items[: max(0, len(items) - keep)]:
            if old.is_dir():
                shutil.rmtree(old, ignore_errors=True)
            else:
                old.unlink(missing_ok=True)
