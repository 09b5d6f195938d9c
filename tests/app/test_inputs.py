"""open_input: the --input forms, and the mouse fallback when a driver or device is missing."""

from __future__ import annotations

import pytest

from drivers.queue import SampleQueue
from drivers.sample import PenSample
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


def test_every_device_form_is_watched_with_the_mouse_as_fallback() -> None:
    # The drivers are imported directly: no build quietly runs on the mouse alone.
    for spec in ("auto", "hid", "evdev:/dev/input/event9", "serial:/dev/ttyUSB0"):
        plan = open_input(spec, KioskConfig(), SIZE)
        assert [type(s) for s in plan.sources] == [inputs.WatchedInput]
        assert plan.pointer and plan.pointer_enabled()  # the mouse until a pen is in use


class FakeSource:
    name = "fake"

    def __init__(self) -> None:
        self.put: object = None

    def start(self, put: object) -> None:
        self.put = put

    def stop(self) -> None:
        self.put = None

    @property
    def alive(self) -> bool:
        return True


def test_evdev_path_runs_that_device_under_hot_plug(monkeypatch: pytest.MonkeyPatch) -> None:
    import drivers.selection

    wanted, other = FakeSource(), FakeSource()
    asked: list[tuple[object, ...]] = []

    def discover(preference: object, ports: object, **options: object) -> list[DeviceCandidate]:
        asked.append((preference, ports))
        return [
            DeviceCandidate("evdev", "Other Pen", "/dev/input/event4", open=lambda: other),
            DeviceCandidate("evdev", "Wacom Pen", "/dev/input/event5", open=lambda: wanted),
        ]

    monkeypatch.setattr(drivers.selection, "discover", discover)
    plan = open_input("evdev:/dev/input/event5", KioskConfig(), SIZE)
    queue = SampleQueue(16)
    plan.start(queue)
    try:
        assert asked[0][0] == ("evdev",)
        assert wanted.put is not None and other.put is None
        assert not plan.pointer_enabled()  # the tablet is in use: the mouse is not pen input
    finally:
        plan.stop()
    assert wanted.put is None


def test_no_device_means_the_mouse_feeds_the_queue(monkeypatch: pytest.MonkeyPatch) -> None:
    import drivers.selection

    monkeypatch.setattr(drivers.selection, "discover", lambda *a, **k: [])
    plan = open_input("serial:/dev/ttyUSB7", KioskConfig(), SIZE)
    queue = SampleQueue(16)
    plan.start(queue)
    try:
        assert plan.pointer and plan.pointer_enabled()
        assert plan.pointer_sink is not None
        plan.pointer_sink(PenSample(time=1.0, x=5, y=6, tip_down=True, pressure=1.0))
        assert [(s.x, s.y) for s in queue.drain()] == [(5, 6)]
    finally:
        plan.stop()


def test_replay_source_needs_an_existing_file(tmp_path: object) -> None:
    with pytest.raises(UnusableInput, match="no such file"):
        open_input("replay:/no/such/drawing.inkml", KioskConfig(), SIZE)


def test_evdev_by_id_link_finds_its_node_and_rescans_ask_only_for_better_kinds(
    monkeypatch: pytest.MonkeyPatch, tmp_path: object
) -> None:
    import os
    from pathlib import Path

    import drivers.selection

    node = Path(str(tmp_path)) / "event7"
    node.write_text("")
    link = Path(str(tmp_path)) / "usb-Wacom-event-stylus"
    os.symlink(node, link)
    asked: list[tuple[tuple[str, ...], tuple[str, ...]]] = []

    def discover(preference, ports, **kwargs):  # type: ignore[no-untyped-def]
        asked.append((tuple(preference), tuple(ports)))
        return [
            DeviceCandidate(kind="evdev", name="pen", path=str(node), open=lambda: None),  # type: ignore[arg-type,return-value]
            DeviceCandidate(kind="serial", name="isdv4", path="/dev/ttyS0", open=lambda: None),  # type: ignore[arg-type,return-value]
        ]

    monkeypatch.setattr(drivers.selection, "discover", discover)
    plan = open_input(f"evdev:{link}", KioskConfig(), SIZE)
    watched = plan.sources[0]
    found = watched._discover()
    assert [c.path for c in found] == [str(node)]
    assert asked[-1] == (("evdev",), ())
    # A rescan for kinds the evdev-only preference does not hold finds nothing.
    assert watched._discover_kinds(frozenset({"serial"})) == []


def test_a_named_evdev_node_that_does_not_look_like_a_pen_is_still_used(
    monkeypatch: pytest.MonkeyPatch, tmp_path: object
) -> None:
    from pathlib import Path

    import drivers.selection

    node = Path(str(tmp_path)) / "event3"
    node.write_text("")
    monkeypatch.setattr(drivers.selection, "discover", lambda *a, **k: [])
    plan = open_input(f"evdev:{node}", KioskConfig(), SIZE)
    found = plan.sources[0]._discover()
    assert len(found) == 1 and found[0].path == str(node) and found[0].detail == "named by --input"
