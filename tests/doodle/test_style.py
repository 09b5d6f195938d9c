"""Each segment type has its own colour and label for the kiosk."""

from __future__ import annotations

from kiosk.doodle.model import MOTION_TYPES
from kiosk.doodle.style import segment_style, segment_styles


def test_every_motion_has_a_distinct_colour_and_label() -> None:
    styles = [segment_style(kind) for kind in MOTION_TYPES]
    assert len({s.colour for s in styles}) == len(MOTION_TYPES)
    assert len({s.label for s in styles}) == len(MOTION_TYPES)
    for kind, style in zip(MOTION_TYPES, styles, strict=True):
        assert all(0 <= c <= 255 for c in style.colour)
        assert style.text == kind and style.label.endswith(kind)


def test_a_motion_added_later_gets_a_neutral_style() -> None:
    assert "hop" not in segment_styles()
    assert segment_style("hop").colour not in {s.colour for s in segment_styles().values()}
