"""A replayed visit, frame by frame: the animal plays along the doodle while it is drawn.

``replay CAT DOODLE --headless`` (the example cat, a three-stroke doodle of
six segments) runs through the real loop on a simulated clock; every frame
the loop renders is recorded (phase, pose, stage view, the pen's progress).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from kiosk.animation.model import Animation
from kiosk.app.state import Phase
from kiosk.app.visit import KioskApp
from kiosk.cli import main
from kiosk.files.drawing import read_drawing
from tests.conftest import REPO

CAT = REPO / "examples" / "cat.inkml"
DOODLE = REPO / "examples" / "doodle_sequence.inkml"


@dataclass(frozen=True)
class Frame:
    phase: Phase
    screen: np.ndarray | None  # (26, 2) joints on the screen, or None: the drawing as drawn
    pen: float  # seconds of the doodle drawn so far
    strokes_done: int  # doodle strokes finished
    played: float  # live playback seconds
    first_segment_start: float
    pure: bool  # a plain frame of the animation, no re-plan easing on it
    joints: np.ndarray | None


@dataclass
class Visit:
    frames: list[Frame]
    animation: Animation | None = None
    speed: float = 1.0


@pytest.fixture(scope="module")
def visit() -> Visit:
    recorded = Visit([])
    original = KioskApp.render
    patch = pytest.MonkeyPatch()

    def render(self: KioskApp, surface) -> None:  # type: ignore[no-untyped-def]
        original(self, surface)
        view = self.view()
        pose = view.pose
        samples = [s.times for s in self.doodle]
        if self.live:
            samples.append(np.array([row[3] for row in self.live]))
        start = min((float(t[0]) for t in samples if len(t)), default=0.0)
        pen = max((float(t[-1]) for t in samples if len(t)), default=start) - start
        player = self.live_player
        screen = None
        if pose is not None:
            scale, (dx, dy) = view.stage
            screen = pose.joints * scale + np.array([dx, dy])
        reading = player.reading.segments if player is not None else ()
        recorded.frames.append(
            Frame(
                phase=self.phase,
                screen=screen,
                pen=pen,
                strokes_done=len(self.doodle),
                played=player.t if player is not None else 0.0,
                first_segment_start=float(reading[0].t_start) if reading else 0.0,
                pure=player is None or not player.easing,
                joints=None if pose is None else pose.joints.copy(),
            )
        )
        if self.animation is not None:
            recorded.animation = self.animation
            recorded.speed = self.config.animation.speed

    patch.setattr(KioskApp, "render", render)
    try:
        assert main(["replay", str(CAT), str(DOODLE), "--headless"]) == 0
    finally:
        patch.undo()
    return recorded


def test_the_animal_moves_before_the_last_stroke_ends(visit: Visit) -> None:
    strokes = len(read_drawing(DOODLE))
    motion = [f for f in visit.frames if f.phase is Phase.MOTION and f.joints is not None]
    assert motion, "nothing played on the motion screen"
    still = motion[0].joints
    moving = [
        f for f in motion if f.strokes_done < strokes and np.abs(f.joints - still).max() > 20.0
    ]
    # Well before the pen lifts from the last stroke, the animal has been moving a while.
    assert len(moving) > 60


def test_never_ahead_of_the_pen(visit: Visit) -> None:
    for frame in visit.frames:
        if frame.phase is Phase.MOTION and frame.joints is not None:
            # Playback seconds, as doodle time, never pass what the pen has drawn.
            reached = frame.first_segment_start + frame.played * visit.speed
            assert reached <= frame.pen + 1e-6


def test_the_play_screen_takes_over_without_a_jump(visit: Visit) -> None:
    frames = visit.frames
    first_play = next(i for i, f in enumerate(frames) if f.phase is Phase.PLAY)
    last, first = frames[first_play - 1], frames[first_play]
    assert last.phase is Phase.MOTION and last.screen is not None and first.screen is not None
    assert visit.animation is not None
    steps = [
        float(np.hypot(*(b.joints - a.joints).T).max())
        for a, b in zip(visit.animation.frames, visit.animation.frames[1:], strict=False)
    ]
    natural = float(np.percentile(steps, 99))
    # Across the takeover and while the play screen's view eases in, nothing moves
    # further per frame than the animation itself does.
    window = frames[first_play - 1 : first_play + 40]
    for a, b in itertools.pairwise(window):
        assert a.screen is not None and b.screen is not None
        assert float(np.hypot(*(b.screen - a.screen).T).max()) <= 1.2 * natural


def test_live_frames_are_the_animation_s_own_in_order(visit: Visit) -> None:
    """Watching it live gives the frames replaying it after the fact gives, later.

    The live reading of a segment may still move by a fraction of a pixel as
    more is drawn (its end is read again with more samples), so a live frame
    matches the finished animation's frame at the same playback time to a
    pixel, not bit for bit; the frames come in playback order.
    """
    assert visit.animation is not None
    frames = visit.animation.frames
    fps = visit.animation.fps
    played = [f for f in visit.frames if f.phase is Phase.MOTION and f.joints is not None]
    assert len(played) > 60
    times = [f.played for f in played]
    assert times == sorted(times)
    for frame in played:
        if not frame.pure:
            continue
        twin = frames[min(int(frame.played * fps + 1e-9), len(frames) - 1)]
        assert frame.joints is not None
        assert float(np.hypot(*(twin.joints - frame.joints).T).max()) <= 1.0


def test_the_replay_writes_its_frames(tmp_path: Path) -> None:
    """The same command with --frames-out: the PNGs are there (a short doodle, to be quick)."""
    out = tmp_path / "frames"
    walk = REPO / "examples" / "walk.inkml"
    assert main(["replay", str(CAT), str(walk), "--headless", "--frames-out", str(out)]) == 0
    assert len(list(out.glob("*.png"))) > 100
