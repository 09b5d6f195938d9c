"""Hot-plug with a fake tablet that disappears and returns, on an injected clock."""

from __future__ import annotations

from pathlib import Path

import pytest

from drivers.hotplug import NOTICE_UNPLUGGED, HotplugInput, connected_notice
from drivers.notice import Notice
from drivers.sample import PenSample
from drivers.selection import PointerSource
from drivers.settings import InputSettings, TabletSettings
from drivers.source import DeviceCandidate, PenSource, SampleSink, SourceGone


class FakeTablet:
    """A PenSource whose samples the test pushes and which can be unplugged."""

    def __init__(self, name: str = "Fake Tablet") -> None:
        self.name = name
        self.put: SampleSink | None = None
        self.plugged = True
        self.stopped = False
        self.raise_gone = False

    def start(self, put: SampleSink) -> None:
        self.put = put

    def stop(self) -> None:
        self.stopped = True

    @property
    def alive(self) -> bool:
        if self.raise_gone:
            raise SourceGone("gone")
        return self.plugged and not self.stopped

    def draw(self, time: float, x: float, tip_down: bool = True) -> None:
        assert self.put is not None
        self.put(PenSample(time=time, x=x, y=10.0, pressure=0.5, tip_down=tip_down, source="fake"))


class World:
    """Which devices are plugged in now, and a clock the test moves."""

    def __init__(self) -> None:
        self.now = 0.0
        self.present: list[FakeTablet] = []
        self.scans = 0

    def clock(self) -> float:
        return self.now

    def discover(self) -> list[DeviceCandidate]:
        self.scans += 1
        return [
            DeviceCandidate(kind="evdev", name=t.name, path=f"/dev/{t.name}", open=lambda t=t: t)
            for t in self.present
            if t.plugged
        ] + [DeviceCandidate(kind="mouse", name="mouse", path="pointer", open=PointerSource)]


def make(world: World) -> tuple[HotplugInput, list[PenSample], list[PointerSource], list[str]]:
    samples: list[PenSample] = []
    pointers: list[PointerSource] = []
    shown: list[Notice] = []

    def fallback() -> PenSource:
        pointers.append(PointerSource())
        return pointers[-1]

    hotplug = HotplugInput(
        None,
        None,
        discover=world.discover,
        fallback=fallback,
        rescan_interval=0.5,
        clock=world.clock,
        on_notice=shown.append,
        monitor=False,
    )
    hotplug.start(samples.append)
    return hotplug, samples, pointers, shown


def test_unplug_mid_stroke_falls_back_with_pen_up_and_returns() -> None:
    world = World()
    tablet = FakeTablet()
    world.present.append(tablet)
    hotplug, samples, pointers, shown = make(world)
    assert hotplug.source is tablet and not hotplug.on_fallback
    assert hotplug.candidate is not None and hotplug.candidate.name == "Fake Tablet"

    tablet.draw(1.0, 100.0)
    tablet.draw(1.01, 110.0)
    world.now = 1.02
    tablet.plugged = False
    hotplug.poll()  # the first poll after the unplug falls back: well within a second

    assert hotplug.on_fallback and isinstance(hotplug.source, PointerSource)
    assert tablet.stopped
    assert [s.x for s in samples] == [100.0, 110.0, 110.0]
    pen_up = samples[-1]
    assert not pen_up.tip_down and pen_up.pressure == 0.0 and pen_up.time == 1.02
    assert hotplug.drain_notices() == [NOTICE_UNPLUGGED] and shown == [NOTICE_UNPLUGGED]
    assert hotplug.drain_notices() == []

    # The mouse works while the tablet is away.
    pointers[-1].feed(PenSample(time=1.5, x=5.0, y=5.0, tip_down=True, source="mouse"))
    assert samples[-1].source == "mouse"
    # A late sample from the unplugged tablet is dropped.
    tablet.draw(1.6, 999.0)
    assert samples[-1].x == 5.0

    # Rescans happen only every rescan_interval.
    scans = world.scans
    world.now = 1.3
    hotplug.poll()
    assert world.scans == scans
    # Plugged back in: the next rescan switches back, ending the mouse stroke.
    returned = FakeTablet()
    world.present = [returned]
    world.now = 1.6
    hotplug.poll()
    assert hotplug.source is returned and not hotplug.on_fallback
    assert not samples[-1].tip_down and samples[-1].source == "mouse"
    assert hotplug.drain_notices() == [connected_notice("Fake Tablet")]
    returned.draw(2.0, 50.0)
    assert samples[-1].x == 50.0 and samples[-1].source == "fake"
    hotplug.stop()
    assert returned.stopped


