"""The gallery: finished animations (a rendered animation and the session recording) kept here.

Layout of the data directory (``gallery.directory``, else ``$STATE_DIRECTORY``
under systemd, else ``$XDG_DATA_HOME/motion-doodles``)::

    current/            the recording of the visit in progress
    entries/<stamp>/    animation.webp (or .gif .apng .mp4), session.jsonl: the last ``keep_last``
    diagnostics/<stamp>/ session.jsonl, error.txt: visits that failed

Privacy: nothing here ever leaves the machine (the service runs with
``PrivateNetwork=yes``). With ``keep_visitor_drawings = false`` no drawing is
kept: no gallery entry, and no recording of a failed visit under
``diagnostics/`` unless ``keep_failed_visits = true`` asks for those (its
default, ``"auto"``, follows ``keep_visitor_drawings``); whatever an earlier
run kept that is no longer allowed is deleted at start. A visit
abandoned before its animation played is deleted, not kept.

What is kept is rendered from the skeleton at full quality, not captured off
the screen: a :class:`GalleryAnimation` (the recognised character, its
segments, the playback speed) is animated again at the gallery's frame rate
and drawn off-screen at ``width`` (16:9) with the kiosk's pen
(:mod:`kiosk.app.footage`), then encoded in ``gallery.format``
(:mod:`kiosk.export`). That takes seconds, so :meth:`Gallery.save_async`
does it on a worker thread, and, for the kiosk (``processes=True``, as
:meth:`Gallery.from_settings` makes it), the drawing itself in a worker
process at low priority, so the visit's loop never shares its interpreter
lock with it. An entry folder appears complete or not at all (written under
a dot name, then renamed).
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import os
import queue
import shutil
import threading
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from PIL import Image

from kiosk.config import GallerySettings
from kiosk.doodle.model import Segment
from kiosk.sketch.model import Character

__all__ = ["Gallery", "GalleryAnimation", "GalleryFrames", "data_directory", "render_animation"]

log = logging.getLogger(__name__)

ANIMATION_STEM = "animation"
#: The suffix each gallery format is kept under.
SUFFIXES = {"webp": ".webp", "gif": ".gif", "apng": ".apng", "mp4": ".mp4"}
SESSION_NAME = "session.jsonl"
#: Longest animation kept, seconds (a very long doodle keeps its first part).
MAX_SECONDS = 30.0
#: Widest frame :meth:`Gallery.load` gives the attract screen (memory stays bounded).
PREVIEW_WIDTH = 480


@dataclass(frozen=True)
class GalleryFrames:
    """An animation as RGB frames: ``frames`` are ``width * height * 3`` bytes each."""

    size: tuple[int, int]
    fps: float
    frames: Sequence[bytes]


@dataclass(frozen=True)
class GalleryAnimation:
    """A finished animation to keep: what it is made from, not how the screen showed it."""

    character: Character
    segments: Sequence[Segment]
    speed: float = 1.0
    #: How the animal moved on the play screen (``None``: the default body plan).
    body: Any = None


def frame_size(width: int) -> tuple[int, int]:
    """The gallery's 16:9 frame for ``width``, both sides even (H.264 needs that)."""
    width -= width % 2
    height = round(width * 9 / 16)
    return width, height - height % 2


def render_animation(
    path: Path, animation: GalleryAnimation, fmt: str, width: int, fps: float
) -> int:
    """Animate ``animation`` at ``fps``, draw it at ``width`` and write it to ``path``; frames.

    A module function so that it can run in a worker process.
    """
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from kiosk.animation import animate
    from kiosk.app.footage import footage
    from kiosk.export import FrameSource, write_animation

    played = animate(
        animation.character, list(animation.segments), fps, animation.speed, body=animation.body
    )
    source = footage(animation.character, played, frame_size(width))
    count = min(source.count, max(1, int(MAX_SECONDS * fps)))
    return write_animation(path, FrameSource(count, source.size, fps, source.frame), fmt)


