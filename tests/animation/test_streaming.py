"""Playing while the doodle is drawn: settled frames never change as segments arrive."""

from __future__ import annotations

import numpy as np

from kiosk.animation import animate
from kiosk.animation.streaming import StreamingAnimator
from kiosk.doodle.model import Segment
from tests.animation.conftest import MOTIONS
from tests.characters import make_cat


def test_settled_frames_are_those_of_the_whole_doodle() -> None:
    cat = make_cat()
    segments = MOTIONS["sequence"]
    whole = animate(cat, segments)
    stream = StreamingAnimator(cat)
    shown = 0
    for count in range(1, len(segments) + 1):
        assert stream.update(segments[:count], finished=count == len(segments))
        settled = stream.settled_frames
        assert settled >= shown  # what was shown stays shown
        for mine, theirs in zip(stream.animation.frames[:settled], whole.frames, strict=False):
            assert np.array_equal(mine.joints, theirs.joints)
            assert mine.contacts == theirs.contacts
        shown = settled
    assert stream.settled_frames == len(whole.frames)
    assert not stream.update(segments, finished=True)


def test_pose_holds_at_what_is_settled() -> None:
    cat = make_cat()
    stream = StreamingAnimator(cat, fps=30.0)
    first = stream.pose(5.0)
    assert np.allclose(first.joints[[0, 3, 13, 21]], cat.joints[[0, 3, 13, 21]], atol=1e-6)
    walk = Segment("walk", 0.0, 1.0, 650.0, 900.0)
    stand = Segment("stand", 1.0, 1.5, 900.0, 900.0)
    stream.update([walk])
    assert stream.settled_frames == 0  # the walk may still grow
    stream.update([walk, stand])
    assert stream.settled_duration < 1.0 <= stream.settled_duration + 2 / 30
    assert stream.pose(10.0) is stream.animation.frames[stream.settled_frames - 1]
    assert stream.changed_from == 0.0


def test_a_sit_holds_to_its_end_whatever_follows() -> None:
    cat = make_cat()
    sit = Segment("sit", 0.0, 1.5, 650.0, 650.0)
    stream = StreamingAnimator(cat)
    stream.update([sit])
    alone = [p.joints.copy() for p in stream.animation.frames]
    stream.update([sit, Segment("walk", 1.5, 3.0, 650.0, 1000.0)])
    for before, after in zip(alone[:-1], stream.animation.frames, strict=False):
        assert np.array_equal(before, after.joints)


def test_a_settled_last_segment_plays_unless_it_is_a_sit() -> None:
    cat = make_cat()
    walk = Segment("walk", 0.0, 1.0, 650.0, 900.0)
    stream = StreamingAnimator(cat, fps=30.0)
    stream.update([walk])
    assert stream.settled_frames == 0
    # The pen moved on: the walk's reading is settled, so its frames are too, and
    # they are the frames of the whole doodle's.
    assert stream.update([walk], last_settled=True)
    assert stream.changed_from == float("inf")  # nothing re-animated
    assert stream.settled_frames == 30
    stand = Segment("stand", 1.0, 1.5, 900.0, 900.0)
    whole = animate(cat, [walk, stand], fps=30.0)
    stream.update([walk, stand])
    for mine, theirs in zip(stream.animation.frames[:30], whole.frames, strict=False):
        assert np.array_equal(mine.joints, theirs.joints)
    sit = Segment("sit", 0.0, 1.5, 650.0, 650.0)
    stream = StreamingAnimator(cat, fps=30.0)
    stream.update([sit], last_settled=True)
    assert stream.settled_frames == 0  # a last sit may still stand up again
