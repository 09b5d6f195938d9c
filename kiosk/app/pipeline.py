"""The kiosk's one door to the pure core: strokes, recognition, doodles, animation, recordings.

:class:`Stages` is what a visit calls, as a typed protocol; :class:`Pipeline`
is the real one and imports every stage directly (``kiosk.strokes``,
``kiosk.sketch``, ``kiosk.doodle``, ``kiosk.animation``,
``kiosk.files.session``). There is no fallback: a stage that is missing or
fails to import stops the kiosk at start, and CI with it. Tests hand the
visit a subclass of :class:`Pipeline` or any other object that satisfies
:class:`Stages`.

Errors a visitor can act on are :class:`~kiosk.errors.NotInterpretable`;
anything else raised here is a defect the visit logs and recovers from.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

from drivers.sample import PenSample
from kiosk import bodyplans
from kiosk.animation import animate
from kiosk.animation.body import BodyPlan
from kiosk.animation.model import Animation
from kiosk.animation.skinning import Skin, bind
from kiosk.doodle.interpret import PartialInterpretation, interpret, interpret_partial
from kiosk.doodle.model import DoodleSettings, Segment
from kiosk.files.session import SessionWriter
from kiosk.sketch.model import Character, RecognitionSettings
from kiosk.sketch.progress import SketchProgress, describe_progress
from kiosk.sketch.recognize import recognize
from kiosk.sketch.species import SpeciesGuess
from kiosk.strokes import Stroke, StrokeSegmenter

__all__ = ["Pipeline", "SessionRecorder", "Stages", "StrokeFeeder"]


class StrokeFeeder(Protocol):
    """Splits pen samples into strokes (:class:`kiosk.strokes.StrokeSegmenter`)."""

    def feed(self, sample: PenSample) -> Stroke | None: ...

    def flush(self) -> Stroke | None: ...

    def current_stroke(self) -> Stroke | None:
        """The stroke in progress (or awaiting its settled pen-up), or ``None``."""
        ...


class SessionRecorder(Protocol):
    """Writes a visit's samples and phase marks (:class:`kiosk.files.session.SessionWriter`)."""

    def sample(self, sample: PenSample) -> None: ...

    def phase(self, name: str, t: float | None = None) -> None: ...

    def close(self) -> None: ...


class Stages(Protocol):
    """Every stage a visit uses, typed; :class:`Pipeline` is the real implementation."""

    def make_segmenter(self) -> StrokeFeeder:
        """A fresh segmenter for one visit's pen samples."""
        ...

    def progress(
        self, strokes: Sequence[Stroke], settings: RecognitionSettings | None = None
    ) -> SketchProgress:
        """Probable part per stroke, the counter, what is missing, a hint."""
        ...

    def recognize(
        self,
        strokes: Sequence[Stroke],
        settings: RecognitionSettings | None = None,
        jump_line_factor: float = 1.0,
    ) -> Character:
        """The recognised animal; raises NotInterpretable (or UnusableInput) with a sentence."""
        ...

    def skin(self, character: Character) -> Skin:
        """The drawing bound to its skeleton, for the renderer."""
        ...

    def interpret(
        self,
        doodle: Sequence[Stroke],
        character: Character,
        settings: DoodleSettings,
        surface: tuple[int, int] | None = None,
    ) -> list[Segment]:
        """The finished doodle's segments; raises NotInterpretable or UnusableInput."""
        ...

    def interpret_partial(
        self,
        doodle: Sequence[Stroke],
        character: Character,
        settings: DoodleSettings,
        surface: tuple[int, int] | None = None,
    ) -> PartialInterpretation:
        """An unfinished doodle's reading (its segments colour it while it is drawn; whether
        the last one may still grow); never raises for the drawing."""
        ...

    def animate(
        self,
        character: Character,
        segments: Sequence[Segment],
        fps: float,
        speed: float,
        body: BodyPlan | None = None,
    ) -> Animation:
        """The animation of ``segments`` played by ``character`` moving as ``body``."""
        ...

    def species(self, character: Character) -> SpeciesGuess:
        """The species the drawing looks like (:mod:`kiosk.sketch.species`)."""
        ...

    def body_plan(self, choice: str, guess: SpeciesGuess | None) -> BodyPlan:
        """The body plan for a play-screen choice (:func:`kiosk.bodyplans.for_choice`)."""
        ...

    def open_session(self, path: Path, device: str, surface: tuple[int, int]) -> SessionRecorder:
        """A recording of the visit at ``path``."""
        ...


class Pipeline:
    """The real stages behind :class:`Stages`."""

    def make_segmenter(self) -> StrokeFeeder:
        return StrokeSegmenter()

    def progress(
        self, strokes: Sequence[Stroke], settings: RecognitionSettings | None = None
    ) -> SketchProgress:
        return describe_progress(list(strokes), settings)

    def recognize(
        self,
        strokes: Sequence[Stroke],
        settings: RecognitionSettings | None = None,
        jump_line_factor: float = 1.0,
    ) -> Character:
        return recognize(list(strokes), settings, jump_line_factor)

    def skin(self, character: Character) -> Skin:
        return bind(character)

    def interpret(
        self,
        doodle: Sequence[Stroke],
        character: Character,
        settings: DoodleSettings,
        surface: tuple[int, int] | None = None,
    ) -> list[Segment]:
        return interpret(list(doodle), character, settings, surface=surface)

    def interpret_partial(
        self,
        doodle: Sequence[Stroke],
        character: Character,
        settings: DoodleSettings,
        surface: tuple[int, int] | None = None,
    ) -> PartialInterpretation:
        return interpret_partial(list(doodle), character, settings, surface=surface)

    def animate(
        self,
        character: Character,
        segments: Sequence[Segment],
        fps: float,
        speed: float,
        body: BodyPlan | None = None,
    ) -> Animation:
        return animate(character, list(segments), fps, speed, body=body)

    def species(self, character: Character) -> SpeciesGuess:
        return bodyplans.guess(character)

    def body_plan(self, choice: str, guess: SpeciesGuess | None) -> BodyPlan:
        return bodyplans.for_choice(choice, guess)

    def open_session(self, path: Path, device: str, surface: tuple[int, int]) -> SessionRecorder:
        return SessionWriter(path, {"name": device}, surface)
