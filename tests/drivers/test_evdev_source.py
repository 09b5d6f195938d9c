"""Tests for the evdev source and discovery, with stand-ins for python-evdev's InputDevice."""

from __future__ import annotations

import errno
import os
import threading
from types import SimpleNamespace
from typing import Any

import pytest

from drivers.evdev_decode import (
    ABS_PRESSURE,
    ABS_X,
    ABS_Y,
    BTN_STYLUS,
    BTN_TOOL_PEN,
    BTN_TOUCH,
    EV_ABS,
    EV_KEY,
    EV_SYN,
    SYN_DROPPED,
    SYN_REPORT,
)
from drivers.evdev_source import EvdevPenSource, discover_evdev, is_pen_device
from drivers.mapping import mapping_factory
from drivers.sample import PenSample
from tests.drivers.serial.fake_tablet import wait_until


def axis(maximum: int, resolution: int = 0, value: int = 0) -> SimpleNamespace:
    return SimpleNamespace(value=value, min=0, max=maximum, fuzz=0, flat=0, resolution=resolution)


PEN_CAPABILITIES = {
    EV_KEY: [BTN_TOOL_PEN, BTN_TOUCH, BTN_STYLUS],
    EV_ABS: [(ABS_X, axis(10000, 40)), (ABS_Y, axis(5000, 40)), (ABS_PRESSURE, axis(1023))],
}


class FakeInputDevice:
    """A readable pipe standing in for /dev/input/eventN."""

    def __init__(self, name: str, capabilities: dict[int, list[Any]]) -> None:
        self.name = name
        self.info = SimpleNamespace(bustype=3, vendor=0x56A, product=0x0314, version=1)
        self._capabilities = capabilities
        self._read_end, self._write_end = os.pipe()
        self._pending: list[SimpleNamespace] = []
        self._lock = threading.Lock()
        self.unplugged = False
        self.closed = False
        self.current = {ABS_X: 7, ABS_Y: 8, ABS_PRESSURE: 9}
        self.keys = [BTN_TOOL_PEN]

    def capabilities(self, absinfo: bool = True) -> dict[int, list[Any]]:
        return self._capabilities

    def fileno(self) -> int:
        return self._read_end

    def send(self, events: list[tuple[int, int, int]]) -> None:
        with self._lock:
            self._pending += [SimpleNamespace(type=t, code=c, value=v) for t, c, v in events]
        os.write(self._write_end, b"x")

    def unplug(self) -> None:
        self.unplugged = True
        os.write(self._write_end, b"x")

    def read(self) -> list[SimpleNamespace]:
        os.read(self._read_end, 4096)
        if self.unplugged:
            raise OSError(errno.ENODEV, "No such device")
        with self._lock:
            events, self._pending = self._pending, []
        return events

    def absinfo(self, code: int) -> SimpleNamespace:
        return SimpleNamespace(value=self.current[code])

    def active_keys(self) -> list[int]:
        return self.keys

    def grab(self) -> None:
        pass

    def ungrab(self) -> None:
        pass

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            os.close(self._read_end)
            os.close(self._write_end)


def test_is_pen_device() -> None:
    assert is_pen_device(PEN_CAPABILITIES)
    uclogic = {EV_KEY: [BTN_TOUCH, BTN_STYLUS], EV_ABS: [ABS_X, ABS_Y, ABS_PRESSURE]}
    assert is_pen_device(uclogic)
    touchscreen = {EV_KEY: [BTN_TOUCH], EV_ABS: [ABS_X, ABS_Y, 0x35, 0x36]}
    assert not is_pen_device(touchscreen)
    mouse = {EV_KEY: [0x110], 2: [0, 1]}
    assert not is_pen_device(mouse)


def test_source_streams_mapped_samples_and_resyncs_after_drop() -> None:
    device = FakeInputDevice("Wacom Intuos Pro S Pen", PEN_CAPABILITIES)
    samples: list[PenSample] = []
    source = EvdevPenSource(
        "/dev/input/event7", mapping_factory((1000, 500)), open_device=lambda _: device
    )
    source.start(samples.append)
    try:
        assert source.mapping is not None and source.mapping.ranges.width_mm == 250.0
        assert source.name == "Wacom Intuos Pro S Pen"
        device.send(
            [
                (EV_KEY, BTN_TOOL_PEN, 1),
                (EV_KEY, BTN_TOUCH, 1),
                (EV_ABS, ABS_X, 5000),
                (EV_ABS, ABS_Y, 2500),
                (EV_ABS, ABS_PRESSURE, 512),
                (EV_SYN, SYN_REPORT, 0),
                (EV_SYN, SYN_DROPPED, 0),
                (EV_ABS, ABS_X, 1),
                (EV_SYN, SYN_REPORT, 0),
                (EV_SYN, SYN_REPORT, 0),
            ]
        )
        assert wait_until(lambda: len(samples) == 2)
    finally:
        source.stop()
    assert device.closed and not source.alive
    first, after_drop = samples
    assert (first.x, first.y) == pytest.approx((500.0, 250.0))
    assert first.tip_down and first.pressure == pytest.approx(512 / 1023)
    assert first.source == "evdev"
    # Re-read from the device: x 7, y 8, pressure 9, only the pen tool pressed.
    assert after_drop.x == pytest.approx(0.7) and not after_drop.tip_down


def test_unplugged_device_ends_the_source_with_a_reason() -> None:
    device = FakeInputDevice("Pen", PEN_CAPABILITIES)
    source = EvdevPenSource(
        "/dev/input/event3", mapping_factory((100, 100)), open_device=lambda _: device
    )
    source.start(lambda sample: None)
    try:
        assert source.alive
        device.unplug()
        assert wait_until(lambda: not source.alive)
        assert source.reason is not None and "unplugged" in source.reason
    finally:
        source.stop()


def test_discover_keeps_only_pens() -> None:
    devices = {
        "/dev/input/event0": FakeInputDevice("Keyboard", {EV_KEY: [30, 31]}),
        "/dev/input/event1": FakeInputDevice("Wacom Pen", PEN_CAPABILITIES),
        "/dev/input/event2": FakeInputDevice(
            "Touch", {EV_KEY: [BTN_TOUCH], EV_ABS: [(ABS_X, axis(10)), (ABS_Y, axis(10))]}
        ),
    }

    def open_device(path: str) -> FakeInputDevice:
        if path == "/dev/input/event9":
            raise PermissionError(errno.EACCES, "Permission denied")
        return devices[path]

    candidates = discover_evdev(
        mapping_factory((800, 600)),
        list_nodes=lambda: [*devices, "/dev/input/event9"],
        open_device=open_device,
    )
    assert [(c.kind, c.name, c.path) for c in candidates] == [
        ("evdev", "Wacom Pen", "/dev/input/event1")
    ]
    assert "10000 x 5000 (250 x 125 mm)" in candidates[0].detail
    assert all(device.closed for device in devices.values())


def test_discover_without_python_evdev_nodes_is_empty() -> None:
    assert discover_evdev(mapping_factory((800, 600)), list_nodes=list) == []
