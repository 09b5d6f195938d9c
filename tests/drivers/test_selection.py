"""Tests for discovery ordering and choosing."""

from __future__ import annotations

import pytest

from drivers.sample import PenSample
from drivers.selection import (
    DEFAULT_PREFERENCE,
    PointerSource,
    choose,
    discover,
    open_first,
    order_candidates,
)
from drivers.source import DeviceCandidate, PenSource


def candidate(kind: str, name: str, fails: bool = False) -> DeviceCandidate:
    def open_source() -> PenSource:
        if fails:
            raise OSError("busy")
        return PointerSource()

    return DeviceCandidate(kind=kind, name=name, path=f"/dev/{name}", open=open_source)


FOUND = [
    candidate("serial", "isdv4"),
    candidate("generic-hid", "ntrig"),
    candidate("evdev", "wacom-evdev"),
    candidate("profiled-hid", "intuos"),
    candidate("evdev", "second-evdev"),
]


def test_default_preference_orders_kinds_and_keeps_order_within_a_kind() -> None:
    found = discover(discoverers=[lambda: FOUND[:3], lambda: FOUND[3:]])
    assert [c.name for c in found] == [
        "intuos",
        "wacom-evdev",
        "second-evdev",
        "ntrig",
        "isdv4",
        "Mouse or touch screen",
    ]
    assert found[-1].kind == "mouse"
    assert DEFAULT_PREFERENCE[0] == "profiled-hid"


def test_custom_preference_excludes_unlisted_kinds_but_keeps_the_mouse() -> None:
    found = discover(("serial", "evdev"), discoverers=[lambda: FOUND])
    assert [c.kind for c in found] == ["serial", "evdev", "evdev", "mouse"]
    first_mouse = order_candidates([*FOUND, candidate("mouse", "m")], ("mouse", "serial"))
    assert [c.kind for c in first_mouse] == ["mouse", "serial"]


def test_unknown_kind_in_preference_is_refused() -> None:
    with pytest.raises(ValueError, match="tablet"):
        order_candidates(FOUND, ("tablet", "mouse"))


def test_a_failing_discoverer_does_not_hide_the_others() -> None:
    def broken() -> list[DeviceCandidate]:
        raise RuntimeError("hidapi exploded")

    found = discover(discoverers=[broken, lambda: [FOUND[2]]])
    assert [c.name for c in found] == ["wacom-evdev", "Mouse or touch screen"]


def test_choose_names_the_best_and_open_first_skips_failures() -> None:
    best = choose(FOUND)
    assert best is not None and best.name == "intuos"
    best_serial = choose(FOUND, ("serial", "evdev"))
    assert best_serial is not None and best_serial.name == "isdv4"
    assert choose([]) is None
    result = open_first([candidate("evdev", "busy", fails=True), candidate("serial", "ok")])
    assert result is not None and result[0].name == "ok"
    assert open_first([candidate("evdev", "busy", fails=True)]) is None


def test_mouse_factory_is_used_and_pointer_source_forwards() -> None:
    made: list[PointerSource] = []

    def mouse() -> PenSource:
        made.append(PointerSource())
        return made[-1]

    found = discover(discoverers=[], mouse=mouse)
    source = found[-1].open()
    assert source is made[0]
    received: list[PenSample] = []
    made[0].feed(PenSample(time=0.0, x=1.0, y=2.0))  # not started: dropped
    source.start(received.append)
    made[0].feed(PenSample(time=0.0, x=1.0, y=2.0))
    source.stop()
    made[0].feed(PenSample(time=0.0, x=3.0, y=4.0))
    assert [(s.x, s.y) for s in received] == [(1.0, 2.0)] and source.alive


def test_builtin_discoverers_run_without_devices() -> None:
    # No hidraw, no /dev/input, no serial ports here: only the mouse remains,
    # and nothing raises whether or not hidapi / evdev are installed.
    found = discover(serial_ports=["/dev/does-not-exist-motion-doodles"])
    assert found[-1].kind == "mouse"


def test_open_named_sources() -> None:
    from drivers.evdev_source import EvdevPenSource
    from drivers.mapping import mapping_factory
    from drivers.selection import open_named
    from drivers.serial.device import SerialPenSource
    from drivers.serial.isdv4 import Isdv4Query
    from tests.drivers.serial.fake_tablet import FakeIsdv4Tablet

    build = mapping_factory((640, 480))
    evdev = open_named("evdev:/dev/input/event4", build)
    assert isinstance(evdev, EvdevPenSource) and evdev.path == "/dev/input/event4"
    tablet = FakeIsdv4Tablet(Isdv4Query(1000, 800, 255, 0, 0, 1))
    try:
        serial_source = open_named(f"serial:{tablet.path}", build)
        assert isinstance(serial_source, SerialPenSource)
        assert serial_source.mapping.ranges.x_max == 1000
    finally:
        tablet.close()
    for bad in ("serial:/dev/does-not-exist-motion-doodles", "mouse", "hid:", "replay:x"):
        with pytest.raises(ValueError):
            open_named(bad, build)
