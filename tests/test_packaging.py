"""An installed wheel carries every data file the code looks for (tablet profiles, texts)."""

from __future__ import annotations

import tomllib
from pathlib import Path

from drivers.datafiles import config_directory

REPO = Path(__file__).resolve().parents[1]


def test_every_config_folder_is_shipped_as_data_files() -> None:
    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
    shipped = project["tool"]["setuptools"]["data-files"]
    patterns = {pattern for files in shipped.values() for pattern in files}
    folders = {p.parent for p in (REPO / "config").rglob("*.toml")}
    for folder in folders:
        pattern = f"{folder.relative_to(REPO).as_posix()}/*.toml"
        assert pattern in patterns or all(
            f"{p.relative_to(REPO).as_posix()}" in patterns for p in folder.glob("*.toml")
        ), f"{folder} is not in [tool.setuptools.data-files]"


def test_the_checkout_config_is_found(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.delenv("MOTION_DOODLES_CONFIG_DIR", raising=False)
    assert config_directory() == REPO / "config"
    monkeypatch.setenv("MOTION_DOODLES_CONFIG_DIR", "/somewhere/else")
    assert config_directory() == Path("/somewhere/else")
