"""open_input: the --input forms, and the mouse fallback when a driver or device is missing."""

from __future__ import annotations

import sys
import types

import pytest

from drivers.source import DeviceCandidate
from kiosk.app import inputs
from kiosk.app.inputs import open_input, parse_source
from kiosk.config import KioskConfig
from kiosk.errors import UnusableInput

SIZE = (640, 480)


@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        ("auto", ("auto", "")),
        ("MOUSE", ("mouse", "")),
        ("evdev:/dev/input/event5", ("evdev", "/dev/input/event5")),
        ("serial:/dev/ttyS0", ("serial", "/dev/ttyS0")),
        ("replay:C:/drawings/cat.inkml", ("replay", "C:/drawings/cat.inkml")),
    ],
)
def test_parse_source(spec: str, expected: tuple[str, str]) -> None:
    assert parse_source(spec) == expected


@pytest.mark.parametrize("spec", ["tablet", "evdev", "serial:", "mouse:1", "replay"])
def test_bad_source_is_unusable_input(spec: str) -> None:
    with pytest.raises(UnusableInput, match="--input"):
        parse_source(spec)


def test_mouse_is_pointer_only() -> None:
    plan = open_input("mouse", KioskConfig(), SIZE)
    assert plan.pointer and plan.pointer_enabled() and plan.sources == []


def test_missing_drivers_fall_back_to_the_mouse(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(inputs, "_optional", lambda module: None)
    for spec in ("auto", "hid", "evdev:/dev/input/event9", "serial:/dev/ttyUSB0"):
        plan = open_input(spec, KioskConfig(), SIZE)
        assert plan.description == "mouse" and plan.pointer


class FakeSource:
    name = "fake"
    started = False

    def start(self, put: object) -> None:
        self.started = True

    def stop(self) -> None:
        pass

    @property
    def alive(self) -> bool:
        return True


def test_evdev_path_opens_the_discovered_candidate(monkeypatch: pytest.MonkeyPatch) -> None:
    source = FakeSource()
    selection = types.ModuleType("drivers.selection")
    candidates = [
        DeviceCandidate("serial", "ISDV4", "/dev/ttyS0", open=FakeSource),
        DeviceCandidate("evdev", "Wacom Pen", "/dev/input/event5", open=lambda: source),
    ]
    selection.discover = lambda config: candidates  # type: ignore[attr-defined]
    selection.choose = lambda found, preference: found[0]  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "drivers.selection", selection)
    plan = open_input("evdev:/dev/input/event5", KioskConfig(), SIZE)
    assert plan.sources == [source] and not plan.pointer
    plan_auto = open_input("auto", KioskConfig(), SIZE)
    assert plan_auto.description.startswith("serial ISDV4")
    missing = open_input("evdev:/dev/input/event7", KioskConfig(), SIZE)
    assert missing.description == "mouse"


def test_replay_source_needs_an_existing_file(tmp_path: object) -> None:
    with pytest.raises(UnusableInput, match="no such file"):
        open_input("replay:/no/such/drawing.inkml", KioskConfig(), SIZE)
