"""``motion-doodles devices``: listing, JSON shape, which device would be used."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from drivers.serial.isdv4 import Isdv4Query
from drivers.source import DeviceCandidate
from kiosk.cli import main
from kiosk.cli.devices import selected_device
from kiosk.config import SYSTEM_CONFIG
from tests.drivers.serial.fake_tablet import FakeIsdv4Tablet

pytestmark = pytest.mark.skipif(SYSTEM_CONFIG.is_file(), reason="a system configuration exists")


def candidate(kind: str, path: str) -> DeviceCandidate:
    return DeviceCandidate(kind=kind, name=path.rsplit("/", 1)[-1], path=path, open=object)


CANDIDATES = [
    candidate("evdev", "/dev/input/event5"),
    candidate("generic-hid", "/dev/hidraw1"),
    candidate("serial", "/dev/ttyS0"),
    candidate("mouse", "pointer"),
]


def test_selected_device_follows_input_source() -> None:
    assert selected_device("auto", CANDIDATES)[0]["path"] == "/dev/input/event5"  # type: ignore[index]
    assert selected_device("mouse", CANDIDATES)[0]["kind"] == "mouse"  # type: ignore[index]
    assert selected_device("hid", CANDIDATES)[0]["path"] == "/dev/hidraw1"  # type: ignore[index]
    chosen, sentence = selected_device("serial:/dev/ttyS0", CANDIDATES)
    assert chosen is not None and chosen["kind"] == "serial" and "ttyS0" in sentence
    missing, sentence = selected_device("evdev:/dev/input/event9", CANDIDATES)
    assert missing is not None and "not found" in sentence
    assert selected_device("hid", CANDIDATES[:1])[0] is None
    replay, _ = selected_device("replay:cat.inkml", CANDIDATES)
    assert replay is not None and replay["kind"] == "replay"


def test_json_lists_a_serial_tablet_and_the_mouse(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    tablet = FakeIsdv4Tablet(
        Isdv4Query(
            x_max=24000, y_max=18000, pressure_max=255, tilt_x_max=0, tilt_y_max=0, version=1
        )
    )
    try:
        config = tmp_path / "kiosk.toml"
        config.write_text(f'[input]\nsource = "auto"\nserial_ports = ["{tablet.path}"]\n')
        assert main(["devices", "--config", str(config), "--json"]) == 0
    finally:
        tablet.close()
    report = json.loads(capsys.readouterr().out)
    kinds = [device["kind"] for device in report["devices"]]
    assert kinds[-1] == "mouse" and "serial" in kinds
    assert report["source"] == "auto"
    assert report["selected"] == report["devices"][0]
    # With no HID or evdev tablet attached, the serial tablet is the best there is.
    if kinds[0] == "serial":
        assert report["selected"]["path"] == tablet.path
        assert "24000 x 18000" in report["selected"]["detail"]


def test_text_output_and_bad_preference() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "kiosk", "devices", "--preference", "mouse"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].split() == ["KIND", "NAME", "PATH", "DETAIL"]
    assert lines[1].startswith("mouse")
    assert lines[-1] == "Would use Mouse or touch screen (mouse, pointer)."
    bad = subprocess.run(
        [sys.executable, "-m", "kiosk", "devices", "--preference", "tablets"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert "tablets" in bad.stderr


def test_the_output_says_where_it_looked(capsys: pytest.CaptureFixture[str]) -> None:
    """On a machine with only a mouse, the user learns what was searched and what was not."""
    assert main(["devices", "--preference", "evdev,mouse"]) == 0
    lines = capsys.readouterr().out.splitlines()
    (line,) = [line for line in lines if line.startswith("Searched: ")]
    assert "HID tablets: not in the preference" in line
    assert "serial: not in the preference" in line
    assert main(["devices", "--json", "--serial-port", "/dev/ttyQA-missing"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert "serial ports /dev/ttyQA-missing" in report["searched"]
    assert any(note.startswith("HID tablets") for note in report["searched"])


def test_a_missing_driver_package_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    import kiosk.cli.devices as devices

    monkeypatch.setattr(devices, "_installed", lambda module: module != "evdev")
    notes = devices.searched(("profiled-hid", "evdev", "serial", "mouse"), (), "hidraw")
    assert notes == [
        "HID tablets (hidraw backend)",
        "evdev tablets: not searched (python-evdev is not installed)",
        "serial: no port configured (input.serial_ports or --serial-port PORT)",
    ]