def test_no_tablet_at_start_uses_the_mouse_then_picks_up_a_new_one() -> None:
    world = World()
    hotplug, _, pointers, shown = make(world)
    assert hotplug.on_fallback and len(pointers) == 1
    assert shown == []  # nothing to announce at start
    world.present.append(FakeTablet("Late Tablet"))
    world.now = 0.6
    hotplug.poll()
    assert not hotplug.on_fallback and shown == [connected_notice("Late Tablet")]


def test_source_gone_exception_counts_as_unplugged() -> None:
    world = World()
    tablet = FakeTablet()
    world.present.append(tablet)
    hotplug, _, _, _ = make(world)
    tablet.raise_gone = True
    tablet.plugged = False
    hotplug.poll()
    assert hotplug.on_fallback


class BrokenTablet(FakeTablet):
    def start(self, put: SampleSink) -> None:
        raise OSError("permission denied")


def test_a_device_that_fails_to_start_is_skipped_for_the_next() -> None:
    world = World()
    good = FakeTablet("Good")
    world.present = [BrokenTablet("Broken"), good]
    hotplug, _, pointers, _ = make(world)
    assert hotplug.source is good
    assert pointers == []


def test_a_device_that_fails_to_start_while_on_fallback_keeps_the_mouse() -> None:
    world = World()
    hotplug, _, pointers, _ = make(world)
    world.present = [BrokenTablet("Broken")]
    world.now = 1.0
    hotplug.poll()
    assert hotplug.on_fallback and hotplug.source is pointers[-1] and len(pointers) == 2
    assert hotplug.source.alive


def test_monitor_thread_polls() -> None:
    import time

    world = World()
    tablet = FakeTablet()
    world.present.append(tablet)
    hotplug = HotplugInput(
        None, None, discover=world.discover, monitor_interval=0.01, clock=world.clock
    )
    samples: list[PenSample] = []
    hotplug.start(samples.append)
    try:
        assert hotplug.alive and hotplug.pen_active and "Fake Tablet" in hotplug.name
        tablet.plugged = False
        deadline = time.monotonic() + 5.0
        while not hotplug.on_fallback and time.monotonic() < deadline:
            time.sleep(0.005)
        assert hotplug.on_fallback and not hotplug.pen_active
        assert isinstance(hotplug.source, PointerSource)  # the default fallback
    finally:
        hotplug.stop()
    assert not hotplug.alive


def test_built_from_the_typed_settings() -> None:
    inputs = InputSettings(hotplug_interval=0.25)
    tablet = TabletSettings(rotation=180)
    hotplug = HotplugInput(inputs, (800, 600), tablet=tablet, monitor=False)
    assert hotplug.rescan_interval == 0.25
    hotplug.start(lambda sample: None)
    try:
        # No tablet is attached to this machine: the mouse it is.
        assert hotplug.on_fallback and isinstance(hotplug.source, PointerSource)
    finally:
        hotplug.stop()
    with pytest.raises(ValueError):
        HotplugInput(None, None)


class KindWorld(World):
    """Devices of several kinds; records which kinds each rescan looked for."""

    def __init__(self) -> None:
        super().__init__()
        self.kinds: dict[str, str] = {}  # tablet name -> kind
        self.asked: list[frozenset[str]] = []

    def discover(self) -> list[DeviceCandidate]:
        self.scans += 1
        order = ["profiled-hid", "evdev", "generic-hid", "serial"]
        found = [
            DeviceCandidate(
                kind=self.kinds[t.name], name=t.name, path=f"/dev/{t.name}", open=lambda t=t: t
            )
            for t in self.present
            if t.plugged
        ]
        found.sort(key=lambda c: order.index(c.kind))
        return [
            *found,
            DeviceCandidate(kind="mouse", name="mouse", path="pointer", open=PointerSource),
        ]

    def discover_kinds(self, kinds: frozenset[str]) -> list[DeviceCandidate]:
        self.asked.append(kinds)
        return [c for c in self.discover() if c.kind in kinds]


def make_kinds(
    world: KindWorld, *, with_kinds: bool = True, upgrade_interval: float = 3.0
) -> tuple[HotplugInput, list[PenSample]]:
    samples: list[PenSample] = []
    hotplug = HotplugInput(
        None,
        None,
        discover=world.discover,
        discover_kinds=world.discover_kinds if with_kinds else None,
        rescan_interval=0.5,
        upgrade_interval=upgrade_interval,
        clock=world.clock,
        monitor=False,
    )
    hotplug.start(samples.append)
    return hotplug, samples