def _lower_priority() -> None:
    """A worker process's start: below the kiosk's loop in the scheduler."""
    with contextlib.suppress(OSError):
        os.nice(10)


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
    """The data directory: recordings in progress, kept animations, diagnostics.

    Animations are kept as ``fmt`` (``webp``, ``gif``, ``apng`` or ``mp4``),
    ``width`` pixels wide (16:9) at ``fps``; with ``processes`` they are drawn
    in a worker process (see the module docstring).
    """

    def __init__(
        self,
        directory: Path,
        keep_last: int = 20,
        keep_diagnostics: int = 20,
        keep_visitor_drawings: bool = True,
        enabled: bool = True,
        keep_failed_visits: bool | None = None,
        fmt: str = "webp",
        width: int = 960,
        fps: float = 25.0,
        processes: bool = False,
    ) -> None:
        if fmt not in SUFFIXES:
            raise ValueError(f"unknown gallery format {fmt!r}")
        self.directory = directory
        self.keep_last = keep_last
        self.keep_diagnostics = keep_diagnostics
        self.keep_visitor_drawings = keep_visitor_drawings
        #: Recordings of failed visits go to diagnostics/ (None: as keep_visitor_drawings).
        self.keep_failed_visits = (
            keep_visitor_drawings if keep_failed_visits is None else keep_failed_visits
        )
        self.enabled = enabled
        self.format = fmt
        self.width = width
        self.fps = fps
        self.processes = processes
        self._pool: Executor | None = None
        self._counter = 0
        self._lock = threading.Lock()
        self._jobs: queue.Queue[tuple[GalleryAnimation, Path | None] | None] = queue.Queue()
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
            fmt=settings.format,
            width=settings.gif_width,
            fps=settings.gif_fps,
            processes=True,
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

    def save(self, animation: GalleryAnimation, recording: Path | None) -> Path | None:
        """Render ``animation`` beside ``recording`` into a new entry; the entry folder."""
        if not self.keeps_animations or not animation.segments:
            self.discard(recording)
            return None
        entries = self.directory / "entries"
        name = self._stamp()
        temporary = entries / f".{name}"
        temporary.mkdir(parents=True, exist_ok=True)
        target = temporary / f"{ANIMATION_STEM}{SUFFIXES[self.format]}"
        try:
            self._render(target, animation)
        except BaseException:
            shutil.rmtree(temporary, ignore_errors=True)
            self.discard(recording)
            raise
        if recording is not None and recording.exists():
            shutil.move(str(recording), temporary / SESSION_NAME)
        final = entries / name
        temporary.rename(final)
        self._prune(entries, self.keep_last)
        with self._lock:
            self.version += 1
        return final

    def _render(self, target: Path, animation: GalleryAnimation) -> None:
        if not self.processes:
            render_animation(target, animation, self.format, self.width, self.fps)
            return
        if self._pool is None:
            # spawn: the worker starts clean, not as a copy of a process with a display open.
            self._pool = ProcessPoolExecutor(
                max_workers=1,
                mp_context=multiprocessing.get_context("spawn"),
                initializer=_lower_priority,
            )
        future = self._pool.submit(
            render_animation, target, animation, self.format, self.width, self.fps
        )
        try:
            future.result()
        except Exception:
            # A broken pool is started anew for the next animation.
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None
            raise

    def save_async(self, animation: GalleryAnimation, recording: Path | None) -> None:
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
            self._worker.join(timeout=30)
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def entries(self) -> list[Path]:
        """Kept entries, newest first."""
        folder = self.directory / "entries"
        if not self.keeps_animations or not folder.is_dir():
            return []
        found = [p for p in folder.iterdir() if p.is_dir() and not p.name.startswith(".")]
        return sorted(found, key=lambda p: p.name, reverse=True)

    @staticmethod
    def animation_file(entry: Path) -> Path | None:
        """The entry's animation file, whichever format it was kept in."""
        for suffix in SUFFIXES.values():
            path = entry / f"{ANIMATION_STEM}{suffix}"
            if path.is_file():
                return path
        return None

    def load(self, entry: Path, max_frames: int = 200) -> GalleryFrames | None:
        """The entry's animation, at most ``PREVIEW_WIDTH`` wide; ``None``: unreadable."""
        path = self.animation_file(entry)
        try:
            if path is None:
                raise OSError("no animation file")
            if path.suffix == ".mp4":
                return _load_video(path, max_frames)
            with Image.open(path) as image:
                frames: list[bytes] = []
                total = 0.0
                size = _preview_size(image.size)
                for index in range(min(getattr(image, "n_frames", 1), max_frames)):
                    image.seek(index)
                    image.load()
                    total += float(image.info.get("duration", 40) or 40)
                    frame = image.convert("RGB")
                    frames.append(frame.resize(size, Image.Resampling.BILINEAR).tobytes())
                return GalleryFrames(size, 1000.0 * len(frames) / max(total, 1.0), frames)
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


def _preview_size(size: tuple[int, int]) -> tuple[int, int]:
    width, height = size
    if width <= PREVIEW_WIDTH:
        return size
    return PREVIEW_WIDTH, max(1, round(height * PREVIEW_WIDTH / width))


def _load_video(path: Path, max_frames: int) -> GalleryFrames:
    """An MP4 entry's frames, read with PyAV."""
    import av

    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        rate = float(stream.average_rate or 25)
        size = _preview_size((stream.width, stream.height))
        frames = []
        for frame in container.decode(stream):
            frames.append(frame.to_image().resize(size, Image.Resampling.BILINEAR).tobytes())
            if len(frames) >= max_frames:
                break
    return GalleryFrames(size, rate, frames)
