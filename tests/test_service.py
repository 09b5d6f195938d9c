"""sd_notify against a datagram socket the test opens, watchdog pacing, and the no-op case."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest

from kiosk.service import Notifier


@pytest.fixture
def listener(tmp_path: Path) -> Iterator[tuple[socket.socket, str]]:
    path = tmp_path / "notify.sock"
    server = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    server.bind(str(path))
    server.settimeout(2.0)
    yield server, str(path)
    server.close()


def received(server: socket.socket) -> list[str]:
    out = []
    server.setblocking(False)
    try:
        while True:
            out.append(server.recv(4096).decode())
    except BlockingIOError:
        pass
    server.settimeout(2.0)
    return out


def test_ready_is_sent_once(listener: tuple[socket.socket, str]) -> None:
    server, path = listener
    notifier = Notifier.from_environment({"NOTIFY_SOCKET": path})
    assert notifier.enabled
    notifier.ready()
    notifier.ready()
    notifier.status("attract\nmode")
    notifier.stopping()
    assert received(server) == ["READY=1", "STATUS=attract mode", "STOPPING=1"]
    notifier.close()


def test_watchdog_pings_at_half_the_interval(listener: tuple[socket.socket, str]) -> None:
    server, path = listener
    env = {"NOTIFY_SOCKET": path, "WATCHDOG_USEC": "2000000", "WATCHDOG_PID": str(os.getpid())}
    notifier = Notifier.from_environment(env)
    assert notifier.watchdog_interval == 2.0
    sent = [notifier.watchdog(t / 10) for t in range(0, 35)]  # 0.0 .. 3.4 s
    # Pings at 0.0, 1.0, 2.0, 3.0: never more than half the interval apart.
    assert [i / 10 for i, s in enumerate(sent) if s] == [0.0, 1.0, 2.0, 3.0]
    assert received(server) == ["WATCHDOG=1"] * 4


def test_watchdog_for_another_pid_is_not_ours(listener: tuple[socket.socket, str]) -> None:
    _, path = listener
    env = {"NOTIFY_SOCKET": path, "WATCHDOG_USEC": "2000000", "WATCHDOG_PID": "1"}
    notifier = Notifier.from_environment(env)
    assert notifier.watchdog_interval is None
    assert not notifier.watchdog(0.0)


@pytest.mark.skipif(not hasattr(socket, "AF_UNIX"), reason="Unix sockets only")
def test_abstract_namespace_socket() -> None:
    name = f"motion-doodles-test-{uuid.uuid4().hex}"
    server = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    try:
        server.bind("\0" + name)
    except OSError:
        pytest.skip("no abstract namespace here")
    server.settimeout(2.0)
    try:
        notifier = Notifier.from_environment({"NOTIFY_SOCKET": "@" + name})
        notifier.ready()
        assert server.recv(100) == b"READY=1"
    finally:
        server.close()


def test_without_socket_nothing_happens() -> None:
    notifier = Notifier.from_environment({})
    assert not notifier.enabled
    notifier.ready()
    assert not notifier.watchdog(0.0)
    assert not notifier.send("READY=1")


def test_a_vanished_socket_is_not_fatal(tmp_path: Path) -> None:
    notifier = Notifier(str(tmp_path / "gone.sock"), 1.0)
    assert not notifier.send("READY=1")
    assert not notifier.watchdog(0.0)


SYSTEMD = Path(__file__).resolve().parents[1] / "systemd"


def unit_directives(name: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for line in (SYSTEMD / name).read_text().splitlines():
        line = line.strip()
        if line and not line.startswith(("#", "[")) and "=" in line:
            key, value = line.split("=", 1)
            out.setdefault(key, []).append(value)
    return out


@pytest.mark.parametrize("name", ["motion-doodles.service", "motion-doodles-cage.service"])
def test_unit_has_the_required_directives(name: str) -> None:
    unit = unit_directives(name)
    for key, value in {
        "Type": "notify",
        "Restart": "always",
        "ProtectSystem": "strict",
        "ProtectHome": "yes",
        "PrivateTmp": "yes",
        "NoNewPrivileges": "yes",
        "PrivateNetwork": "yes",
        "StateDirectory": "motion-doodles",
    }.items():
        assert unit.get(key) == [value], key
    assert int(unit["WatchdogSec"][0]) > 0
    assert "StartLimitIntervalSec" in unit and "StartLimitBurst" in unit
    assert {"input", "dialout"} <= set(unit["SupplementaryGroups"][0].split())
    assert "User" in unit or unit.get("DynamicUser") == ["yes"]
    assert any(v.startswith("SDL_VIDEODRIVER=") for v in unit["Environment"])


def test_udev_rules_cover_the_supported_tablets() -> None:
    rules = (SYSTEMD / "70-motion-doodles.rules").read_text()
    for vendor in ("056a", "256c", "5543", "28bd", "1b96"):
        assert f'SUBSYSTEM=="hidraw", ATTRS{{idVendor}}=="{vendor}"' in rules
    assert 'SUBSYSTEM=="tty"' in rules and 'GROUP="dialout"' in rules
    for line in rules.splitlines():
        if line and not line.startswith("#"):
            assert line.count('"') % 2 == 0, line


@pytest.mark.skipif(shutil.which("systemd-analyze") is None, reason="no systemd-analyze")
@pytest.mark.parametrize("name", ["motion-doodles.service", "motion-doodles-cage.service"])
def test_systemd_analyze_verify(name: str) -> None:
    result = subprocess.run(
        ["systemd-analyze", "verify", str(SYSTEMD / name)], capture_output=True, text=True
    )
    problems = [
        line
        for line in (result.stdout + result.stderr).splitlines()
        # The program is not installed here; everything else must be clean.
        if line.strip() and "is not executable" not in line and "No such file" not in line
    ]
    assert problems == []
