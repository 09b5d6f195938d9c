"""Log records as one structured line each, for the journal (stdout/stderr under systemd).

Each record becomes one JSON object on one line: ``time`` (ISO 8601, UTC),
``level``, ``logger``, ``message``, any ``extra=`` fields, and for an
exception ``error`` (``Type: message``) and ``traceback`` (the frames as one
string with ``\\n`` escaped by JSON, so a traceback never spans lines). With
``journal_prefix`` each line starts with the syslog priority in angle
brackets (``<3>`` for errors), which journald reads as the priority.

Configures nothing on import; :func:`configure_logging` does it once at start.
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import sys
import traceback
from typing import Any, TextIO

__all__ = ["JournalFormatter", "configure_logging"]

#: Attributes every LogRecord has; anything else came in through ``extra=``.
_STANDARD = set(vars(logging.LogRecord("x", 0, "x", 0, "x", None, None))) | {
    "message",
    "asctime",
    "taskName",
}

#: Python levels to syslog priorities (journald's ``<N>`` prefix).
_PRIORITY = {
    logging.CRITICAL: 2,
    logging.ERROR: 3,
    logging.WARNING: 4,
    logging.INFO: 6,
    logging.DEBUG: 7,
}


def _jsonable(value: Any) -> Any:
    if isinstance(value, str | int | float | bool) or value is None:
        return value
    return repr(value)


class JournalFormatter(logging.Formatter):
    """One JSON object per record, on one line."""

    def __init__(self, journal_prefix: bool = False) -> None:
        super().__init__()
        self.journal_prefix = journal_prefix

    def format(self, record: logging.LogRecord) -> str:
        out: dict[str, Any] = {
            "time": _dt.datetime.fromtimestamp(record.created, _dt.UTC).isoformat(
                timespec="milliseconds"
            ),
            "level": record.levelname,
            "logger": record.name,
            "message": record.getMessage(),
        }
        for key, value in vars(record).items():
            if key not in _STANDARD and not key.startswith("_"):
                out[key] = _jsonable(value)
        if record.exc_info and record.exc_info[1] is not None:
            error = record.exc_info[1]
            out["error"] = f"{type(error).__name__}: {error}"
            out["traceback"] = "".join(traceback.format_exception(*record.exc_info)).rstrip()
        line = json.dumps(out, ensure_ascii=False)
        if self.journal_prefix:
            priority = _PRIORITY.get(record.levelno, 6 if record.levelno < 30 else 3)
            line = f"<{priority}>{line}"
        return line


def configure_logging(
    level: int | str = logging.INFO,
    stream: TextIO | None = None,
    journal_prefix: bool | None = None,
) -> logging.Handler:
    """Route the root logger to ``stream`` (stderr) as structured lines; returns the handler.

    ``journal_prefix`` defaults to whether ``$JOURNAL_STREAM`` is set (stderr
    connected to the journal). Replaces the handlers set up before.
    """
    import os

    if journal_prefix is None:
        journal_prefix = bool(os.environ.get("JOURNAL_STREAM"))
    handler = logging.StreamHandler(stream if stream is not None else sys.stderr)
    handler.setFormatter(JournalFormatter(journal_prefix=journal_prefix))
    root = logging.getLogger()
    for old in list(root.handlers):
        root.removeHandler(old)
    root.addHandler(handler)
    root.setLevel(level)
    return handler
