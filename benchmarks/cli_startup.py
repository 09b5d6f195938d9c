"""Command-line start-up: recognize, interpret and animate of one small file against a bare import.

Issue 13's target: each command within 1.2 times the wall time of
``python -c "import numpy, scipy.spatial, scipy.ndimage"`` (what the core
genuinely needs), and none imports ``scipy.signal``, pygame, Pillow or the
kiosk application. The runs are interleaved (baseline, then each command, over
and over) so a busy machine slows all of them alike; the figures are medians,
of wall time and of the CPU time (user + system) each process used, which a
machine busy with other work disturbs less.

Every run finds its modules compiled, as an installed package's are (pip
writes the bytecode at install): the runs use a private bytecode cache
(``PYTHONPYCACHEPREFIX``, filled by one warm-up run of each) even where
``PYTHONDONTWRITEBYTECODE`` is set, so no command is charged for compiling
``kiosk`` from source while numpy and scipy come compiled.

    .venv/bin/python benchmarks/cli_startup.py [--runs 9]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
CAT = str(REPO / "examples" / "cat.inkml")
WALK = str(REPO / "examples" / "walk.inkml")

BASELINE = ["-c", "import numpy, scipy.spatial, scipy.ndimage"]
COMMANDS = {
    "recognize": ["-m", "kiosk", "recognize", CAT, "--json"],
    "interpret": ["-m", "kiosk", "interpret", CAT, WALK, "--json"],
    "animate": ["-m", "kiosk", "animate", CAT, WALK, "--json"],
}
#: Modules no command of the three may import.
UNWANTED = ("scipy.signal", "pygame", "PIL", "kiosk.app")
TARGET = 1.2


#: The runs' own bytecode cache (see the module docstring).
BYTECODE = Path(tempfile.gettempdir()) / "motion-doodles-cli-startup-pycache"


def environment() -> dict[str, str]:
    env = {**os.environ, "PYTHONPATH": str(REPO), "SDL_VIDEODRIVER": "dummy"}
    env["PYTHONPYCACHEPREFIX"] = str(BYTECODE)
    for name in ("PYTHONPROFILEIMPORTTIME", "PYTHONDONTWRITEBYTECODE"):
        env.pop(name, None)
    return env


def timed_run(arguments: list[str]) -> tuple[float, float]:
    """Wall time and CPU time (user + system) of one run, in seconds."""
    start = time.perf_counter()
    process = subprocess.Popen(
        [sys.executable, *arguments], stdout=subprocess.DEVNULL, env=environment(), cwd=REPO
    )
    _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - start
    if process.returncode != 0:
        raise subprocess.CalledProcessError(process.returncode, arguments)
    return wall, usage.ru_utime + usage.ru_stime


def unwanted_imports(arguments: list[str]) -> list[str]:
    result = subprocess.run(
        [sys.executable, "-X", "importtime", *arguments],
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env=environment(),
        cwd=REPO,
    )
    names = {line.rsplit("|", 1)[-1].strip() for line in result.stderr.splitlines()}
    return sorted(n for n in names if any(n == u or n.startswith(u + ".") for u in UNWANTED))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=9, help="runs of each (default 9)")
    args = parser.parse_args()
    every = {"baseline": BASELINE, **COMMANDS}
    for arguments in every.values():  # fill the bytecode cache and the file cache
        timed_run(arguments)
    wall: dict[str, list[float]] = {name: [] for name in every}
    cpu: dict[str, list[float]] = {name: [] for name in every}
    for _ in range(args.runs):
        for name, arguments in every.items():
            seconds, used = timed_run(arguments)
            wall[name].append(seconds)
            cpu[name].append(used)
    base_wall = statistics.median(wall["baseline"])
    base_cpu = statistics.median(cpu["baseline"])
    print(f"python {sys.version.split()[0]}, {args.runs} interleaved runs, medians (min)")
    print(
        f"{'baseline import':<16} wall {base_wall * 1000:6.0f} ms"
        f" ({min(wall['baseline']) * 1000:.0f})"
        f"  cpu {base_cpu * 1000:6.0f} ms ({min(cpu['baseline']) * 1000:.0f})"
    )
    worst = 0.0
    for name, arguments in COMMANDS.items():
        ratio = statistics.median(wall[name]) / base_wall
        cpu_ratio = statistics.median(cpu[name]) / base_cpu
        worst = max(worst, ratio)
        extra = unwanted_imports(arguments)
        verdict = "ok" if ratio <= TARGET and not extra else "MISSED"
        print(
            f"{name:<16} wall {statistics.median(wall[name]) * 1000:6.0f} ms"
            f" ({min(wall[name]) * 1000:.0f})  cpu {statistics.median(cpu[name]) * 1000:6.0f} ms"
            f" ({min(cpu[name]) * 1000:.0f})  ratio wall {ratio:.2f} cpu {cpu_ratio:.2f}"
            f" (target <= {TARGET})  {verdict}" + (f"  imports {', '.join(extra)}" if extra else "")
        )
    print(f"worst wall ratio {worst:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
