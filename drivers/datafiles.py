"""Where the project's data files are found: inside the installed packages, via importlib.resources.

The data travel as package data, so a source checkout, an editable install and
an installed wheel all find them the same way:

- ``drivers/data/tablets/<vendor>/<model>.toml``: the tablet profiles
  (:data:`TABLET_DIRECTORY`, read by :mod:`drivers.hid.profiles`);
- ``kiosk/data/locale/<language>.toml``: the on-screen texts;
- ``kiosk/data/default.toml``: every configuration option with its default,
  generated from the settings schema (``python -m kiosk.config --write-defaults``).

``pyproject.toml`` ships them with ``[tool.setuptools.package-data]``. Packages
are installed as plain directories (a wheel is unpacked), so each folder is a
real :class:`~pathlib.Path` that can be globbed.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

__all__ = ["TABLET_DIRECTORY", "package_data"]


def package_data(package: str, *parts: str) -> Path:
    """``<package>/data/<parts...>`` of the imported package, as a path on disk.

    Raises :class:`RuntimeError` when the package is not on the file system
    (a zip import), which this project does not support.
    """
    resource = files(package).joinpath("data", *parts)
    path = Path(str(resource))
    if not isinstance(resource, Path) and not path.exists():
        raise RuntimeError(f"{package}: package data {resource} is not on the file system")
    return path


#: ``drivers/data/tablets``: one folder per vendor, one TOML file per tablet model.
TABLET_DIRECTORY = package_data("drivers", "tablets")
