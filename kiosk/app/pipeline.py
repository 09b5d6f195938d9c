"""The kiosk's one door to the rest of the system: strokes, recognition, doodles, animation.

Each stage is looked up lazily by name (``kiosk.strokes.StrokeSegmenter``,
``kiosk.sketch.recognize.recognize``, ``kiosk.sketch.progress.describe_progress``,
``kiosk.doodle.interpret.interpret``, ``kiosk.animation.animate``,
``kiosk.animation.skinning``, ``kiosk.app.render.render_frame``,
``kiosk.files.session.SessionWriter``). When a stage is missing or fails to
import, a plain placeholder stands in and says so (:attr:`Pipeline.missing`):
recognition raises "Recognition is not available yet.", the doodle becomes
one walk, the animation slides the drawing along it. The screens therefore
never know which is which, and tests can hand in their own :class:`Pipeline`.

Errors a visitor can act on are :class:`~kiosk.errors.NotInterpretable`;
anything else raised here is a defect the visit logs and recovers from.
"""

from __future__ import annotations

import importlib
import json
import logging
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import pygame

from drivers.sample import PenSample
from kiosk.animation.model import Animation, Pose
from kiosk.app.draw import draw_stroke
from kiosk.doodle.model import DoodleSettings, Segment
from kiosk.errors import MotionDoodlesError, NotInterpretable
from kiosk.sketch.model import JOINT_INDEX, LEG_NAMES, PART_NAMES, Character
from kiosk.strokes import Stroke

__all__ = ["Pipeline", "Progress", "SessionRecorder", "StrokeFeeder"]

log = logging.getLogger(__name__)

TOTAL_PARTS = len(PART_NAMES)


@dataclass
class Progress:
    """What the draw screen shows after each stroke.

    ``parts`` has one entry per stroke: the probable part name or ``None``
    (an annotation, or not known); ``count`` how many of the twelve parts are
    there; ``missing`` the part names still to draw; ``hint`` one sentence or
    ``None``.
    """

    parts: list[str | None]
    count: int
    total: int = TOTAL_PARTS
    missing: list[str] = field(default_factory=list)
    hint: str | None = None
    hint_code: str | None = None
    #: One flag per stroke: the recogniser takes it for an annotation (ears, whiskers...).
    annotations: list[bool] = field(default_factory=list)
    #: The recognised animal, when the progress reader already recognised it.
    character: Character | None = None


class StrokeFeeder(Protocol):
    def feed(self, sample: PenSample) -> Stroke | None: ...

    def flush(self) -> Stroke | None: ...


class SessionRecorder(Protocol):
    def sample(self, sample: PenSample) -> None: ...

    def phase(self, name: str) -> None: ...

    def close(self) -> None: ...


def _lookup(module: str, name: str) -> Any | None:
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError):
        return None
    except Exception:  # a half-built module must not stop the kiosk
        log.warning("importing %s failed", module, exc_info=True)
        return None


# --- placeholders -----------------------------------------------------------------------


class _EdgeSegmenter:
    """Pen-down to pen-up by the driver's tip verdict alone (the placeholder segmenter)."""

    def __init__(self) -> None:
        self._points: list[tuple[float, float]] = []
        self._times: list[float] = []
        self._pressure: list[float] = []

    def feed(self, sample: PenSample) -> Stroke | None:
        if sample.tip_down:
            self._points.append((sample.x, sample.y))
            self._times.append(sample.time)
            self._pressure.append(sample.pressure)
            return None
        return self.flush()

    def flush(self) -> Stroke | None:
        if not self._points:
            return None
        stroke = Stroke.from_points(self._points, self._times, self._pressure)
        self._points, self._times, self._pressure = [], [], []
        return stroke


class _Feeder:
    """The real segmenter behind :class:`StrokeFeeder`, whatever its flush method is called."""

    def __init__(self, segmenter: Any) -> None:
        self._segmenter = segmenter

    def feed(self, sample: PenSample) -> Stroke | None:
        result = self._segmenter.feed(sample)
        return result if isinstance(result, Stroke) else None

    def flush(self) -> Stroke | None:
        for name in ("flush", "finish", "close"):
            method = getattr(self._segmenter, name, None)
            if callable(method):
                result = method()
                return result if isinstance(result, Stroke) else None
        return None


