"""The two kinds of failure a user can be told about, and their exit codes.

``UnusableInput`` (exit 2): a file that is missing, unreadable or malformed,
bad arguments, no strokes, NaN coordinates, a configuration error.
``NotInterpretable`` (exit 3): the drawing was read but is not a quadruped (or
not a motion) the system can interpret; it carries a :class:`~kiosk.reasons.Reason`
(a stable machine-readable ``code`` and its values, which the kiosk translates)
and, as its message, the reason's English sentence a visitor could act on.

Both carry a one-line message; the CLI prints it and never a traceback.
"""

from __future__ import annotations

from kiosk.reasons import Reason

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

    ``reason`` says why as data; ``code`` (its code) is a short stable
    identifier such as ``"too_few_parts"`` or ``"not_standing"``, for
    ``--json`` output, and ``message`` its English sentence. The core raises
    it with a :class:`~kiosk.reasons.Reason`; ``NotInterpretable(message, code)``
    (a sentence of one's own, no values) serves stand-in stages in tests.
    """

    exit_code = 3

    def __init__(self, reason: Reason | str, code: str | None = None) -> None:
        if isinstance(reason, Reason):
            if code is not None and code != reason.code:
                raise ValueError(f"code {code!r} is not the reason's {reason.code!r}")
            self.reason = reason
            message = reason.english
        else:
            if code is None:
                raise TypeError("NotInterpretable(message, code) needs the code")
            self.reason = Reason(code)
            message = reason
        super().__init__(message)
        self.code = self.reason.code

    def __reduce__(self) -> tuple[type[NotInterpretable], tuple[Reason | str, ...]]:
        # Across processes (batch workers): the reason, or the stand-in's sentence and code.
        if self.message == self.reason.english:
            return (type(self), (self.reason,))
        return (type(self), (self.message, self.code))
