"""Playing the animation while the doodle is still being drawn.

:class:`StreamingAnimator` takes the segments read so far from an unfinished
doodle (``kiosk.doodle.interpret.interpret_partial``) each time they change
and re-animates them (cheap: a few percent of their playing time). Every
frame of a segment depends only on that segment and those before it, and on
whether another follows (a sitting cat stands up again only then), so the
frames before the last segment, and before the first segment that changed,
stay exactly as they were: those are *settled* and can be shown while the
visitor keeps drawing; so are the last segment's when the reading says it
is settled (``last_settled``: the pen has moved on), unless it is a sit.
:meth:`StreamingAnimator.pose` gives the pose to show
at a playback time, holding the last settled pose when playback has caught
up with the drawing.

Pure: numpy only; time comes in as arguments.
"""

from __future__ import annotations

from collections.abc import Sequence

from kiosk.animation.animate import animate
from kiosk.animation.body import BodyPlan
from kiosk.animation.model import Animation, Pose
from kiosk.doodle.model import Segment
from kiosk.sketch.model import Character

__all__ = ["StreamingAnimator", "playable", "signature"]


def signature(segment: Segment) -> tuple[object, ...]:
    """What of ``segment`` its frames depend on, rounded far below a pixel or a frame."""
    return (
        segment.type,
        round(float(segment.t_start), 6),
        round(float(segment.t_end), 6),
        round(float(segment.x_start), 3),
        round(float(segment.x_end), 3),
        segment.apex_height,
        segment.apex_x,
        tuple(round(float(x), 3) for x in segment.footholds),
        float(segment.direction),
    )


def playable(segments: Sequence[Segment], last_settled: bool) -> int:
    """How many of ``segments`` may play: all but the last, or all when the last is settled
    (``last_settled``) and not a sit (a sit stays down only while it is last)."""
    if last_settled and segments and segments[-1].type != "sit":
        return len(segments)
    return max(len(segments) - 1, 0)


class StreamingAnimator:
    """The animation of a growing list of segments (see the module docstring).

    ``body`` is the body plan it moves as (``None``: :func:`animate`'s
    default); the kiosk passes the one the play screen will use, so that the
    live frames are the play screen's.
    """

    def __init__(
        self,
        character: Character,
        fps: float = 60.0,
        speed: float = 1.0,
        body: BodyPlan | None = None,
    ) -> None:
        self.character = character
        self.fps = fps
        self.speed = speed
        self.body = body
        self.finished = False
        self.last_settled = False
        self._signatures: list[tuple[object, ...]] = []
        self._segments: list[Segment] = []
        self.animation: Animation = animate(character, [], fps, speed, body=body)
        self.settled_frames = 0
        #: Playback time from which the last update changed frames (inf: nothing changed).
        self.changed_from = float("inf")

    def update(
        self, segments: Sequence[Segment], finished: bool = False, last_settled: bool = False
    ) -> bool:
        """Take the segments read so far; returns whether the animation changed.

        ``last_settled`` says the reading of the last segment will not change
        as more is drawn (the pen has moved on from it), so its frames are
        settled too, unless it is a sit (which stays down only while last).
        """
        signatures = [signature(s) for s in segments]
        if (
            signatures == self._signatures
            and finished == self.finished
            and last_settled == self.last_settled
        ):
            return False
        first_change = next(
            (
                i
                for i, (old, new) in enumerate(zip(self._signatures, signatures, strict=False))
                if old != new
            ),
            min(len(self._signatures), len(signatures)),
        )
        # The segment before the first change may have been the last one (a sit stays
        # down while last): its frames change too.
        if first_change == len(self._signatures) and first_change > 0:
            first_change -= 1
        reanimate = signatures != self._signatures or finished != self.finished
        self._signatures = signatures
        self._segments = list(segments)
        self.finished = finished
        self.last_settled = last_settled
        self.changed_from = float("inf")
        if reanimate:
            self.animation = animate(
                self.character, self._segments, self.fps, self.speed, body=self.body
            )
            self.changed_from = sum(s.duration for s in self._segments[:first_change]) / self.speed
        if finished or not self._segments:
            self.settled_frames = len(self.animation.frames) if finished else 0
        else:
            self.settled_frames = self.frames_before(playable(self._segments, last_settled))
        return True

    def frames_before(self, count: int) -> int:
        """How many frames come before the end of the first ``count`` segments."""
        end = sum(s.duration for s in self._segments[:count]) / self.speed
        return sum(1 for p in self.animation.frames if p.t < end - 1e-9)

    @property
    def settled_duration(self) -> float:
        """Playback seconds that will not change any more."""
        if self.settled_frames == 0:
            return 0.0
        return self.animation.frames[self.settled_frames - 1].t

    def pose(self, t: float) -> Pose:
        """The pose to show ``t`` playback seconds in: settled frames only, then the last one."""
        frames = self.animation.frames
        ready = self.settled_frames if self.settled_frames else 1
        index = min(max(0, round(t * self.fps)), ready - 1, len(frames) - 1)
        return frames[index]
