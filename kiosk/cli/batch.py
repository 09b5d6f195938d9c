"""Many drawings in one command: which pairs to animate, run on all cores, progress shown.

``animate`` and ``render`` take ``CAT DOODLE [DOODLE ...]`` or visits:

* ``CAT DOODLE``: one animation, as always.
* ``CAT DOODLE DOODLE ...``: each doodle with the same cat; a folder among the
  doodles stands for every drawing in it (sorted by name).
* ``VISIT`` alone, a session recording or a folder of them (searched below,
  such as the gallery's ``entries/``): each recording's character phase is
  the cat and its motion phase the doodle.

:func:`run_jobs` runs one job in this process, several on a
``ProcessPoolExecutor`` with a worker per core, and reports each one's
result in input order. Errors come back as exit codes and one line each, so
one bad drawing does not stop the rest; the command exits with the worst
code. :class:`Progress` is a one-line counter on a terminal's stderr and
silent anywhere else.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, TextIO

from kiosk.errors import NotInterpretable, UnusableInput

__all__ = ["Job", "Progress", "jobs_for", "run_jobs"]

#: A job's outcome: exit code and what to print (stdout on success, else one stderr line).
Outcome = tuple[int, str]


@dataclass(frozen=True)
class Job:
    """One animation to make: the cat, the doodle (and phases for a session), a name."""

    cat: str
    doodle: str
    name: str
    cat_phase: str | None = None
    doodle_phase: str | None = None
    #: More ``(name, value)`` arguments for this job alone (where its output goes ...).
    extra: tuple[tuple[str, Any], ...] = ()

    def arguments(self, args: argparse.Namespace) -> argparse.Namespace:
        """``args`` for this job alone (what ``load`` reads)."""
        copy = argparse.Namespace(**vars(args))
        copy.cat, copy.doodle = self.cat, self.doodle
        copy.cat_phase, copy.doodle_phase = self.cat_phase, self.doodle_phase
        for name, value in self.extra:
            setattr(copy, name, value)
        return copy


def _drawings(folder: Path) -> list[Path]:
    from kiosk.files.drawing import DRAWING_SUFFIXES

    found = [p for p in folder.iterdir() if p.is_file() and p.suffix.lower() in DRAWING_SUFFIXES]
    return sorted(found)


def _visit_name(path: Path) -> str:
    # The gallery keeps entries/<stamp>/session.jsonl: the folder says which visit.
    return path.parent.name if path.stem == "session" and path.parent.name else path.stem


def jobs_for(cat: str, doodles: Sequence[str]) -> list[Job]:
    """The jobs the command line names (see the module docstring); ``UnusableInput`` if none."""
    if not doodles:
        base = Path(cat)
        if base.is_dir():
            visits = sorted(p for p in base.rglob("*.jsonl") if not p.name.startswith("."))
            if not visits:
                raise UnusableInput(f"{cat}: no session recordings (.jsonl) in this folder")
        elif base.suffix.lower() == ".jsonl":
            visits = [base]
        else:
            raise UnusableInput(f"{cat}: give a DOODLE too (only a session recording holds both)")
        return [Job(str(p), str(p), _visit_name(p), "character", "motion") for p in visits]
    jobs = []
    for doodle in doodles:
        path = Path(doodle)
        if path.is_dir():
            found = _drawings(path)
            if not found:
                raise UnusableInput(f"{doodle}: no drawings in this folder")
            jobs += [Job(cat, str(p), p.stem) for p in found]
        else:
            jobs.append(Job(cat, doodle, path.stem))
    return _unique(jobs)


def _unique(jobs: list[Job]) -> list[Job]:
    """Names made distinct (``walk``, ``walk-2``), for output files."""
    seen: dict[str, int] = {}
    named = []
    for job in jobs:
        count = seen.get(job.name, 0) + 1
        seen[job.name] = count
        if count > 1:
            job = replace(job, name=f"{job.name}-{count}")
        named.append(job)
    return named


def guarded(work: Callable[[argparse.Namespace], str], args: argparse.Namespace) -> Outcome:
    """``work(args)`` with the contract's exit codes, as a picklable ``(code, text)``."""
    try:
        return 0, work(args)
    except NotInterpretable as error:
        return 3, error.message
    except UnusableInput as error:
        return 2, error.message
    except Exception as error:  # one drawing's internal error must not stop the batch
        return 1, f"internal error: {type(error).__name__}: {error}"


class Progress:
    """``label: done/total`` redrawn in place on a terminal (``stream``); silent elsewhere."""

    def __init__(self, label: str, stream: TextIO | None = None, interval: float = 0.1) -> None:
        self.stream = sys.stderr if stream is None else stream
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.label = label
        self.interval = interval
        self._shown = 0.0
        self._dirty = False

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if done < total and now - self._shown < self.interval:
            return
        self._shown = now
        self._dirty = True
        width = 24
        filled = round(width * done / max(total, 1))
        bar = "#" * filled + "." * (width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {done}/{total}")
        self.stream.flush()

    def clear(self) -> None:
        """Wipe the line, so other output can be printed there; redrawn by the next call."""
        if self.enabled and self._dirty:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self._dirty = False
            self._shown = 0.0

    def close(self) -> None:
        """End the line (only if something was shown)."""
        if self.enabled and self._dirty:
            self.stream.write("\n")
            self.stream.flush()
            self._dirty = False


def run_jobs(
    work: Callable[[argparse.Namespace], str],
    args: argparse.Namespace,
    jobs: Sequence[Job],
    command: str,
    label: str = "drawings",
) -> int:
    """Run ``work`` for each job and print what each returns; the worst exit code.

    One job runs here and its errors propagate (the command's usual exit
    codes and messages). Several run on a worker per core; a failure is one
    line on stderr naming the doodle, and the rest go on.
    """
    if len(jobs) == 1:
        print(work(jobs[0].arguments(args)))
        return 0
    # Imported here: one drawing needs no multiprocessing (about 15 ms of start-up).
    from concurrent.futures import ProcessPoolExecutor

    progress = Progress(label)
    worst = 0
    workers = max(1, min(len(jobs), os.cpu_count() or 1))
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(guarded, work, job.arguments(args)) for job in jobs]
        progress(0, len(jobs))
        for done, (job, future) in enumerate(zip(jobs, futures, strict=True), start=1):
            code, text = future.result()
            progress.clear()
            if code:
                print(f"motion-doodles {command}: {job.doodle}: {text}", file=sys.stderr)
            else:
                print(text, flush=True)
            progress(done, len(jobs))
            worst = max(worst, code)
    progress.close()
    return worst
