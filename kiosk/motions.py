"""The one table of motions: each motion's doodle controller, animator, colour and label.

Pure data (no pygame, no imports of the controllers), so the core, the
settings, the screens and the command line can all read it cheaply:

- :mod:`kiosk.doodle.registry` loads ``doodle`` (a module exposing ``CONTROLLER``)
  for each name in the ``doodle.controllers`` setting, whose default is
  :func:`names` in table order (the order the controllers are asked in:
  the most specific shapes first);
- :mod:`kiosk.animation.controllers` imports ``animator`` (a module that
  registers the motion's animation controller with
  :func:`kiosk.animation.plan.controller`);
- :mod:`kiosk.doodle.style` and the kiosk's screens colour a segment with
  ``colour`` and label it with the text ``label`` of ``config/locale``
  (``text`` is the English label when no translation has it).

Adding a motion is one :class:`Motion` entry in :data:`MOTIONS` plus its two
controller modules (and, for the screens, its label in the locale files).
The colours are the Okabe-Ito palette, which stays distinct for colour-blind
visitors; no red/green pair carries meaning alone (the label says the motion).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["MOTIONS", "Motion", "footholds", "motion", "names", "travels"]

Colour = tuple[int, int, int]


@dataclass(frozen=True)
class Motion:
    """One motion a doodle can ask for.

    ``name`` is the segment type (``Segment.type``, the JSON's ``type``);
    ``doodle`` and ``animator`` are module names; ``travels`` says the body
    moves along the ground (the animator keeps the feet planted on the way);
    ``footholds`` that its segments carry ground touches (``interpret --json``
    writes them).
    """

    name: str
    doodle: str
    animator: str
    colour: Colour
    label: str
    text: str
    travels: bool = False
    footholds: bool = False


def _motion(name: str, colour: Colour, *, travels: bool = False, footholds: bool = False) -> Motion:
    return Motion(
        name=name,
        doodle=f"kiosk.doodle.controllers.{name}",
        animator=f"kiosk.animation.controllers.{name}",
        colour=colour,
        label=f"motions.{name}",
        text=name,
        travels=travels,
        footholds=footholds,
    )


#: Every motion, in the order the doodle controllers are asked by default.
MOTIONS: tuple[Motion, ...] = (
    _motion("stand", (150, 150, 150)),
    _motion("sit", (213, 94, 0)),
    _motion("jump", (230, 159, 0), travels=True),
    _motion("gallop", (204, 121, 167), travels=True, footholds=True),
    _motion("trot", (0, 114, 178), travels=True, footholds=True),
    _motion("walk", (0, 158, 115), travels=True),
)


def names() -> tuple[str, ...]:
    """The motions' names, in table order."""
    return tuple(m.name for m in MOTIONS)


def motion(name: str) -> Motion | None:
    """The motion called ``name``, or None."""
    for entry in MOTIONS:
        if entry.name == name:
            return entry
    return None


def travels(name: str) -> bool:
    """Whether a segment of motion ``name`` moves the body along the ground."""
    entry = motion(name)
    return entry is not None and entry.travels


def footholds(name: str) -> bool:
    """Whether segments of motion ``name`` carry their ground touches."""
    entry = motion(name)
    return entry is not None and entry.footholds
