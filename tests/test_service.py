"""sd_notify against a datagram socket the test opens, watchdog pacing, and the no-op case."""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest

from drivers.udev_rules import main as udev_main
from drivers.udev_rules import render_rules, serial_rule, tablet_ids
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
    groups = set(unit.get("SupplementaryGroups", [""])[0].split()) | set(unit.get("Group", []))
    # The kiosk's own group owns the pen nodes; "input" would read every keyboard.
    assert "motion-doodles" in groups and "input" not in groups and "dialout" not in groups
    assert unit["DevicePolicy"] == ["closed"]
    assert unit["CapabilityBoundingSet"] == [""]
    assert "@system-service" in unit["SystemCallFilter"]
    assert "MemoryMax" in unit and "TasksMax" in unit
    assert "User" in unit or unit.get("DynamicUser") == ["yes"]
    assert any(v.startswith("SDL_VIDEODRIVER=") for v in unit["Environment"])


def test_udev_rules_are_the_generated_ones_for_the_known_tablets() -> None:
    """The committed rules are ``python -m drivers.udev_rules``'s output: regenerate them."""
    rules = (SYSTEMD / "70-motion-doodles.rules").read_text()
    assert rules == render_rules(tablet_ids()), "run: python -m drivers.udev_rules -o " + str(
        SYSTEMD / "70-motion-doodles.rules"
    )
    for vendor, product, _ in tablet_ids():
        assert f'ATTRS{{idVendor}}=="{vendor:04x}", ATTRS{{idProduct}}=="{product:04x}"' in rules
    for line in rules.splitlines():
        if line and not line.startswith("#"):
            assert line.count('"') % 2 == 0, line
            assert 'GROUP="motion-doodles"' in line and 'GROUP="input"' not in line
            # Never a whole vendor, never every USB-serial adapter.
            assert ("idVendor" not in line) or ("idProduct" in line), line
            assert "ttyUSB[" not in line and "ttyACM[" not in line, line
    assert 'SUBSYSTEM=="tty"' in rules


def test_configured_serial_ports_get_a_rule_each(tmp_path: Path) -> None:
    config = tmp_path / "config.toml"
    config.write_text('[input]\nserial_ports = ["/dev/ttyUSB3", "/dev/serial/by-id/usb-W-if00"]\n')
    out = tmp_path / "rules"
    assert udev_main(["--config", str(config), "-o", str(out)]) == 0
    text = out.read_text()
    assert 'KERNEL=="ttyUSB3", GROUP="motion-doodles"' in text
    assert 'SYMLINK=="serial/by-id/usb-W-if00", GROUP="motion-doodles"' in text
    with pytest.raises(ValueError):
        serial_rule('/dev/tty"; RUN+="/bin/sh')
    config.write_text('[input]\nserial_ports = ["COM3"]\n')
    assert udev_main(["--config", str(config), "-o", str(out)]) == 2


def test_sysusers_declares_the_kiosk_group() -> None:
    lines = (SYSTEMD / "motion-doodles.sysusers").read_text().splitlines()
    assert "g motion-doodles -" in lines


#: What ``systemd-analyze security --offline=yes`` may rate each unit at most (issue 14).
EXPOSURE_LIMITS = {"motion-doodles.service": 3.0, "motion-doodles-cage.service": 4.5}


@pytest.mark.skipif(shutil.which("systemd-analyze") is None, reason="no systemd-analyze")
@pytest.mark.parametrize("name", sorted(EXPOSURE_LIMITS))
def test_systemd_analyze_security_rates_the_unit_low(name: str) -> None:
    result = subprocess.run(
        ["systemd-analyze", "security", "--offline=yes", "--no-pager", str(SYSTEMD / name)],
        capture_output=True,
        text=True,
    )
    match = re.search(r"Overall exposure level for \S+: (\d+\.\d+)", result.stdout)
    if match is None and "--offline" in result.stderr:
        pytest.skip("this systemd-analyze has no --offline")
    assert match is not None, result.stdout[-500:] + result.stderr[-500:]
    assert float(match.group(1)) <= EXPOSURE_LIMITS[name], result.stdout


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