class _JsonlSession:
    """A plain JSON Lines recording, used until ``kiosk.files.session`` lands."""

    def __init__(self, path: Path, device: str, surface: tuple[int, int]) -> None:
        self._file = path.open("w", encoding="utf-8")
        self._last_time = 0.0
        self._write(
            {
                "format": "motion-doodles-session",
                "version": 0,
                "device": device,
                "surface": list(surface),
            }
        )

    def _write(self, obj: dict[str, Any]) -> None:
        self._file.write(json.dumps(obj) + "\n")

    def sample(self, sample: PenSample) -> None:
        self._last_time = sample.time
        self._write(
            {
                "t": sample.time,
                "x": sample.x,
                "y": sample.y,
                "p": sample.pressure,
                "down": sample.tip_down,
            }
        )
        if not sample.tip_down:
            self._file.flush()

    def phase(self, name: str) -> None:
        self._write({"phase": name, "t": self._last_time})
        self._file.flush()

    def close(self) -> None:
        self._file.close()


class _SessionAdapter:
    """``kiosk.files.session.SessionWriter`` behind :class:`SessionRecorder`.

    Its ``phase(name, t)`` wants the sample time; the visit knows only the
    phase, so the time of the last sample recorded is used.
    """

    def __init__(self, writer: Any) -> None:
        self._writer = writer
        self._last_time = 0.0

    def sample(self, sample: PenSample) -> None:
        self._last_time = sample.time
        self._writer.sample(sample)

    def phase(self, name: str) -> None:
        self._writer.phase(name, self._last_time)

    def close(self) -> None:
        self._writer.close()


def _placeholder_segments(doodle: Sequence[Stroke], character: Character) -> list[Segment]:
    """The whole doodle as one walk (until the doodle interpreter lands)."""
    points = np.concatenate([s.points for s in doodle])
    times = np.concatenate([s.times for s in doodle])
    t0 = float(times[0])
    x_start, x_end = float(points[0, 0]), float(points[-1, 0])
    if abs(x_end - x_start) < 1.0:
        return []
    return [
        Segment(
            type="walk",
            t_start=0.0,
            t_end=max(float(times[-1]) - t0, 0.2),
            x_start=x_start,
            x_end=x_end,
            path=points,
            path_times=times - t0,
            direction=1.0 if x_end > x_start else -1.0,
            extra={"placeholder": True},
        )
    ]


def _placeholder_animation(
    character: Character, segments: Sequence[Segment], fps: float, speed: float
) -> Animation:
    """The drawing sliding along the segments, bobbing a little (until animation lands)."""
    duration = max(sum(s.duration for s in segments) / speed, 0.5)
    count = max(2, round(duration * fps))
    frames = []
    x0 = float(character.joint("root")[0])
    for i in range(count):
        t = i / fps
        elapsed = t * speed
        index = 0
        dx = 0.0
        for index, segment in enumerate(segments):
            if elapsed <= segment.t_end or index == len(segments) - 1:
                span = max(segment.duration, 1e-6)
                u = min(max((elapsed - segment.t_start) / span, 0.0), 1.0)
                dx = segment.x_start + u * (segment.x_end - segment.x_start) - x0
                break
        dy = -abs(np.sin(elapsed * 2 * np.pi)) * 0.05 * character.standing_height
        offset = np.array([dx, dy])
        frames.append(
            Pose(
                t=t,
                segment=index,
                joints=character.joints + offset,
                ends=character.ends + offset,
                contacts=dict.fromkeys(LEG_NAMES, dy > -1.0),
            )
        )
    return Animation(fps=fps, duration=duration, ground_y=character.ground_y, frames=frames)


# --- the pipeline -------------------------------------------------------------------------


