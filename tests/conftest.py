"""Shared test set-up: headless SDL, and where the shared device recordings are."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

# On CI the property tests run the same examples every time (no database, no
# random seed), so a run that passed on main passes again on the same code.
settings.register_profile("ci", derandomize=True, database=None, deadline=None)
if os.environ.get("CI"):
    settings.load_profile("ci")

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

REPO = Path(__file__).resolve().parents[1]


def shared_data_dir() -> Path:
    """``../shared/data`` beside the checkout (CI lays a copy of shared/ there)."""
    for candidate in (
        Path(os.environ.get("MOTION_DOODLES_SHARED", "")) / "data",
        REPO.parent / "shared" / "data",
        REPO.parent.parent / "shared" / "data",
    ):
        if (candidate / "hid").is_dir():
            return candidate
    return REPO.parent / "shared" / "data"


@pytest.fixture(scope="session")
def shared_data() -> Path:
    path = shared_data_dir()
    if not path.is_dir():
        pytest.skip("shared/data is not beside this checkout")
    return path
