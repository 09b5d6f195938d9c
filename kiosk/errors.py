"""The two kinds of failure a user can be told about, and their exit codes.

``UnusableInput`` (exit 2): a file that is missing, unreadable or malformed,
bad arguments, no strokes, NaN coordinates, a configuration error.
``NotInterpretable`` (exit 3): the drawing was read but is not a quadruped (or
not a motion) the system can interpret; its message is one sentence a visitor
could act on and its ``code`` a stable machine-readable name.

Both carry a one-line message; the CLI prints it and never a traceback.
"""

from __future__ import annotations

__all__ = ["MotionDoodlesError", "NotInterpretable", "UnusableInput"]


class MotionDoodlesError(Exception):
    """Base of the errors that are reported to the user as one line."""

    exit_code = 1

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message

    def __str__(self) -> str:
        return self.message


class UnusableInput(MotionDoodlesError):
    """Input or arguments that cannot be used at all (exit code 2)."""

    exit_code = 2


class NotInterpretable(MotionDoodlesError):
    """A drawing that was read but has no consistent reading (exit code 3).

    ``code`` is a short stable identifier such as ``"too_few_parts"`` or
    ``"not_standing"``, for ``--json`` output and for translated messages.
    """

    exit_code = 3

    def __init__(self, message: str, code: str) -> None:
        super().__init__(message)
        self.code = code
