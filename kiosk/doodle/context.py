"""The measures a doodle is read against: ground line, jump line, standing height, torso length.

:class:`DoodleContext` turns the character's few numbers and the
:class:`~kiosk.doodle.model.DoodleSettings` factors into pixel thresholds,
so that the parser and the controllers never repeat the arithmetic of
``docs/contract.md``. Pure; no drawing, no files.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from kiosk.doodle.model import DoodleSettings
from kiosk.errors import UnusableInput

__all__ = ["DoodleContext", "GroundedCharacter"]


class GroundedCharacter(Protocol):
    """What the doodle parser needs of a :class:`~kiosk.sketch.model.Character`."""

    @property
    def ground_y(self) -> float: ...

    @property
    def standing_height(self) -> float: ...

    @property
    def torso_length(self) -> float: ...

    @property
    def direction(self) -> float: ...


@dataclass(frozen=True)
class DoodleContext:
    """Pixel thresholds of the contract's doodle geometry for one character.

    ``facing`` is +1.0 or -1.0, the character's own direction, which segments
    that do not move across (stand, sit, a jump in place) keep when nothing
    drawn before them says otherwise.
    """

    ground_y: float
    standing_height: float
    torso_length: float
    facing: float
    settings: DoodleSettings

    @classmethod
    def from_character(
        cls, character: GroundedCharacter, settings: DoodleSettings | None = None
    ) -> DoodleContext:
        settings = settings if settings is not None else DoodleSettings()
        values = (character.ground_y, character.standing_height, character.torso_length)
        if not all(v == v and abs(v) != float("inf") for v in values):
            raise UnusableInput("the character's ground line or size is not a number")
        if character.standing_height <= 0 or character.torso_length <= 0:
            raise UnusableInput("the character has no standing height or torso length")
        return cls(
            ground_y=float(character.ground_y),
            standing_height=float(character.standing_height),
            torso_length=float(character.torso_length),
            facing=1.0 if character.direction >= 0 else -1.0,
            settings=settings,
        )

    @property
    def jump_height(self) -> float:
        """Height of the jump line above the ground line, pixels."""
        return self.settings.jump_line_factor * self.standing_height

    @property
    def jump_line_y(self) -> float:
        return self.ground_y - self.jump_height

    @property
    def ground_band(self) -> float:
        """A point this many pixels (or fewer) above the ground line touches the ground."""
        return self.settings.ground_tolerance * self.standing_height

    @property
    def arc_min_height(self) -> float:
        return self.settings.arc_min_height * self.standing_height

    @property
    def min_travel(self) -> float:
        return self.settings.min_travel * self.standing_height

    @property
    def still_spread(self) -> float:
        """Largest spread (bounding-box diagonal) of the pen held still, pixels."""
        return self.settings.stand_tolerance * self.standing_height

    @property
    def gallop_stride(self) -> float:
        """Ground touches at least this many pixels apart are a gallop."""
        return self.settings.gallop_spacing * self.torso_length
