"""``motion-doodles run`` and ``replay`` from the shell: clean stops, exit codes, saved frames."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

ENVIRONMENT = {**os.environ, "SDL_VIDEODRIVER": "dummy", "SDL_AUDIODRIVER": "dummy"}


def motion_doodles(*args: str, **options: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "kiosk", *args],
        capture_output=True,
        text=True,
        env=options.pop("env", ENVIRONMENT),  # type: ignore[arg-type]
        timeout=120,
        **options,  # type: ignore[call-overload]
    )


def test_run_headless_stops_after_exit_after_and_saves_frames(tmp_path: Path) -> None:
    config = tmp_path / "small.toml"
    config.write_text("[display]\nwidth = 320\nheight = 240\n")
    result = motion_doodles(
        "run",
        "--headless",
        "--input",
        "mouse",
        "--config",
        str(config),
        "--exit-after",
        "0.5",
        "--frames-out",
        str(tmp_path / "frames"),
        "--stats",
    )
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    assert "stopped: exit-after" in result.stdout
    frames = sorted((tmp_path / "frames").glob("frame_*.png"))
    assert frames and frames[0].name == "frame_000001.png"


@pytest.mark.parametrize(
    "arguments",
    [
        ["run", "--headless", "--input", "bluetooth"],
        ["run", "--headless", "--input", "evdev"],
        ["run", "--headless", "--exit-after", "-1"],
        ["replay", "/no/such/cat.inkml", "--headless"],
        ["replay", "cat.inkml", "--speed", "0"],
    ],
)
def test_bad_arguments_are_one_line_and_exit_2(arguments: list[str]) -> None:
    result = motion_doodles(*arguments)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_sigterm_stops_the_kiosk_cleanly(tmp_path: Path) -> None:
    notify = tmp_path / "notify"
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    listener.bind(str(notify))
    listener.settimeout(60)
    environment = {**ENVIRONMENT, "NOTIFY_SOCKET": str(notify), "WATCHDOG_USEC": "200000"}
    config = tmp_path / "small.toml"
    config.write_text("[display]\nwidth = 320\nheight = 240\n")
    process = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "kiosk",
            "run",
            "--headless",
            "--input",
            "mouse",
            "--config",
            str(config),
            "--exit-after",
            "60",
        ],
        env=environment,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        messages: list[str] = []
        while "READY=1" not in messages:
            messages.append(listener.recv(256).decode())
        while "WATCHDOG=1" not in messages:  # the main loop pings the watchdog
            messages.append(listener.recv(256).decode())
        process.send_signal(signal.SIGTERM)
        started = time.monotonic()
        _, stderr = process.communicate(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
        listener.close()
    assert process.returncode == 0, stderr
    assert time.monotonic() - started < 30
    assert "Traceback" not in stderr
