"""The project stands alone: its own documentation says what the code relies on.

``docs/contract.md`` names every joint, part, bone and motion the code uses,
and nothing in the code, README or examples points outside the repository.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from kiosk.doodle.model import MOTION_TYPES
from kiosk.sketch.model import BONES, JOINT_NAMES, PART_NAMES

REPO = Path(__file__).resolve().parents[1]
CONTRACT = (REPO / "docs" / "contract.md").read_text(encoding="utf-8")


def test_the_contract_names_every_joint_part_and_motion() -> None:
    words = set(re.findall(r"[a-z_0-9]+", CONTRACT))
    assert set(JOINT_NAMES) <= words
    assert set(PART_NAMES) <= words
    assert set(MOTION_TYPES) <= words
    listed = CONTRACT.split("The bones, each a")[1].split("## ")[0]
    for parent, child in BONES:
        side = parent.startswith("fore_far") or parent.startswith("rear_far")
        if side or child.startswith(("fore_far", "rear_far")):
            continue  # "the same four for ... far"
        assert f"{parent}-{child}" in listed, (parent, child)


def tracked(*paths: str) -> list[Path]:
    out = subprocess.run(
        ["git", "ls-files", *paths], capture_output=True, text=True, cwd=REPO, check=False
    )
    if out.returncode != 0:  # not a git checkout: every file under the paths
        return [p for path in paths for p in (REPO / path).rglob("*") if p.is_file()]
    return [REPO / line for line in out.stdout.splitlines()]


#: Paths outside the repository, spelt in parts so that this file does not name them itself.
OUTSIDE = ("shared" + "/spec", "shared" + "/data", ".." + "/shared")


@pytest.mark.parametrize(
    "where", ["kiosk", "drivers", "tests", "benchmarks", "README.md", "examples", "docs"]
)
def test_nothing_cites_the_outside_spec(where: str) -> None:
    for path in tracked(where):
        if path.suffix in (".py", ".md", ".toml", ".inkml", ".txt"):
            text = path.read_text(encoding="utf-8", errors="replace")
            for outside in OUTSIDE:
                assert outside not in text, f"{path} names {outside}"


def test_the_readmes_examples_use_files_in_the_repository() -> None:
    for readme in (REPO / "README.md", REPO / "examples" / "README.md"):
        text = readme.read_text(encoding="utf-8")
        for name in set(re.findall(r"examples/[\w.-]+\.\w+", text)):
            assert (REPO / name).is_file(), f"{readme.name}: {name}"
        for line in text.splitlines():
            if line.startswith("    motion-doodles "):
                assert "shared" not in line, line
