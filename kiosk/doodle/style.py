"""How the kiosk shows each recognised segment along the doodle: a colour and a label key.

Pure data; the kiosk looks the label key up in its translated texts.
"""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["SEGMENT_STYLE", "SegmentStyle", "segment_style"]


class SegmentStyle(NamedTuple):
    """``colour`` (r, g, b) 0..255, ``label`` the text key of the segment's small label and
    ``text`` the English label, for when no translation is loaded."""

    colour: tuple[int, int, int]
    label: str
    text: str


#: Segment type -> style. Colours are distinct for colour-blind visitors too (no red/green
#: pair carries meaning alone: the label says the motion).
SEGMENT_STYLE: dict[str, SegmentStyle] = {
    "stand": SegmentStyle((150, 150, 150), "doodle.segment.stand", "stand"),
    "walk": SegmentStyle((0, 158, 115), "doodle.segment.walk", "walk"),
    "trot": SegmentStyle((0, 114, 178), "doodle.segment.trot", "trot"),
    "gallop": SegmentStyle((204, 121, 167), "doodle.segment.gallop", "gallop"),
    "jump": SegmentStyle((230, 159, 0), "doodle.segment.jump", "jump"),
    "sit": SegmentStyle((213, 94, 0), "doodle.segment.sit", "sit"),
}

_UNKNOWN = SegmentStyle((90, 90, 90), "doodle.segment.other", "other")


def segment_style(kind: str) -> SegmentStyle:
    """The style of segment type ``kind``; a neutral one for a motion added later without one."""
    return SEGMENT_STYLE.get(kind, _UNKNOWN)
