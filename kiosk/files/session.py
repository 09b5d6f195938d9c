"""The session recording: every pen sample of a visit as JSON Lines, written while drawing.

A session file lets a visit be replayed through the same loop, converted to
InkML, or read as a drawing. It is written append-only and flushed and synced
(``os.fsync``) at every pen-up, every phase change and every second of a long
stroke, so a crash or a power cut loses at most the samples since then; the
reader accepts a file whose last line was cut off. Readers take regular files
of at most :data:`drivers.limits.MAX_FILE_BYTES` only.

Format (UTF-8, one JSON object per line, ``\\n`` line ends)::

    {"format": "motion-doodles-session", "version": 1,
     "device": {"name": "Wacom Intuos S", ...},      free-form, from the driver
     "surface": {"width": 1920, "height": 1080},     drawing-surface pixels
     "created": "2026-12-14T23:00:00Z",              wall clock, for people only
     ...}                                            optional: "units", "ranges", "segmenter"
    {"phase": "character", "t": 12.5}
    {"s": [12.51, 803.25, 411.5, 0.4172, 1, 1]}
    {"s": [12.515, 803.5, 412.0, 0.4201, 1, 1, 12.0, -3.5, 0, 0]}
    {"phase": "motion", "t": 40.0}

- The header is always the first line. ``version`` is 1; a reader rejects a
  newer version or a line that is not this header.
- ``{"s": [...]}`` is one :class:`~drivers.sample.PenSample`:
  ``[time, x, y, pressure, tip_down, in_range]`` and optionally
  ``tilt_x, tilt_y, buttons, eraser`` after them (tilt ``null`` when not
  reported; written only when any is not the default). ``time`` is the
  sample's own clock in seconds (6 decimals), x and y surface pixels (2
  decimals), pressure 0..1 (4 decimals), flags 0/1. Non-finite samples are
  not written.
- ``{"phase": NAME, "t": TIME}`` marks the start of a phase of the visit
  (``character``, ``motion``, ``play``, ``idle``...) at sample time ``t``.
- Other objects (or other keys) may appear in later writers; readers skip
  what they do not know.
- ``"units": "device"`` with ``"ranges"`` in the header marks a file holding
  raw device units (a converted device recording); ``"segmenter"`` gives
  the :class:`~kiosk.strokes.StrokeSegmenter` thresholds to read strokes
  with (a converted InkML file is already segmented: all zero).

This module must not import pygame; it knows nothing of the loop.
"""

from __future__ import annotations

import contextlib
import datetime
import json
import math
import os
import threading
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from drivers.limits import FileRefused, read_regular_bytes
from drivers.sample import PenSample
from kiosk.errors import UnusableInput
from kiosk.strokes import Stroke, StrokeSegmenter

__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "PRESEGMENTED",
    "Session",
    "SessionWriter",
    "read_session",
    "sample_line",
    "samples_from_strokes",
    "write_session",
]

FORMAT_NAME = "motion-doodles-session"
FORMAT_VERSION = 1
#: The largest surface side a session may declare, in pixels (a 16K screen is 15,360).
MAX_SURFACE = 32768


def sample_line(sample: PenSample) -> str | None:
    """The line (with its ``\\n``) recording ``sample``, or None for a non-finite one."""
    if not (math.isfinite(sample.time) and math.isfinite(sample.x) and math.isfinite(sample.y)):
        return None
    pressure = sample.pressure if math.isfinite(sample.pressure) else 0.0
    text = (
        f'{{"s":[{sample.time:.6f},{sample.x:.2f},{sample.y:.2f},{pressure:.4f},'
        f"{int(sample.tip_down)},{int(sample.in_range)}"
    )
    if sample.tilt_x is not None or sample.tilt_y is not None or sample.buttons or sample.eraser:
        text += (
            f",{_tilt(sample.tilt_x)},{_tilt(sample.tilt_y)},{int(sample.buttons)},"
            f"{int(sample.eraser)}"
        )
    return text + "]}\n"


def _tilt(value: float | None) -> str:
    return "null" if value is None or not math.isfinite(value) else f"{value:.2f}"


def _header(device: dict[str, Any], surface: tuple[int, int], extra: dict[str, Any] | None) -> str:
    header: dict[str, Any] = {
        "format": FORMAT_NAME,
        "version": FORMAT_VERSION,
        "device": device,
        "surface": {"width": int(surface[0]), "height": int(surface[1])},
        "created": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }
    header.update(extra or {})
    return json.dumps(header, ensure_ascii=False, allow_nan=False) + "\n"


