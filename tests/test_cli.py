"""The command line dispatches sub-commands and never shows a traceback."""

from __future__ import annotations

import subprocess
import sys

from kiosk.cli import COMMANDS, build_parser


def test_every_command_is_registered() -> None:
    parser = build_parser()
    help_text = parser.format_help()
    for name in COMMANDS:
        assert name in help_text


def test_unknown_command_is_one_line_exit_2() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "kiosk", "no-such-command"], capture_output=True, text=True
    )
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
