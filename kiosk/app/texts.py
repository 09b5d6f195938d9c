"""On-screen texts in the configured language, from ``config/locale/<language>.toml``.

Keys are ``section.name`` (``draw.counter``); values may hold ``{placeholders}``
filled by :meth:`Texts.get`. A key missing in a language falls back to English,
and a key missing in English shows as the key itself, so a gap in a
translation never breaks a screen. Reasons from the recogniser and the doodle
reader (:class:`~kiosk.reasons.Reason`, a code and values) are looked up by
their code under ``reasons.`` and filled in by :func:`kiosk.reasons.render`
(which also picks singular or plural, ``{count:part|parts}``); device notices
(:class:`~drivers.notice.Notice`) under ``notice.``.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from drivers.datafiles import package_data
from drivers.notice import Notice
from kiosk import motions
from kiosk.reasons import Reason, render
from kiosk.settings import ConfigError

__all__ = ["LOCALE_DIR", "Texts", "load_texts"]

#: ``config/locale`` (``kiosk/data/locale`` in the package) (see ``drivers.datafiles``).
LOCALE_DIR = package_data("kiosk", "locale")


def _flatten(table: dict[str, Any], prefix: str = "") -> dict[str, str]:
    out: dict[str, str] = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(_flatten(value, name + "."))
        else:
            out[name] = str(value)
    return out


def _read(path: Path) -> dict[str, str]:
    try:
        with path.open("rb") as handle:
            return _flatten(tomllib.load(handle))
    except FileNotFoundError:
        return {}
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise ConfigError(f"config: texts file {path} is broken ({error})") from None


class Texts:
    """Look-ups of on-screen texts; ``language`` is the configured one."""

    def __init__(self, language: str, table: dict[str, str], fallback: dict[str, str]) -> None:
        self.language = language
        self._table = table
        self._fallback = fallback

    def get(self, key: str, **values: Any) -> str:
        text = self._table.get(key) or self._fallback.get(key) or key
        if values:
            try:
                return text.format(**values)
            except (KeyError, IndexError, ValueError):
                return text
        return text

    def part(self, name: str) -> str:
        return self.get(f"parts.{name}") if f"parts.{name}" in self else name

    def motion(self, name: str) -> str:
        """The label of motion ``name`` (its key in the table of motions), else the name."""
        entry = motions.motion(name)
        if entry is None:
            return name
        return self.get(entry.label) if entry.label in self else entry.text

    def notice(self, notice: Notice) -> str:
        """The text of a device notice: ``notice.<code>`` with its values filled in."""
        key = f"notice.{notice.code}"
        return self.get(key, **notice.arguments) if key in self else notice.english

    def reason(self, reason: Reason) -> str:
        """What to tell the visitor: ``reasons.<code>`` with the reason's values filled in.

        A code this language does not translate shows its ``reasons.generic``
        rather than mix languages; English, without the code, shows the core's
        own sentence (:attr:`Reason.english`).
        """
        key = f"reasons.{reason.code}"
        template = self._table.get(key)
        if template is None and self.language != "en":
            template = self._table.get("reasons.generic")
        if template is None:
            template = self._fallback.get(key)
        if template is None:
            return reason.english
        return render(template, reason.arguments)

    def __contains__(self, key: str) -> bool:
        return key in self._table or key in self._fallback

    def keys(self) -> set[str]:
        return set(self._table) | set(self._fallback)


def load_texts(language: str, directory: Path = LOCALE_DIR) -> Texts:
    """The texts for ``language`` (``en``, ``de``, ``fr``), English filling the gaps."""
    english = _read(directory / "en.toml")
    table = english if language == "en" else _read(directory / f"{language}.toml")
    return Texts(language, table, english)
