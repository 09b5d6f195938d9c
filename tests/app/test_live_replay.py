"""A replayed visit, frame by frame: the animal plays along the doodle while it is drawn.

``replay CAT DOODLE --headless`` runs through the real loop on a simulated
clock; every frame the loop renders is recorded (phase, pose, stage view, the
pen's progress). Two doodles: ``doodle_sequence`` (three strokes: stand,
trot, jump, walk, sit, trot) and ``sit`` (one stroke: trot, sit, trot).

What is checked: the animal moves before the last stroke ends; playback never
passes the pen; every pose shown while drawing is, bit for bit, the frame the
finished animation (the play screen's, with the species guessed from the
drawing) has at the same playback time, and the frames come in order, one
after the other, so replaying the doodle after the fact gives the same frames,
later; the play screen goes on from the live playback with no step larger
than the animation's own.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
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
#: Doodle file, and how many frames (at least) the animal moves before the pen lifts for good.
DOODLES = {"doodle_sequence": 150, "sit": 30}


@dataclass(frozen=True)
class Frame:
    phase: Phase
    screen: np.ndarray | None  # (26, 2) joints on the screen, or None: the drawing as drawn
    pen: float  # seconds of the doodle drawn so far
    strokes_done: int  # doodle strokes finished
    played: float  # live playback seconds
    first_segment_start: float
    replans: int  # re-plans the live player eased so far
    joints: np.ndarray | None


@dataclass
class Visit:
    doodle: Path
    moving: int
    frames: list[Frame] = field(default_factory=list)
    animation: Animation | None = None
    speed: float = 1.0


@pytest.fixture(scope="module", params=sorted(DOODLES))
def visit(request: pytest.FixtureRequest) -> Visit:
    recorded = Visit(REPO / "examples" / f"{request.param}.inkml", DOODLES[request.param])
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
                replans=player.replans if player is not None else 0,
                joints=None if pose is None else pose.joints.copy(),
            )
        )
        if self.animation is not None:
            recorded.animation = self.animation
            recorded.speed = self.config.animation.speed

    patch.setattr(KioskApp, "render", render)
    try:
        assert main(["replay", str(CAT), str(recorded.doodle), "--headless"]) == 0
    finally:
        patch.undo()
    return recorded


def motion_frames(visit: Visit) -> list[Frame]:
    """The frames of the motion screen that show the animal playing (not the drawing)."""
    return [f for f in visit.frames if f.phase is Phase.MOTION and f.joints is not None]


def test_the_animal_moves_before_the_last_stroke_ends(visit: Visit) -> None:
    strokes = read_drawing(visit.doodle)
    motion = motion_frames(visit)
    assert motion, "nothing played on the motion screen"
    still = motion[0].joints
    last_stroke_end = float(strokes[-1].times[-1] - strokes[0].times[0])
    moving = [
        f for f in motion if f.pen < last_stroke_end - 0.1 and np.abs(f.joints - still).max() > 20.0
    ]
    # Well before the pen lifts from the last stroke, the animal has been moving a while.
    assert len(moving) > visit.moving


def test_never_ahead_of_the_pen(visit: Visit) -> None:
    for frame in visit.frames:
        if frame.phase is Phase.MOTION and frame.joints is not None:
            # Playback seconds, as doodle time, never pass what the pen has drawn.
            reached = frame.first_segment_start + frame.played * visit.speed
            assert reached <= frame.pen + 1e-6


def test_live_frames_are_the_play_screen_s_own_bit_for_bit_in_order(visit: Visit) -> None:
    """Watching it live gives the frames replaying it after the fact gives, later.

    Each pose shown while the doodle is drawn is exactly the finished
    animation's frame at the same playback time (no re-plan was needed, the
    species is the play screen's), and the live playback goes through the
    finished animation's frames in order, none skipped.
    """
    assert visit.animation is not None
    frames = visit.animation.frames
    fps = visit.animation.fps
    played = motion_frames(visit)
    assert played and all(f.replans == 0 for f in visit.frames)
    indices = []
    for frame in played:
        index = min(int(frame.played * fps + 1e-9), len(frames) - 1)
        assert frame.joints is not None
        assert np.array_equal(frame.joints, frames[index].joints), f"frame {index} differs"
        indices.append(index)
    steps = {b - a for a, b in itertools.pairwise(indices)}
    assert steps <= {0, 1}  # in order, one frame per tick at most (the loop and clip share fps)
    assert indices[0] <= 1 and indices[-1] > visit.moving


def test_the_play_screen_takes_over_without_a_jump(visit: Visit) -> None:
    frames = visit.frames
    first_play = next(i for i, f in enumerate(frames) if f.phase is Phase.PLAY)
    last, first = frames[first_play - 1], frames[first_play]
    assert last.phase is Phase.MOTION and last.joints is not None and first.joints is not None
    assert visit.animation is not None
    # The play screen goes on with the frame after the last one shown live.
    fps = visit.animation.fps
    index = int(last.played * fps + 1e-9)
    assert any(
        np.array_equal(first.joints, visit.animation.frames[i].joints) for i in (index, index + 1)
    )
    steps = [
        float(np.hypot(*(b.joints - a.joints).T).max())
        for a, b in zip(visit.animation.frames, visit.animation.frames[1:], strict=False)
    ]
    natural = float(np.percentile(steps, 99))
    # Across the takeover and while the play screen's view eases in, nothing moves
    # further per frame on the screen than the animation itself does.
    window = frames[first_play - 1 : first_play + 40]
    for a, b in itertools.pairwise(window):
        assert a.screen is not None and b.screen is not None
        assert float(np.hypot(*(b.screen - a.screen).T).max()) <= 1.2 * natural


def test_a_one_segment_doodle_starts_on_the_play_screen_and_writes_its_frames(
    tmp_path: Path,
) -> None:
    """A lone walk is never settled while drawn (it may always grow): nothing plays live,
    the play screen starts it from its first frame. With --frames-out the PNGs are there."""
    out = tmp_path / "frames"
    walk = REPO / "examples" / "walk.inkml"
    shown: list[tuple[Phase, np.ndarray | None]] = []
    original = KioskApp.render
    patch = pytest.MonkeyPatch()

    def render(self: KioskApp, surface) -> None:  # type: ignore[no-untyped-def]
        original(self, surface)
        pose = self.view().pose
        shown.append((self.phase, None if pose is None else pose.joints.copy()))
        shown_animation.append(self.animation)

    shown_animation: list[Animation | None] = []
    patch.setattr(KioskApp, "render", render)
    try:
        assert main(["replay", str(CAT), str(walk), "--headless", "--frames-out", str(out)]) == 0
    finally:
        patch.undo()
    assert len(list(out.glob("*.png"))) > 100
    assert all(joints is None for phase, joints in shown if phase is Phase.MOTION)
    first_play = next(i for i, (phase, _) in enumerate(shown) if phase is Phase.PLAY)
    animation = shown_animation[first_play]
    assert animation is not None
    assert np.array_equal(shown[first_play][1], animation.frames[0].joints)  # type: ignore[arg-type]