def test_a_better_tablet_plugged_in_later_takes_over_but_not_mid_stroke() -> None:
    world = KindWorld()
    serial = FakeTablet("Serial")
    world.kinds = {"Serial": "serial", "Wacom": "profiled-hid"}
    world.present = [serial]
    hotplug, samples = make_kinds(world)
    assert hotplug.source is serial
    assert hotplug.better_kinds("serial") == {"profiled-hid", "evdev", "generic-hid"}
    assert hotplug.better_kinds("profiled-hid") == frozenset()

    wacom = FakeTablet("Wacom")
    world.present.append(wacom)
    # Not before the upgrade interval has passed.
    world.now = 1.0
    hotplug.poll()
    assert hotplug.source is serial and world.asked == []
    # Not while the pen is down on the tablet in use.
    serial.draw(3.0, 10.0)
    world.now = 3.5
    hotplug.poll()
    assert hotplug.source is serial and world.asked == []
    serial.draw(3.6, 20.0, tip_down=False)
    world.now = 3.7
    hotplug.poll()
    # Only the better kinds were looked for: the serial port in use was not probed.
    assert world.asked == [frozenset({"profiled-hid", "evdev", "generic-hid"})]
    assert hotplug.source is wacom and serial.stopped and not hotplug.on_fallback
    assert hotplug.candidate is not None and hotplug.candidate.kind == "profiled-hid"
    assert hotplug.drain_notices() == [connected_notice("Wacom")]
    # Nothing drawn was lost; the old tablet's late samples are dropped.
    assert [s.x for s in samples] == [10.0, 20.0]
    serial.draw(3.8, 99.0)
    wacom.draw(3.9, 30.0)
    assert [s.x for s in samples] == [10.0, 20.0, 30.0]
    # On the best kind there is nothing better to look for.
    world.now = 10.0
    hotplug.poll()
    assert len(world.asked) == 1
    hotplug.stop()


def test_a_better_tablet_that_fails_keeps_the_one_in_use_and_is_not_retried() -> None:
    world = KindWorld()
    evdev = FakeTablet("Evdev")
    world.kinds = {"Evdev": "evdev", "Broken": "profiled-hid"}
    world.present = [evdev]
    hotplug, _ = make_kinds(world)
    broken = BrokenTablet("Broken")
    world.present.append(broken)
    world.now = 3.0
    hotplug.poll()
    assert hotplug.source is evdev and not evdev.stopped and not hotplug.on_fallback
    assert hotplug.drain_notices() == []
    # Not tried again while it stays plugged in ...
    world.now = 6.0
    hotplug.poll()
    assert hotplug.source is evdev
    # ... but once it has gone and come back (now working), it is.
    world.present = [evdev]
    world.now = 9.0
    hotplug.poll()
    fixed = FakeTablet("Broken")
    world.present = [evdev, fixed]
    world.now = 12.0
    hotplug.poll()
    assert hotplug.source is fixed and evdev.stopped
    hotplug.stop()


def test_with_a_plain_discover_a_serial_tablet_in_use_is_never_probed_again() -> None:
    world = KindWorld()
    serial = FakeTablet("Serial")
    world.kinds = {"Serial": "serial", "Wacom": "profiled-hid"}
    world.present = [serial, FakeTablet("Wacom")]
    world.present[1].plugged = False
    hotplug, _ = make_kinds(world, with_kinds=False)
    assert hotplug.source is serial
    world.present[1].plugged = True
    scans = world.scans
    world.now = 4.0
    hotplug.poll()
    assert world.scans == scans and hotplug.source is serial
    hotplug.stop()


def test_upgrade_interval_zero_turns_the_rescan_off() -> None:
    world = KindWorld()
    evdev = FakeTablet("Evdev")
    world.kinds = {"Evdev": "evdev", "Wacom": "profiled-hid"}
    world.present = [evdev]
    hotplug, _ = make_kinds(world, upgrade_interval=0.0)
    world.present.append(FakeTablet("Wacom"))
    world.now = 100.0
    hotplug.poll()
    assert hotplug.source is evdev and world.asked == []
    hotplug.stop()


