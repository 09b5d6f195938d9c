"""What the core tells a visitor about a drawing, as data: a stable code and its values.

The recogniser (:mod:`kiosk.sketch`) and the doodle reader (:mod:`kiosk.doodle`)
say why a drawing cannot be read, or what to draw next, with a :class:`Reason`
(the same shape as the drivers' :class:`drivers.notice.Notice`), never with a
sentence for the screen. The application translates it: ``reasons.<code>`` in
``config/locale/<language>.toml``, its placeholders filled from the values by
:func:`render`. :attr:`Reason.english` is the command line's sentence (exit
code 3 and ``--json``'s ``error``), from :data:`ENGLISH`, the templates the
English locale file repeats (a test keeps the two the same).

Templates are ``str.format``-like: ``{name}`` is a value, and
``{name:ONE|OTHER}`` picks ONE when the value is 1 and OTHER otherwise, ``#``
in either standing for the value (``{count} {count:part|parts}``,
``{missing:one|#} more``).

Pure data and string work: no files, no locale look-ups.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

__all__ = ["ENGLISH", "Reason", "render"]

#: Every code the core uses, with the sentence the command line prints for it.
ENGLISH: Mapping[str, str] = MappingProxyType(
    {
        "start": "Draw the animal from the side in twelve strokes: body, head, neck, tail "
        "and two legs of four strokes each.",
        "no_lines": "Draw each part as one line: press, draw, lift.",
        "too_few_parts": "{count} {count:part|parts} so far, {missing:one|#} more.",
        "too_many_parts": "There are too many strokes ({count}; at most {most}): undo a few.",
        "same_leg": "These two strokes look like the same leg.",
        "duplicate_stroke": "These two strokes are drawn over each other; undo one of them.",
        "not_standing": "Draw the legs standing on the ground.",
        "crossed_legs": "The front and back legs cross; draw them apart, each under its end "
        "of the body.",
        "legs_together": "Draw the front legs under the chest and the back legs under the hips.",
        "no_legs": "Draw two legs, each in four strokes from the body down to the ground: "
        "upper leg, lower leg, heel and toes.",
        "no_head": "Draw a neck and a head at one end of the body.",
        "no_tail": "Draw a tail at the other end of the body.",
        "no_consistent_reading": "The neck and the tail must be at opposite ends of the body.",
        "incomplete_fore_leg": "The front leg needs four strokes from the body down to the "
        "ground: upper leg, lower leg, heel and toes.",
        "incomplete_rear_leg": "The back leg needs four strokes from the body down to the "
        "ground: upper leg, lower leg, heel and toes.",
        "disconnected": "Make each part touch the one it joins.",
        "no_motion": "Draw bumps along the ground to trot, a tall arc to jump, a loop to sit.",
    }
)

_PLACEHOLDER = re.compile(r"\{(\w+)(?::([^{}|]*)\|([^{}]*))?\}")


def render(template: str, values: Mapping[str, str]) -> str:
    """``template`` with its placeholders filled from ``values`` (see the module docstring).

    A placeholder without a value stays as written, so a translation that
    names a value the code does not give still shows.
    """

    def fill(match: re.Match[str]) -> str:
        name, one, other = match.groups()
        if name not in values:
            return match.group(0)
        value = values[name]
        if one is None:
            return value
        return (one if value == "1" else other).replace("#", value)

    return _PLACEHOLDER.sub(fill, template)


@dataclass(frozen=True)
class Reason:
    """``code`` names what is wrong or wanted (``no_tail``); ``values`` fill its text.

    ``values`` is kept as sorted ``(name, value)`` pairs so a reason is
    hashable and compares by content; :meth:`of` builds one from keywords.
    """

    code: str
    values: tuple[tuple[str, str], ...] = field(default=())

    @classmethod
    def of(cls, code: str, **values: object) -> Reason:
        return cls(code, tuple(sorted((name, str(value)) for name, value in values.items())))

    @property
    def arguments(self) -> Mapping[str, str]:
        """The values by name, for :func:`render`."""
        return dict(self.values)

    @property
    def english(self) -> str:
        """The command line's sentence (screens use their language's ``reasons.<code>``)."""
        template = ENGLISH.get(self.code)
        if template is None:
            details = ", ".join(f"{k}={v}" for k, v in self.values)
            return f"{self.code}: {details}" if details else self.code
        return render(template, self.arguments)