class Pipeline:
    """The stages the visit uses; each method is the real one when it exists, else a placeholder."""

    def __init__(self) -> None:
        self._resolved: dict[str, Any] = {}
        self.missing: set[str] = set()

    def _stage(self, key: str, module: str, name: str) -> Any | None:
        if key not in self._resolved:
            found = _lookup(module, name)
            self._resolved[key] = found
            if found is None:
                self.missing.add(key)
                log.info("%s.%s is not available; using a placeholder", module, name)
        return self._resolved[key]

    #: Every stage, as (key, module, name), in the order :meth:`preload` imports them.
    STAGES: tuple[tuple[str, str, str], ...] = (
        ("segmenter", "kiosk.strokes", "StrokeSegmenter"),
        ("progress", "kiosk.sketch.progress", "describe_progress"),
        ("recognize", "kiosk.sketch.recognize", "recognize"),
        ("interpret", "kiosk.doodle.interpret", "interpret"),
        ("partial", "kiosk.doodle.interpret", "interpret_partial"),
        ("animate", "kiosk.animation", "animate"),
        ("skinning", "kiosk.animation.skinning", "bind"),
        ("render", "kiosk.app.render", "render_frame"),
        ("session", "kiosk.files.session", "SessionWriter"),
    )

    def preload(self) -> None:
        """Import every stage now (seconds for scipy), so no visitor waits for it later.

        Safe on a worker thread: Python's import lock makes a stage the visit
        asks for meanwhile wait for the same import rather than repeat it.
        """
        for key, module, name in self.STAGES:
            self._stage(key, module, name)

    def start_preload(self) -> threading.Thread:
        """:meth:`preload` on a daemon thread; the thread."""
        thread = threading.Thread(
            target=self._preload_quietly, name="pipeline-preload", daemon=True
        )
        thread.start()
        return thread

    def _preload_quietly(self) -> None:
        try:
            self.preload()
        except Exception:
            log.exception("preloading the pipeline failed")

    # strokes
    def make_segmenter(self) -> StrokeFeeder:
        cls = self._stage("segmenter", "kiosk.strokes", "StrokeSegmenter")
        if cls is not None:
            try:
                return _Feeder(cls())
            except NotImplementedError:
                self._resolved["segmenter"] = None
                self.missing.add("segmenter")
        return _EdgeSegmenter()

    # recognition
    def progress(self, strokes: Sequence[Stroke], settings: Any = None) -> Progress:
        """Probable part per stroke, the count, what is missing (``settings``: ``[sketch]``)."""
        describe = self._stage("progress", "kiosk.sketch.progress", "describe_progress")
        if describe is not None:
            return _as_progress(describe(list(strokes), settings), len(strokes))
        count = min(len(strokes), TOTAL_PARTS)
        return Progress(parts=[None] * len(strokes), count=count, missing=list(PART_NAMES[count:]))

    def recognize(
        self, strokes: Sequence[Stroke], settings: Any = None, jump_line_factor: float = 1.0
    ) -> Character:
        """The recognised animal; raises NotInterpretable (or UnusableInput) with a sentence."""
        recognize = self._stage("recognize", "kiosk.sketch.recognize", "recognize")
        if recognize is None:
            raise NotInterpretable("Recognition is not available yet.", "recognition_unavailable")
        character: Character = recognize(list(strokes), settings, jump_line_factor)
        return character

    # doodles
    def interpret(
        self,
        doodle: Sequence[Stroke],
        character: Character,
        settings: DoodleSettings,
        surface: tuple[int, int] | None = None,
    ) -> list[Segment]:
        """The finished doodle's segments; raises NotInterpretable or UnusableInput."""
        interpret = self._stage("interpret", "kiosk.doodle.interpret", "interpret")
        if interpret is None:
            return _placeholder_segments(doodle, character)
        return list(interpret(list(doodle), character, settings, surface=surface))

    def interpret_partial(
        self,
        doodle: Sequence[Stroke],
        character: Character,
        settings: DoodleSettings,
        surface: tuple[int, int] | None = None,
    ) -> list[Segment]:
        """Segments of an unfinished doodle, for colouring it while it is drawn; never raises."""
        partial = self._stage("partial", "kiosk.doodle.interpret", "interpret_partial")
        if partial is not None:
            return list(partial(list(doodle), character, settings, surface=surface))
        try:
            return self.interpret(doodle, character, settings, surface)
        except MotionDoodlesError:
            return []

    # animation
    def animate(
        self, character: Character, segments: Sequence[Segment], fps: float, speed: float
    ) -> Animation:
        animate = self._stage("animate", "kiosk.animation", "animate")
        if animate is None:
            return _placeholder_animation(character, segments, fps, speed)
        animation: Animation = animate(character, list(segments), fps, speed)
        return animation

    def skin(self, character: Character) -> Any:
        """The drawing bound to its skeleton, for the renderer (``None`` without skinning)."""
        bind = self._stage("skinning", "kiosk.animation.skinning", "bind")
        return bind(character) if bind is not None else None

    def render_character(
        self,
        surface: pygame.Surface,
        character: Character,
        skin: Any,
        pose: Pose | None,
        stroke_width: float,
        view: tuple[float, tuple[float, float]] = (1.0, (0.0, 0.0)),
    ) -> None:
        """The drawing riding on ``pose`` (the rest pose when ``None``), seen through ``view``.

        ``view`` is ``(scale, offset)`` from :meth:`stage_view`.
        """
        render: Callable[..., Any] | None = self._stage(
            "render", "kiosk.app.render", "render_frame"
        )
        if render is not None and skin is not None and pose is not None:
            # The screens draw their own ground line; the paper-filled body hides the far legs.
            render(
                surface,
                character,
                skin,
                pose,
                width=stroke_width,
                ground_line=False,
                body_fill=PAPER,
                scale=view[0],
                offset=view[1],
            )
            return
        _render_placeholder(surface, character, pose, stroke_width)

    def stage_view(
        self,
        character: Character,
        skin: Any,
        animation: Animation | None,
        stage: tuple[int, int, int, int],
    ) -> tuple[float, tuple[float, float]]:
        """How to show ``animation`` so the animal stays on ``stage`` (identity if it does)."""
        view = self._stage("view", "kiosk.app.render", "stage_view")
        if view is None or skin is None or animation is None or not animation.frames:
            return 1.0, (0.0, 0.0)
        result: tuple[float, tuple[float, float]] = view(character, skin, animation, stage)
        return result

    # recordings
    def open_session(self, path: Path, device: str, surface: tuple[int, int]) -> SessionRecorder:
        writer = self._stage("session", "kiosk.files.session", "SessionWriter")
        if writer is not None:
            return _SessionAdapter(writer(path, {"name": device}, surface))
        return _JsonlSession(path, device, surface)