def test_from_the_configuration_the_upgrade_rescan_runs_only_the_better_discoverers(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import drivers.selection

    calls: list[str] = []
    serial = FakeTablet("Serial")

    def fake_discoverers(mapping: object, ports: object, **_: object) -> dict:  # type: ignore[type-arg]
        def hid() -> list[DeviceCandidate]:
            calls.append("hid")
            return []

        def evdev() -> list[DeviceCandidate]:
            calls.append("evdev")
            return []

        def serial_ports() -> list[DeviceCandidate]:
            calls.append("serial")
            return [DeviceCandidate("serial", "Serial", "/dev/ttyS0", lambda: serial)]

        return {
            ("profiled-hid", "generic-hid"): hid,
            ("evdev",): evdev,
            ("serial",): serial_ports,
        }

    monkeypatch.setattr(drivers.selection, "discoverers_by_kind", fake_discoverers)
    inputs = InputSettings(
        preference=("evdev", "serial", "profiled-hid", "mouse"),
        serial_ports=("/dev/ttyS0",),
        hotplug_upgrade_interval=2.0,
    )
    clock = World()
    hotplug = HotplugInput(inputs, (800, 600), monitor=False, clock=clock.clock)
    assert hotplug.upgrade_interval == 2.0
    hotplug.start(lambda sample: None)
    assert hotplug.source is serial and sorted(calls) == ["evdev", "hid", "serial"]
    calls.clear()
    clock.now = 2.5
    hotplug.poll()
    # evdev is the only kind ranked above serial here: only its discoverer runs.
    assert calls == ["evdev"] and hotplug.source is serial
    hotplug.stop()


def test_a_real_hid_source_unplugged_mid_stroke_and_plugged_back(device_data: Path) -> None:
    """The whole path: hidapi (faked) -> discovery -> HidPenSource -> hot-plug -> sink.

    The Intuos S is unplugged with the pen down: every sample it read
    reaches the sink, the stroke is closed by a pen-up, the mouse takes over
    at the next poll (the monitor polls every 0.1 s), and the tablet plugged
    back in is used again.
    """
    from drivers.hid.device import HidPenSource, discover_hid
    from drivers.hid.parsers import parser_for_descriptor
    from drivers.hid.profiles import default_profiles
    from drivers.mapping import mapping_factory
    from tests.drivers.hid.test_device import FakeDevice, FakeHid, entry, recorded

    wacom = recorded(device_data, "Wacom_Intuos_S_056a_030E.hid")
    parser = parser_for_descriptor(wacom.vendor_id, wacom.product_id, wacom.descriptor)
    assert parser is not None
    reports = [report for _, report in wacom.reports]
    decoded = [parser.decode(report, 0.0) for report in reports]
    # Cut the recording at a report with the pen down, mid-stroke.
    cut = next(i for i, f in enumerate(decoded) if i > 800 and f is not None and f.tip_down) + 1
    down_before_cut = sum(1 for f in decoded[:cut] if f is not None and f.tip_down)

    path = b"1-1:1.0"
    hid = FakeHid({path: (entry(path, wacom), FakeDevice(reports[:cut], wacom.descriptor))})
    mapping = mapping_factory((1920.0, 1080.0))
    world = World()

    def discover() -> list[DeviceCandidate]:
        return discover_hid(default_profiles(), "libusb", mapping=mapping, module=hid)

    samples: list[PenSample] = []
    hotplug = HotplugInput(
        None, None, discover=discover, rescan_interval=0.5, clock=world.clock, monitor=False
    )
    hotplug.start(samples.append)
    source = hotplug.source
    assert isinstance(source, HidPenSource) and source._thread is not None
    source._thread.join(timeout=10)  # it read every report, then the device went away
    assert not source.alive
    del hid.interfaces[path]  # unplugged: no longer enumerated
    hotplug.poll()
    assert hotplug.on_fallback and isinstance(hotplug.source, PointerSource)
    assert hotplug.drain_notices() == [NOTICE_UNPLUGGED]
    assert sum(1 for s in samples[:-1] if s.tip_down) == down_before_cut
    assert samples[-2].tip_down and not samples[-1].tip_down  # the stroke is closed
    assert all(0 <= s.x <= 1920 and 0 <= s.y <= 1080 for s in samples)

    hid.interfaces[path] = (entry(path, wacom), FakeDevice(reports[:50], wacom.descriptor))
    world.now = 0.6
    hotplug.poll()
    assert not hotplug.on_fallback and isinstance(hotplug.source, HidPenSource)
    assert hotplug.drain_notices() == [connected_notice(hotplug.source.name)]
    hotplug.stop()


def test_the_intervals_and_order_come_from_the_settings() -> None:
    from msgspec.structs import replace

    from kiosk.config import KioskConfig

    config = KioskConfig()
    config = replace(config, input=replace(config.input, hotplug_upgrade_interval=7.5))
    watcher = HotplugInput(config.input, (640, 480), discover=lambda: [], monitor=False)
    assert watcher.upgrade_interval == 7.5
    assert watcher.rescan_interval == config.input.hotplug_interval
    assert watcher.preference == config.input.preference
    defaults = HotplugInput(None, None, discover=lambda: [], monitor=False)
    assert defaults.upgrade_interval == InputSettings().hotplug_upgrade_interval
