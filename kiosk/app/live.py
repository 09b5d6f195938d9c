"""Playing the animation on the motion screen while the doodle is still being drawn.

:class:`LivePlayer` holds a :class:`~kiosk.animation.streaming.StreamingAnimator`
and a playback clock. The visit hands it the doodle drawn so far
(:meth:`LivePlayer.submit`, a few times a second while the pen is down); it
reads it (``read``: the live colouring's reading, its segments and whether
the last one may still grow) and re-animates it, either right away or, for
the kiosk, on a worker thread (``threaded``), so neither the reading nor the
re-animation ever runs on the loop's thread. :meth:`LivePlayer.advance`
(once per tick) takes the newest result and moves playback on at real
speed, never past the *settled* frames: a segment starts playing once its
reading is settled (another segment follows it, or the pen has moved on),
so the animal never runs ahead of what has been drawn. It waits in its last
settled pose until more is settled.

Re-planning without a pop: when a result changes the frames already being
shown (a bump that becomes a gallop once the next bump is drawn), the
difference between the pose on screen and the new animation's pose at the
same time becomes an *offset* added to the new animation's poses and eased
to zero over :data:`BLEND_SECONDS` of playback. The animal moves on with the
new plan at once and slides onto it smoothly. :meth:`LivePlayer.take_over`
does the same for the final animation when the pen has lifted for good, so
the play screen continues from the live playback time with no jump
(:meth:`LivePlayer.pose_in` blends the play screen's frames the same way).
With no re-plan, every pose shown is a frame of the final animation, in
order: replaying the doodle after the fact gives the same frames, later. That
holds bit for bit because the reading of what was drawn earlier does not move
as more is drawn (``kiosk.doodle.path`` samples on a fixed grid), the stroke
being drawn is submitted as the segmenter holds it, the body plan is the play
screen's, and (``agree``) a segment plays only once consecutive readings
agree on it.

Times come in as arguments; no clock is read here.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from kiosk.animation.body import BodyPlan
from kiosk.animation.model import Animation, Pose
from kiosk.animation.streaming import StreamingAnimator, playable, signature
from kiosk.doodle.model import Segment
from kiosk.sketch.model import Character
from kiosk.strokes import Stroke

__all__ = ["BLEND_SECONDS", "LivePlayer", "Reading"]

log = logging.getLogger(__name__)

#: Playback seconds over which a re-plan's offset eases to zero.
BLEND_SECONDS = 0.35


@dataclass(frozen=True)
class Reading:
    """The doodle so far as the live colouring reads it."""

    segments: tuple[Segment, ...] = ()
    last_may_grow: bool = True


#: ``read(strokes)``: the reading of an unfinished doodle (never raises for the drawing).
Reader = Callable[[list[Stroke]], Reading]


@dataclass(frozen=True)
class _Result:
    reading: Reading
    animation: Animation
    settled_frames: int


def _common_prefix(a: Sequence[object], b: Sequence[object]) -> int:
    return next(
        (i for i, (x, y) in enumerate(zip(a, b, strict=False)) if x != y), min(len(a), len(b))
    )


def _ease(x: float) -> float:
    """1 at 0, 0 at 1, flat at both ends (smoothstep's complement)."""
    x = min(max(x, 0.0), 1.0)
    return 1.0 - x * x * (3.0 - 2.0 * x)


class LivePlayer:
    """The doodle's animation played while it is drawn (see the module docstring).

    ``body`` is the body plan the animal moves as; the visit passes the one
    its play screen will use (the species guessed from the drawing, or the
    visitor's choice), so the takeover has nothing to ease away.

    ``agree``: a segment plays once that many readings in a row (each of
    more of the doodle) read it the same and say it may play. The kiosk asks
    for two: the stretch just drawn is sometimes read as a new segment for
    one reading and joined back to the one before at the next (the last arc
    of a trot is a "walk" until it reaches the ground), and that segment's
    frames would then change after they were shown.
    """

    def __init__(
        self,
        character: Character,
        read: Reader,
        fps: float = 60.0,
        speed: float = 1.0,
        threaded: bool = False,
        body: BodyPlan | None = None,
        agree: int = 1,
    ) -> None:
        if agree < 1:
            raise ValueError("agree must be at least 1")
        self.character = character
        self.agree = agree
        #: The playable segments' signatures of the last ``agree - 1`` readings (worker's).
        self._agreed: list[list[tuple[object, ...]]] = []
        self.fps = fps
        self.body = body
        self._read = read
        self._stream = StreamingAnimator(character, fps, speed, body=body)
        self.animation: Animation = self._stream.animation
        self.settled_frames = 0
        self.reading = Reading()
        #: Playback seconds into the animation.
        self.t = 0.0
        self.replans = 0
        self._offset: tuple[np.ndarray, np.ndarray] | None = None
        self._offset_at = 0.0
        self._threaded = threaded
        self._lock = threading.Lock()
        self._wake = threading.Condition(self._lock)
        self._pending: list[Stroke] | None = None
        self._result: _Result | None = None
        self._closed = False
        self._busy = False
        self._worker: threading.Thread | None = None

    # --- reading and re-animating -----------------------------------------------------------

    def submit(self, strokes: Sequence[Stroke]) -> None:
        """The doodle drawn so far (the stroke being drawn included), to read and re-animate."""
        snapshot = list(strokes)
        if not self._threaded:
            self._store(self._work(snapshot))
            return
        with self._lock:
            self._pending = snapshot  # the newest wins: an older one is never worth reading
            if self._worker is None:
                self._worker = threading.Thread(target=self._run, name="live doodle", daemon=True)
                self._worker.start()
            self._wake.notify()

    def _work(self, strokes: list[Stroke]) -> _Result | None:
        try:
            reading = self._read(strokes)
            last_settled = not reading.last_may_grow
            self._stream.update(reading.segments, last_settled=last_settled)
        except Exception:  # the loop must go on; the play screen still gets the final reading
            log.exception("reading the doodle while it is drawn failed")
            return None
        stream = self._stream
        settled = stream.settled_frames
        if self.agree > 1:
            segments = reading.segments
            mine = [signature(s) for s in segments[: playable(segments, last_settled)]]
            agreed = len(mine) if len(self._agreed) >= self.agree - 1 else 0
            for earlier in self._agreed:
                agreed = min(agreed, _common_prefix(mine, earlier))
            self._agreed = [*self._agreed, mine][-(self.agree - 1) :]
            settled = min(settled, stream.frames_before(agreed))
        return _Result(reading, stream.animation, settled)

    def _store(self, result: _Result | None) -> None:
        if result is not None:
            with self._lock:
                self._result = result

    def _run(self) -> None:
        while True:
            with self._lock:
                while self._pending is None and not self._closed:
                    self._wake.wait()
                if self._closed:
                    return
                strokes, self._pending = self._pending, None
                self._busy = True
            result = self._work(strokes) if strokes is not None else None
            with self._lock:
                if result is not None:
                    self._result = result
                self._busy = False
                self._wake.notify_all()

    def wait(self, timeout: float = 10.0) -> None:
        """Until the worker has read everything submitted (tests and headless runs)."""
        with self._lock:
            self._wake.wait_for(lambda: self._pending is None and not self._busy, timeout)

    def close(self) -> None:
        with self._lock:
            self._closed = True
            self._wake.notify_all()
        if self._worker is not None:
            self._worker.join(timeout=5.0)

    # --- playing --------------------------------------------------------------------------

    @property
    def settled_duration(self) -> float:
        """Playback seconds that may be shown."""
        if self.settled_frames == 0:
            return 0.0
        return self.animation.frames[self.settled_frames - 1].t

    @property
    def playing(self) -> bool:
        """Whether playback has begun (before, the motion screen shows the drawing as drawn)."""
        return self.t > 0.0

    def advance(self, dt: float) -> None:
        """One tick: take the newest reading, then play ``dt`` seconds on (to what is settled)."""
        with self._lock:
            result, self._result = self._result, None
        if result is not None:
            self.reading = result.reading
            if result.animation is not self.animation:
                self._switch(result.animation, result.settled_frames)
            self.settled_frames = result.settled_frames
        # Never on past what is settled; a re-plan that settles less than was already
        # shown holds the clock where it is (the offset eases the pose) until it catches up.
        self.t = max(self.t, min(self.t + max(dt, 0.0), self.settled_duration))

    def _index(self, t: float, frames: int) -> int:
        return min(max(0, int(t * self.fps + 1e-9)), max(frames - 1, 0))

    def _switch(self, animation: Animation, settled_frames: int) -> None:
        """Play ``animation`` from now on, eased from the pose on screen."""
        shown = self.pose()
        self.animation = animation
        self.settled_frames = settled_frames
        target = animation.frames[self._index(self.t, len(animation.frames))]
        joints, ends = shown.joints - target.joints, shown.ends - target.ends
        # Before anything has played the screen shows the drawing itself: nothing to ease.
        if self.playing and max(float(np.abs(joints).max()), float(np.abs(ends).max())) > 1e-6:
            self._offset = (joints, ends)
            self._offset_at = self.t
            self.replans += 1

    def take_over(self, animation: Animation, t: float | None = None) -> float:
        """Hand over to ``animation`` (the final one); returns the playback time to go on from.

        The play screen shows ``animation`` from that time on through
        :meth:`pose_in`, which eases away whatever differs from the pose
        shown last.
        """
        if t is not None:
            self.t = t
        shown = self.pose()
        self.animation = animation
        self.settled_frames = len(animation.frames)
        target = animation.frames[self._index(self.t, len(animation.frames))]
        self._offset = (shown.joints - target.joints, shown.ends - target.ends)
        self._offset_at = self.t
        return self.t

    @property
    def easing(self) -> bool:
        """Whether the pose shown now carries a re-plan's offset (is not a plain frame)."""
        return self._offset_weight(self.t) > 0.0

    def _offset_weight(self, t: float) -> float:
        if self._offset is None or t < self._offset_at:
            return 0.0
        return _ease((t - self._offset_at) / BLEND_SECONDS)

    def pose_in(self, animation: Animation, t: float) -> Pose:
        """``animation``'s pose ``t`` seconds in, with the easing offset of a re-plan added."""
        frames = animation.frames
        pose = frames[self._index(t, len(frames))]
        weight = self._offset_weight(t)
        if weight <= 0.0 or self._offset is None:
            return pose
        joints, ends = self._offset
        return replace(pose, joints=pose.joints + weight * joints, ends=pose.ends + weight * ends)

    def pose(self) -> Pose:
        """The pose to show now."""
        return self.pose_in(self.animation, self.t)
