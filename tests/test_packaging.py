"""An installed wheel carries every data file the code looks for (tablet profiles, texts, defaults).

The data live in ``config/``; ``kiosk/data`` and ``drivers/data`` are links to it, so each
package reads them through importlib.resources, and ``[tool.setuptools.package-data]``
must ship every file through one of the two.
"""

from __future__ import annotations

import fnmatch
import tomllib
from pathlib import Path

import kiosk
from drivers.datafiles import TABLET_DIRECTORY, package_data
from kiosk.app.texts import LOCALE_DIR

REPO = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))


def test_every_data_file_is_package_data() -> None:
    setuptools = PROJECT["tool"]["setuptools"]
    assert "data-files" not in setuptools  # deprecated; nothing is guessed under sys.prefix
    shipped = setuptools["package-data"]
    for package in ("kiosk", "drivers"):
        assert (REPO / package / "data").resolve() == REPO / "config"
    files = [p for p in (REPO / "config").rglob("*") if p.is_file()]
    assert len(files) > 20
    for path in files:
        relative = "data/" + path.relative_to(REPO / "config").as_posix()
        assert any(
            fnmatch.fnmatchcase(relative, pattern)
            for package in ("kiosk", "drivers")
            for pattern in shipped[package]
        ), f"config/{relative[5:]} is not in [tool.setuptools.package-data]"


def test_data_are_found_inside_the_packages() -> None:
    assert TABLET_DIRECTORY.resolve() == REPO / "config" / "tablets"
    assert any(TABLET_DIRECTORY.glob("*/*.toml"))
    assert LOCALE_DIR.resolve() == REPO / "config" / "locale"
    assert (LOCALE_DIR / "en.toml").is_file()
    assert package_data("kiosk", "default.toml").is_file()


def test_the_version_is_written_once() -> None:
    assert PROJECT["project"]["dynamic"] == ["version"]
    assert "version" not in PROJECT["project"]
    assert PROJECT["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "kiosk.__version__"}
    assert kiosk.__version__.count(".") == 2


def test_the_promised_license_is_there() -> None:
    assert PROJECT["project"]["license"] == "MIT"
    assert "MIT License" in (REPO / "LICENSE").read_text(encoding="utf-8")


def test_pytest_prints_its_closing_count() -> None:
    # A doubled -q (addopts plus the command line) hides the "N passed" line.
    addopts = PROJECT["tool"]["pytest"]["ini_options"]["addopts"].split()
    assert "-q" not in addopts and "-qq" not in addopts
