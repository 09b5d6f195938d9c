"""Where the project's data files (``config/``: tablet profiles, on-screen texts) are found.

In a source checkout or an editable install they sit in ``config/`` beside the
packages; an installed wheel carries them in ``<prefix>/share/motion-doodles/config``
(``[tool.setuptools.data-files]`` in ``pyproject.toml``);
``MOTION_DOODLES_CONFIG_DIR`` overrides both.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

__all__ = ["config_directory"]


def config_directory() -> Path:
    """The ``config`` folder: the override, the checkout's, or the installed copy."""
    override = os.environ.get("MOTION_DOODLES_CONFIG_DIR")
    if override:
        return Path(override)
    checkout = Path(__file__).resolve().parents[1] / "config"
    if checkout.is_dir():
        return checkout
    return Path(sys.prefix) / "share" / "motion-doodles" / "config"