class SessionWriter:
    """Appends a visit's samples and phase marks to a session file as they happen.

    ``device`` describes the pen device (a dict, or just its name).
    Every line is written when its sample arrives; the file is flushed and
    synced to the disk (``os.fsync``; ``fsync=False`` only flushes) at every
    pen-up (a sample with the tip up after one with it down), at every phase
    change, on :meth:`close`, and during a long stroke every
    ``flush_interval`` seconds of sample time, so a power cut loses at most
    the stroke in progress. The flush happens at once; the sync on a thread of
    the writer's own right after it (:meth:`sync` waits for one), so a slow
    disk never holds the caller. Use as a context manager or call :meth:`close`.
    """

    def __init__(
        self,
        path: str | Path,
        device: dict[str, Any] | str,
        surface: tuple[int, int],
        *,
        fsync: bool = True,
        header: dict[str, Any] | None = None,
        flush_interval: float = 1.0,
    ) -> None:
        self.path = Path(path)
        self.fsync = fsync
        self.flush_interval = flush_interval
        self._flushed_at: float | None = None
        try:
            self._file: IO[str] | None = open(  # noqa: SIM115 - closed in close()
                self.path, "w", encoding="utf-8", newline="\n"
            )
        except OSError as error:
            raise UnusableInput(
                f"{self.path}: cannot write the session ({error.strerror or error})"
            ) from None
        self._tip_down = False
        self._last_time: float | None = None
        #: The sync runs on a thread of its own: a slow disk (an SD card: tens of ms)
        #: never holds the loop's tick, and the pen-up's lines are on the disk moments later.
        self._sync_wanted = threading.Event()
        self._syncing = threading.Lock()
        self._sync_thread: threading.Thread | None = None
        if fsync:
            self._sync_thread = threading.Thread(
                target=self._sync_loop, name="session fsync", daemon=True
            )
            self._sync_thread.start()
        described = {"name": device} if isinstance(device, str) else device
        self._file.write(_header(described, surface, header))
        self._flush()

    def _flush(self) -> None:
        if self._file is None:
            return
        self._file.flush()
        if self.fsync:
            self._sync_wanted.set()

    def _sync_loop(self) -> None:
        while True:
            self._sync_wanted.wait()
            with self._syncing:
                if self._file is None:
                    return
                self._sync_wanted.clear()
                # A full or vanished disk: the lines stay flushed, the visit goes on.
                with contextlib.suppress(OSError, ValueError):
                    os.fsync(self._file.fileno())

    def sync(self) -> None:
        """Wait until everything flushed so far is on the disk (``os.fsync`` now)."""
        with self._syncing:
            if self._file is not None:
                self._file.flush()
                os.fsync(self._file.fileno())

    def sample(self, sample: PenSample) -> None:
        """Record one sample; flushes when it is a pen-up."""
        if self._file is None:
            raise ValueError("the session is closed")
        line = sample_line(sample)
        if line is None:
            return
        self._file.write(line)
        self._last_time = sample.time
        lifted = self._tip_down and not sample.tip_down
        self._tip_down = sample.tip_down
        if self._flushed_at is None:
            self._flushed_at = sample.time
        if lifted or sample.time - self._flushed_at >= self.flush_interval:
            self._flush()
            self._flushed_at = sample.time

    def phase(self, name: str, t: float | None = None) -> None:
        """Mark the start of phase ``name`` at sample time ``t``; flushes.

        Without ``t``: the time of the last sample written (0 before any).
        """
        if self._file is None:
            raise ValueError("the session is closed")
        if t is None:
            t = self._last_time if self._last_time is not None else 0.0
        self._file.write(json.dumps({"phase": name, "t": round(float(t), 6)}) + "\n")
        self._flush()

    def close(self) -> None:
        if self._file is None:
            return
        self._file.flush()
        with self._syncing:
            if self.fsync:
                with contextlib.suppress(OSError):
                    os.fsync(self._file.fileno())
            self._file.close()
            self._file = None
        self._sync_wanted.set()  # the sync thread sees the file closed and ends
        if self._sync_thread is not None:
            self._sync_thread.join(timeout=1.0)

    def __enter__(self) -> SessionWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(frozen=True)
