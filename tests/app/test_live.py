"""The live player: plays what is settled, in order, and re-plans without a pop."""

from __future__ import annotations

import itertools

import numpy as np

from kiosk.animation import animate
from kiosk.animation.model import Animation, Pose
from kiosk.app.live import BLEND_SECONDS, LivePlayer, Reading
from kiosk.doodle.model import Segment
from kiosk.sketch.model import JOINT_INDEX
from kiosk.strokes import Stroke
from tests.characters import make_cat

TICK = 1.0 / 120.0
WALK = Segment("walk", 0.0, 1.5, 650.0, 1000.0)
JUMP = Segment("jump", 1.5, 2.4, 1000.0, 1300.0, apex_height=150.0, apex_x=1150.0)
TROT = Segment("trot", 2.4, 3.4, 1300.0, 1700.0, footholds=(1400.0, 1500.0, 1600.0))
STROKE = Stroke.from_points([[0.0, 0.0], [1.0, 1.0]])


def scripted(readings: list[Reading]):  # type: ignore[no-untyped-def]
    """A reader that answers the n-th submission with ``readings[n - 1]``."""

    def read(strokes: list[Stroke]) -> Reading:
        return readings[min(len(strokes), len(readings)) - 1]

    return read


def frame_of(pose: Pose, animation: Animation) -> int | None:
    for index, frame in enumerate(animation.frames):
        if np.array_equal(frame.joints, pose.joints):
            return index
    return None


def largest_step(poses: list[Pose], joint: int | None = None) -> float:
    """The most any joint (or ``joint``) moves from one pose to the next, pixels."""
    picked = slice(None) if joint is None else slice(joint, joint + 1)
    return max(
        float(np.hypot(*(b.joints[picked] - a.joints[picked]).T).max())
        for a, b in itertools.pairwise(poses)
    )


def play(player: LivePlayer, counts: range, seconds_each: float) -> list[Pose]:
    """Submit the doodle with ``count`` strokes for each of ``counts``, then play on a while."""
    shown = []
    for count in counts:
        player.submit([STROKE] * count)
        for _ in range(round(seconds_each / TICK)):
            player.advance(TICK)
            assert player.t <= player.settled_duration + 1e-9
            shown.append(player.pose())
    return shown


def test_plays_only_settled_frames_in_order_and_they_are_the_final_ones() -> None:
    cat = make_cat()
    readings = [
        Reading((WALK,), last_may_grow=True),
        Reading((WALK, JUMP), last_may_grow=True),
        Reading((WALK, JUMP, TROT), last_may_grow=True),
        Reading((WALK, JUMP, TROT), last_may_grow=False),
    ]
    player = LivePlayer(cat, scripted(readings), fps=60.0)
    shown = play(player, range(1, 2), 1.0)
    assert player.t == 0.0  # while the walk may still grow, nothing plays
    shown += play(player, range(2, 3), 2.0)
    assert player.t == player.settled_duration < 1.5  # the walk, and no further
    shown += play(player, range(3, 5), 1.5)
    final = animate(cat, [WALK, JUMP, TROT], fps=60.0)
    indices = [frame_of(pose, final) for pose in shown]
    assert None not in indices
    assert indices == sorted(indices)  # type: ignore[type-var]
    assert indices[0] == 0 and max(indices) > 0  # type: ignore[type-var]
    assert player.replans == 0
    # The pen lifts: the play screen takes over from where playback is, seamlessly.
    t = player.take_over(final)
    assert np.array_equal(player.pose_in(final, t).joints, shown[-1].joints)


