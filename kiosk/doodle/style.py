"""How the kiosk shows each recognised segment along the doodle: a colour and a label key.

Read from the one table of motions (:data:`kiosk.motions.MOTIONS`): its
colour-blind-safe palette and its label keys. Pure data; the kiosk looks
the label key up in its translated texts.
"""

from __future__ import annotations

from typing import NamedTuple

from kiosk import motions

__all__ = ["SegmentStyle", "segment_style", "segment_styles"]


class SegmentStyle(NamedTuple):
    """``colour`` (r, g, b) 0..255, ``label`` the text key of the segment's small label and
    ``text`` the English label, for when no translation is loaded."""

    colour: tuple[int, int, int]
    label: str
    text: str


_UNKNOWN = SegmentStyle((90, 90, 90), "motions.other", "other")


def segment_style(kind: str) -> SegmentStyle:
    """The style of segment type ``kind``; a neutral one for a type not in the table."""
    entry = motions.motion(kind)
    if entry is None:
        return _UNKNOWN
    return SegmentStyle(entry.colour, entry.label, entry.text)


def segment_styles() -> dict[str, SegmentStyle]:
    """Every motion's style, by name."""
    return {name: segment_style(name) for name in motions.names()}
