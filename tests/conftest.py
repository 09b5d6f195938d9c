"""Common test set-up: headless SDL, and where the real device recordings are."""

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


DEVICE_DATA = REPO / "tests" / "data"
"""The real device recordings kept in the repository (see ``tests/data/README.md``)."""


@pytest.fixture(scope="session")
def device_data() -> Path:
    """``tests/data``: ``hid/`` (hid-recorder captures) and ``evemu/`` (evdev recordings)."""
    return DEVICE_DATA
