"""Structured log lines: one JSON object per record, tracebacks on the same line."""

from __future__ import annotations

import io
import json
import logging

from kiosk.logs import configure_logging


def test_one_line_per_record_with_exception_and_extra() -> None:
    stream = io.StringIO()
    handler = configure_logging(logging.INFO, stream, journal_prefix=False)
    log = logging.getLogger("kiosk.test")
    try:
        try:
            raise ValueError("bad\nthing")
        except ValueError:
            log.exception("controller failed", extra={"phase": "play", "visit": 7})
        log.info("plain %s", "message")
    finally:
        logging.getLogger().removeHandler(handler)
    lines = stream.getvalue().splitlines()
    assert len(lines) == 2
    first = json.loads(lines[0])
    assert first["level"] == "ERROR" and first["logger"] == "kiosk.test"
    assert first["message"] == "controller failed"
    assert first["phase"] == "play" and first["visit"] == 7
    assert first["error"].startswith("ValueError: bad")
    assert "Traceback" in first["traceback"]
    assert json.loads(lines[1])["message"] == "plain message"


def test_journal_priority_prefix() -> None:
    stream = io.StringIO()
    handler = configure_logging(logging.DEBUG, stream, journal_prefix=True)
    try:
        logging.getLogger("kiosk.test").error("oops")
        logging.getLogger("kiosk.test").info("fine")
    finally:
        logging.getLogger().removeHandler(handler)
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("<3>{") and lines[1].startswith("<6>{")
    assert json.loads(lines[0][3:])["message"] == "oops"
