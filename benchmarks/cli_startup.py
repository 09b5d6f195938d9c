"""Command-line start-up: recognize, interpret and animate of one small file against a bare import.

Issue 13's target: each command within 1.2 times the wall time of
``python -c "import numpy, scipy.spatial, scipy.ndimage"`` (what the core
genuinely needs), and none imports ``scipy.signal``, pygame, Pillow or the
kiosk application. The runs are interleaved (baseline, then each command, over
and over) so a busy machine slows all of them alike; the figures are medians.

    .venv/bin/python benchmarks/cli_startup.py [--runs 9]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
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


def environment() -> dict[str, str]:
    env = {**os.environ, "PYTHONPATH": str(REPO), "SDL_VIDEODRIVER": "dummy"}
    env.pop("PYTHONPROFILEIMPORTTIME", None)
    return env


def wall_time(arguments: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, *arguments],
        check=True,
        stdout=subprocess.DEVNULL,
        env=environment(),
        cwd=REPO,
    )
    return time.perf_counter() - start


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
    wall_time(BASELINE)  # warm the file cache
    times: dict[str, list[float]] = {"baseline": [], **{name: [] for name in COMMANDS}}
    for _ in range(args.runs):
        times["baseline"].append(wall_time(BASELINE))
        for name, arguments in COMMANDS.items():
            times[name].append(wall_time(arguments))
    base = statistics.median(times["baseline"])
    print(f"python {sys.version.split()[0]}, {args.runs} interleaved runs, medians (min)")
    print(f"{'baseline import':<16} {base * 1000:7.0f} ms ({min(times['baseline']) * 1000:.0f})")
    worst = 0.0
    for name, arguments in COMMANDS.items():
        median = statistics.median(times[name])
        ratio = median / base
        worst = max(worst, ratio)
        extra = unwanted_imports(arguments)
        verdict = "ok" if ratio <= TARGET and not extra else "MISSED"
        print(
            f"{name:<16} {median * 1000:7.0f} ms ({min(times[name]) * 1000:.0f})"
            f"  ratio {ratio:.2f} (target <= {TARGET})  {verdict}"
            + (f"  imports {', '.join(extra)}" if extra else "")
        )
    print(f"worst ratio {worst:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