class Session:
    """A session file read back: its header, samples in order and phase marks.

    ``truncated`` is True when the last line was cut off (and skipped).
    """

    header: dict[str, Any]
    samples: list[PenSample]
    phases: list[tuple[float, str]] = field(default_factory=list)
    truncated: bool = False
    name: str = ""

    @property
    def device(self) -> dict[str, Any]:
        device = self.header.get("device", {})
        return device if isinstance(device, dict) else {}

    @property
    def surface(self) -> tuple[int, int]:
        surface = self.header.get("surface")
        try:
            if isinstance(surface, dict):
                width, height = int(surface["width"]), int(surface["height"])
                if 0 < width <= MAX_SURFACE and 0 < height <= MAX_SURFACE:
                    return width, height
        except (KeyError, TypeError, ValueError, OverflowError):
            pass
        raise UnusableInput(f"{self.name}: the session header has no valid surface")

    def samples_in(self, phase: str | None = None) -> list[PenSample]:
        """The samples of every span marked ``phase`` (all samples for None)."""
        if phase is None:
            return list(self.samples)
        spans = []
        for index, (start, name) in enumerate(self.phases):
            if name == phase:
                end = self.phases[index + 1][0] if index + 1 < len(self.phases) else math.inf
                spans.append((start, end))
        if not spans:
            known = ", ".join(sorted({name for _, name in self.phases})) or "none"
            raise UnusableInput(f"{self.name}: no {phase!r} phase in the session (has: {known})")
        return [s for s in self.samples if any(a <= s.time < b for a, b in spans)]

    def segmenter(self) -> StrokeSegmenter:
        """A segmenter with the thresholds the header asks for (the defaults otherwise)."""
        settings = self.header.get("segmenter")
        if isinstance(settings, dict):
            try:
                return StrokeSegmenter(
                    float(settings.get("press_threshold", 0.02)),
                    float(settings.get("release_threshold", 0.01)),
                    float(settings.get("min_up_time", 0.03)),
                    pressure_sensing=settings.get("pressure_sensing"),
                )
            except (TypeError, ValueError):
                raise UnusableInput(f"{self.name}: bad segmenter settings in the header") from None
        return StrokeSegmenter()

    def strokes(self, phase: str | None = None) -> list[Stroke]:
        """The strokes drawn in ``phase`` (in the whole session for None)."""
        segmenter = self.segmenter()
        strokes = [s for s in map(segmenter.feed, self.samples_in(phase)) if s is not None]
        last = segmenter.flush()
        if last is not None:
            strokes.append(last)
        return strokes


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number")


def _sample(values: object) -> PenSample:
    if not isinstance(values, list) or not 6 <= len(values) <= 10:
        raise ValueError("a sample needs 6 to 10 values")
    time, x, y, pressure = (float(v) for v in values[:4])
    if not all(math.isfinite(v) for v in (time, x, y, pressure)):
        raise ValueError("non-finite sample")
    tilt_x = values[6] if len(values) > 6 else None
    tilt_y = values[7] if len(values) > 7 else None
    return PenSample(
        time=time,
        x=x,
        y=y,
        pressure=pressure,
        tip_down=bool(values[4]),
        in_range=bool(values[5]),
        tilt_x=None if tilt_x is None else float(tilt_x),
        tilt_y=None if tilt_y is None else float(tilt_y),
        buttons=int(values[8]) if len(values) > 8 else 0,
        eraser=bool(values[9]) if len(values) > 9 else False,
    )


