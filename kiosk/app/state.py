"""What a visit is in, and the frozen view of it that the screens draw.

:class:`Phase` is the visit's state (attract, draw, decorate, motion, play);
:class:`PenTarget` what a pen-down started (ink, a button, the quit corner,
nothing). :class:`VisitView` is a read-only snapshot of everything a screen
shows, built by :meth:`kiosk.app.visit.KioskApp.view` for each frame: the
screens (``kiosk.app.screens``) read it and nothing else, so they cannot
change the visit and need not know :class:`~kiosk.app.visit.KioskApp`.

:func:`same_frame` tells when two views give the same pixels, so a screen
waiting for the pen need not be drawn again.

This module imports no other module of ``kiosk.app`` that imports it back:
``visit`` and ``screens`` both depend on it, never the other way.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from enum import Enum

from kiosk.animation.model import Animation, Pose
from kiosk.animation.skinning import Skin
from kiosk.app.layout import Layout
from kiosk.app.texts import Texts
from kiosk.app.widgets import Button
from kiosk.config import KioskConfig
from kiosk.doodle.model import Segment
from kiosk.gallery import Gallery
from kiosk.sketch.model import Character
from kiosk.sketch.progress import SketchProgress
from kiosk.strokes import Stroke

__all__ = ["KeypadView", "PenTarget", "Phase", "StageView", "VisitView", "same_frame"]


class Phase(Enum):
    """The screen a visit is on."""

    ATTRACT = "attract"
    DRAW = "draw"
    DECORATE = "decorate"
    MOTION = "motion"
    PLAY = "play"


class PenTarget(Enum):
    """What the stroke in progress is: where the pen went down decides, until it lifts."""

    #: Ink on the canvas (the drawing or the doodle).
    CANVAS = "canvas"
    #: Ink whose pen-up the segmenter has not settled yet (a chattering tip may continue it).
    CANVAS_UP = "canvas-up"
    #: A tap in the hidden quit corner.
    CORNER = "corner"
    #: A press of a button (its name is kept beside the target).
    BUTTON = "button"
    #: Nothing: the touch only dismissed something (the countdown, the keypad's taps).
    SWALLOW = "swallow"


#: ``(scale, (dx, dy))``: drawing coordinates to the screen, ``screen = drawing * scale + d``.
StageView = tuple[float, tuple[float, float]]


@dataclass(frozen=True)
class KeypadView:
    """The PIN keypad on screen: how many digits are typed, and a message (wrong PIN)."""

    entered: int
    message: str | None


@dataclass(frozen=True)
class VisitView:
    """Everything the screens draw for one frame; a snapshot, never changed.

    Times are the loop's simulated seconds. ``live`` is the stroke being drawn
    as ``(x, y, pressure, time)`` rows; ``ink_version`` changes whenever the
    finished strokes on screen change (the painter's cached ink layer follows
    it); ``stage`` is how the animation is placed on the stage; ``countdown``
    the seconds left before the idle reset while its warning shows.
    """

    phase: Phase
    now: float
    attract_since: float
    config: KioskConfig
    layout: Layout
    texts: Texts
    buttons: tuple[Button, ...]
    pressed: str | None
    strokes: tuple[Stroke, ...]
    progress: SketchProgress
    character: Character | None
    skin: Skin | None
    hint: str | None
    doodle: tuple[Stroke, ...]
    segments: tuple[Segment, ...]
    partial_segments: tuple[Segment, ...]
    live: tuple[tuple[float, float, float, float], ...]
    playing_soon: bool
    animation: Animation | None
    pose: Pose | None
    stage: StageView
    ink_version: int
    notice: str | None
    message: str | None
    countdown: float | None
    keypad: KeypadView | None
    gallery: Gallery | None
    show_gallery: bool
    #: What the play screen says about the animal: the guess and how it moves.
    species_text: str | None = None


#: The fields no screen but attract's reads (attract animates with them).
_CLOCK_FIELDS = frozenset({"now", "attract_since"})
#: Small immutable values compared by value; everything else by identity.
_BY_VALUE = (str, int, float, Enum, Button, KeypadView)


def same_frame(a: VisitView, b: VisitView) -> bool:
    """True when ``a`` and ``b`` draw the same frame (so ``b`` need not be drawn again).

    Conservative: attract mode animates with the clock, so two attract views
    are never the same; otherwise every field but the clock must match, the
    small values by value and the rest (strokes, the character, the pose, the
    texts...) by identity, as the visit replaces them rather than changing them.
    A pose is a new object every frame of an animation, so playing always draws.
    """
    if a.phase is Phase.ATTRACT or b.phase is Phase.ATTRACT:
        return False
    return all(
        _same(getattr(a, field.name), getattr(b, field.name))
        for field in fields(VisitView)
        if field.name not in _CLOCK_FIELDS
    )


def _same(a: object, b: object) -> bool:
    if a is b:
        return True
    if type(a) is not type(b):
        return False
    if isinstance(a, tuple):
        assert isinstance(b, tuple)
        return len(a) == len(b) and all(map(_same, a, b))
    return isinstance(a, _BY_VALUE) and a == b
