"""Where the project's data files are found: inside the installed packages, via importlib.resources.

The files live in the repository's top-level ``config/`` folder:

- ``config/tablets/<vendor>/<model>.toml``: the tablet profiles
  (:data:`TABLET_DIRECTORY`, read by :mod:`drivers.hid.profiles`);
- ``config/locale/<language>.toml``: the on-screen texts;
- ``config/default.toml``: every configuration option with its default,
  generated from the settings schema (``python -m kiosk.config --write-defaults``).

``kiosk/data`` and ``drivers/data`` are symbolic links to ``../config``, so each
package finds them as its own package data, and a source checkout, an editable
install and an installed wheel (the build copies the files behind the links)
all find them the same way. ``pyproject.toml`` ships them with
``[tool.setuptools.package-data]``. Packages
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
