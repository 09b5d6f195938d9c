"""A notice for the screen as data: a stable code and its values, never a sentence.

The drivers (and the hot-plug watcher) say what happened with a
:class:`Notice`; the application translates it (``notice.<code>`` in
``config/locale/*.toml``, the values filled into the text's placeholders), so
nothing parses English back. :attr:`Notice.english` is a plain sentence for
the log only.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

__all__ = ["CONNECTED", "UNPLUGGED", "Notice"]

#: The codes the drivers use, with the English sentence for the log.
UNPLUGGED = "unplugged"
CONNECTED = "connected"
_ENGLISH = {
    UNPLUGGED: "Tablet unplugged: using the mouse",
    CONNECTED: "Tablet connected: {name}",
}


@dataclass(frozen=True)
class Notice:
    """``code`` names what happened (``unplugged``, ``connected``); ``values`` fill its text.

    ``values`` is kept as sorted ``(name, value)`` pairs so a notice is hashable
    and compares by content; :meth:`of` builds one from keywords.
    """

    code: str
    values: tuple[tuple[str, str], ...] = field(default=())

    @classmethod
    def of(cls, code: str, **values: object) -> Notice:
        return cls(code, tuple(sorted((name, str(value)) for name, value in values.items())))

    @property
    def arguments(self) -> Mapping[str, str]:
        """The values by name, for ``str.format``."""
        return dict(self.values)

    @property
    def english(self) -> str:
        """A sentence for the log (screens use their translation of :attr:`code`)."""
        template = _ENGLISH.get(self.code)
        if template is None:
            details = ", ".join(f"{k}={v}" for k, v in self.values)
            return f"{self.code}: {details}" if details else self.code
        return template.format(**self.arguments)