def _as_progress(value: Any, stroke_count: int) -> Progress:
    """``kiosk.sketch.progress.SketchProgress`` (labels, links, missing, hint) as a Progress."""
    if isinstance(value, Progress):
        return value
    labels = list(getattr(value, "labels", getattr(value, "parts", [None] * stroke_count)))
    parts: list[str | None] = [label if label in PART_NAMES else None for label in labels]
    annotations = [label is not None and label not in PART_NAMES for label in labels]
    count = int(getattr(value, "links", getattr(value, "count", sum(p is not None for p in parts))))
    character = getattr(value, "character", None)
    return Progress(
        parts=parts,
        count=min(count, TOTAL_PARTS),
        total=int(getattr(value, "total", TOTAL_PARTS)),
        missing=list(getattr(value, "missing", ())),
        hint=getattr(value, "hint", None),
        hint_code=getattr(value, "hint_code", None),
        annotations=annotations,
        character=character if isinstance(character, Character) else None,
    )


INK = (30, 30, 40)
PAPER = (250, 248, 240)


def _render_placeholder(
    surface: pygame.Surface, character: Character, pose: Pose | None, stroke_width: float
) -> None:
    """Strokes moved rigidly with the pose's root, and the skeleton over them."""
    offset = np.zeros(2)
    joints = character.joints
    if pose is not None:
        joints = pose.joints
        offset = pose.joints[JOINT_INDEX["root"]] - character.joint("root")
    for stroke in character.strokes:
        draw_stroke(surface, stroke.points + offset, stroke.pressure, INK, stroke_width)
    for parent, child in character.bones:
        a = joints[JOINT_INDEX[parent]]
        b = joints[JOINT_INDEX[child]]
        pygame.draw.line(surface, (220, 90, 40), (float(a[0]), float(a[1])), (b[0], b[1]), 2)