def test_a_bump_that_becomes_a_gallop_is_replanned_without_a_pop() -> None:
    cat = make_cat()
    hop = Segment("jump", 0.0, 0.8, 650.0, 950.0, apex_height=120.0, apex_x=800.0)
    gallop = Segment("gallop", 0.0, 1.6, 650.0, 1850.0, footholds=(1000.0, 1400.0))
    stand = Segment("stand", 1.6, 2.2, 1850.0, 1850.0)
    readings = [
        Reading((hop,), last_may_grow=False),
        Reading((gallop, stand), last_may_grow=True),
    ]
    player = LivePlayer(cat, scripted(readings), fps=60.0)
    shown = play(player, range(1, 2), 0.5)
    assert player.replans == 0 and player.t > 0.4
    switch = len(shown)
    shown += play(player, range(2, 3), 1.2)
    assert player.replans == 1
    plans = [animate(cat, [gallop, stand], fps=60.0).frames[:100], animate(cat, [hop]).frames]
    # No pop: while the offset eases away no joint, and not the body, moves further
    # per frame than either plan moves it by itself.
    easing = shown[switch - 1 : switch + round(BLEND_SECONDS / TICK) + 2]
    assert largest_step(easing) <= 1.1 * max(largest_step(p) for p in plans)
    root = JOINT_INDEX["root"]
    # How far the body moves in a frame of either plan (most frames; a plan has spikes).
    body = float(
        np.percentile(
            [
                np.hypot(*(b.joints[root] - a.joints[root]))
                for p in plans
                for a, b in itertools.pairwise(p)
            ],
            90,
        )
    )
    assert largest_step(easing, root) <= 1.5 * body
    # Without the easing the body would have jumped several frames' worth.
    popped = np.hypot(*(plans[0][30].joints[root] - shown[switch - 1].joints[root]))
    assert popped > 2 * body
    # Once the offset has eased away the poses are the new plan's own frames.
    assert player.t > 0.5 + BLEND_SECONDS
    assert frame_of(shown[-1], animate(cat, [gallop, stand], fps=60.0)) is not None


def test_a_final_reading_that_differs_is_eased_in_too() -> None:
    cat = make_cat()
    player = LivePlayer(cat, scripted([Reading((WALK,), last_may_grow=False)]), fps=60.0)
    play(player, range(1, 2), 0.8)
    before = player.pose()
    final = animate(cat, [Segment("trot", 0.0, 1.5, 650.0, 1100.0)], fps=60.0)
    t = player.take_over(final)
    assert np.allclose(player.pose_in(final, t).joints, before.joints)
    later = player.pose_in(final, t + BLEND_SECONDS + 0.05)
    assert frame_of(later, final) is not None


def test_threaded_reads_give_the_same_frames() -> None:
    cat = make_cat()
    readings = [Reading((WALK,), last_may_grow=True), Reading((WALK, JUMP), last_may_grow=False)]
    results = []
    for threaded in (False, True):
        player = LivePlayer(cat, scripted(readings), fps=30.0, threaded=threaded)
        shown = []
        for count in (1, 2):
            player.submit([STROKE] * count)
            player.wait()
            for _ in range(60):
                player.advance(TICK * 4)
                shown.append(player.pose().joints)
        player.close()
        results.append(np.array(shown))
    assert np.array_equal(results[0], results[1])


def test_a_failing_reader_keeps_the_last_good_reading() -> None:
    cat = make_cat()

    def broken(strokes: list[Stroke]) -> Reading:
        if len(strokes) > 1:
            raise RuntimeError("the interpreter broke")
        return Reading((WALK,), last_may_grow=False)

    player = LivePlayer(cat, broken, fps=30.0)
    play(player, range(1, 3), 0.5)
    assert player.reading.segments == (WALK,) and player.t > 0.4


def test_a_segment_plays_once_two_readings_in_a_row_agree_on_it() -> None:
    """The stretch just drawn is read as a segment of its own once, then joined back:
    with ``agree=2`` nothing of the short reading is shown, so nothing is re-planned."""
    cat = make_cat()
    short = Segment("trot", 0.0, 0.8, 650.0, 900.0, footholds=(750.0, 850.0))
    split = Segment("walk", 0.8, 1.2, 900.0, 1000.0)
    whole = Segment("trot", 0.0, 1.5, 650.0, 1100.0, footholds=(750.0, 850.0, 1000.0))
    stand = Segment("stand", 1.5, 2.0, 1100.0, 1100.0)
    readings = [
        Reading((short, split), last_may_grow=True),  # the trot looks settled, once
        Reading((whole,), last_may_grow=True),  # and is not: the walk was its last stride
        Reading((whole, stand), last_may_grow=True),
        Reading((whole, stand), last_may_grow=True),  # a second reading agrees
    ]
    final = animate(cat, [whole, stand], fps=60.0)
    player = LivePlayer(cat, scripted(readings), fps=60.0, agree=2)
    shown = play(player, range(1, 4), 0.3)
    assert player.t == 0.0  # no reading has been agreed on yet
    shown += play(player, range(4, 5), 1.0)
    assert player.t > 0.9 and player.replans == 0
    indices = [frame_of(pose, final) for pose in shown]
    assert None not in indices and indices == sorted(indices)  # type: ignore[type-var]
    # Taking the first reading at its word would have shown the short trot, then re-planned.
    eager = LivePlayer(cat, scripted(readings), fps=60.0)
    for count in range(1, 5):
        eager.submit([STROKE] * count)
        for _ in range(round(0.3 / TICK)):
            eager.advance(TICK)
    assert eager.replans >= 1