def read_session(path: str | Path) -> Session:
    """Read a session file; a cut-off last line is skipped, any other fault is ``UnusableInput``."""
    path = Path(path)
    try:
        data = read_regular_bytes(path)
    except FileRefused as error:
        raise UnusableInput(str(error)) from None
    except FileNotFoundError:
        raise UnusableInput(f"{path}: no such file") from None
    except IsADirectoryError:
        raise UnusableInput(f"{path}: is a folder, not a session file") from None
    except OSError as error:
        raise UnusableInput(f"{path}: cannot read it ({error.strerror or error})") from None
    lines = data.split(b"\n")
    # A file that ends with "\n" splits into a last empty piece; one that does
    # not ends in a line a crash may have cut off.
    complete_end = data.endswith(b"\n")
    if complete_end:
        lines.pop()
    if not lines or not lines[0].strip():
        raise UnusableInput(f"{path}: empty, not a session recording")
    try:
        header = json.loads(lines[0], parse_constant=_reject_constant)
    except (ValueError, UnicodeDecodeError, RecursionError):
        header = None
    if not isinstance(header, dict) or header.get("format") != FORMAT_NAME:
        raise UnusableInput(f"{path}: not a motion-doodles session (no header on line 1)")
    version = header.get("version")
    if not isinstance(version, int) or version < 1:
        raise UnusableInput(f"{path}: session header has no valid version")
    if version > FORMAT_VERSION:
        raise UnusableInput(
            f"{path}: session format version {version} is newer than this reader "
            f"(version {FORMAT_VERSION})"
        )
    samples: list[PenSample] = []
    phases: list[tuple[float, str]] = []
    truncated = False
    numbered = [(n, raw) for n, raw in enumerate(lines[1:], start=2) if raw.strip()]
    items: list[object] | None = None
    try:
        # Whole-file parse first (one call, several times faster); on any fault
        # fall back to line by line to find the line and to allow a cut-off last line.
        items = json.loads(
            b"[" + b",".join(raw for _, raw in numbered) + b"]", parse_constant=_reject_constant
        )
    except (ValueError, UnicodeDecodeError, RecursionError):
        items = None
    last = len(lines)
    for index, (number, raw) in enumerate(numbered):
        try:
            item = (
                items[index]
                if items is not None
                else json.loads(raw, parse_constant=_reject_constant)
            )
            if not isinstance(item, dict):
                raise ValueError("not an object")
            if "s" in item:
                samples.append(_sample(item["s"]))
            elif "phase" in item:
                t = float(item["t"])
                if not math.isfinite(t):
                    raise ValueError("non-finite time")
                phases.append((t, str(item["phase"])))
        except RecursionError:
            raise UnusableInput(f"{path}: line {number}: nested too deeply") from None
        except (ValueError, TypeError, KeyError, UnicodeDecodeError, OverflowError) as error:
            if items is None and number == last and not complete_end:
                truncated = True  # cut off by a crash: everything before it stands
                break
            raise UnusableInput(f"{path}: line {number}: {error}") from None
    return Session(header, samples, phases, truncated, str(path))


def write_session(
    destination: str | Path | IO[str],
    samples: Iterable[PenSample],
    device: dict[str, Any],
    surface: tuple[int, int],
    *,
    phases: Sequence[tuple[float, str]] = (),
    header: dict[str, Any] | None = None,
) -> None:
    """Write a whole session at once (for ``convert``); phases go before their first sample."""
    own = isinstance(destination, (str, Path))
    try:
        out: IO[str] = (
            open(destination, "w", encoding="utf-8", newline="\n")  # noqa: SIM115
            if isinstance(destination, (str, Path))
            else destination
        )
    except OSError as error:
        raise UnusableInput(f"{destination}: cannot write it ({error.strerror or error})") from None
    try:
        out.write(_header(device, surface, header))
        pending = sorted(phases)
        for sample in samples:
            while pending and pending[0][0] <= sample.time:
                t, name = pending.pop(0)
                out.write(json.dumps({"phase": name, "t": round(t, 6)}) + "\n")
            line = sample_line(sample)
            if line is not None:
                out.write(line)
        for t, name in pending:
            out.write(json.dumps({"phase": name, "t": round(t, 6)}) + "\n")
        out.flush()
    finally:
        if own:
            out.close()


def samples_from_strokes(strokes: Sequence[Stroke], source: str = "") -> list[PenSample]:
    """Pen samples that draw exactly ``strokes``: each point tip-down, one tip-up after each."""
    samples: list[PenSample] = []
    for stroke in strokes:
        for (x, y), t, p in zip(stroke.points, stroke.times, stroke.pressure, strict=True):
            samples.append(
                PenSample(float(t), float(x), float(y), float(p), True, True, source=source)
            )
        x, y = stroke.points[-1]
        samples.append(
            PenSample(float(stroke.times[-1]), float(x), float(y), 0.0, False, True, source=source)
        )
    return samples


#: Header settings for a session whose samples are already segmented strokes.
PRESEGMENTED = {
    "press_threshold": 0.0,
    "release_threshold": 0.0,
    "min_up_time": 0.0,
    "pressure_sensing": True,
}
