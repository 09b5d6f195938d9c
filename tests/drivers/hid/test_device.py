"""Live HID sources with a fake hidapi: reading, unplugging, discovery, recording."""

from __future__ import annotations

import io
import itertools
from pathlib import Path
from typing import Any

import pytest

from drivers.hid.device import HidPenSource, discover_hid, unit_mapping
from drivers.hid.profiles import default_profiles
from drivers.hid.wacom import BambooPenParser
from drivers.hidrecorder import (
    HidRecordedInterface,
    parse_hid_recording,
    read_hid_recording,
    record_hid,
)
from drivers.sample import PenSample
from kiosk.cli import main


class FakeDevice:
    """Plays recorded reports, with read timeouts in between, then unplugs (OSError)."""

    def __init__(self, reports: list[bytes], descriptor: bytes = b"") -> None:
        self._reports = list(reports)
        self.descriptor = descriptor
        self.feature_reports: list[bytes] = []
        self.opened: bytes | None = None
        self.closed = False
        self._reads = 0

    def open_path(self, path: bytes) -> None:
        self.opened = path

    def send_feature_report(self, data: bytes) -> int:
        self.feature_reports.append(bytes(data))
        return len(data)

    def write(self, data: bytes) -> int:
        return len(data)

    def get_indexed_string(self, index: int) -> str:
        raise OSError("not supported")

    def get_report_descriptor(self) -> list[int]:
        return list(self.descriptor)

    def read(self, size: int, timeout_ms: int = 0) -> list[int]:
        self._reads += 1
        if self._reads % 5 == 0:
            return []  # a read timeout now and then
        if not self._reports:
            raise OSError("read error (device unplugged)")
        return list(self._reports.pop(0))

    def close(self) -> None:
        self.closed = True


class FakeHid:
    def __init__(self, interfaces: dict[bytes, tuple[dict[str, Any], FakeDevice]]) -> None:
        self.interfaces = interfaces
        self.opened: list[bytes] = []

    def enumerate(self) -> list[dict[str, Any]]:
        return [entry for entry, _ in self.interfaces.values()]

    def device(self) -> Any:
        fake = self

        class Opener:
            def __init__(self) -> None:
                self.inner: FakeDevice | None = None

            def open_path(self, path: bytes) -> None:
                fake.opened.append(path)
                self.inner = fake.interfaces[path][1]
                self.inner.open_path(path)

            def __getattr__(self, name: str) -> Any:
                return getattr(self.inner, name)

        return Opener()


def entry(path: bytes, interface: HidRecordedInterface, usage_page: int = 0) -> dict[str, Any]:
    return {
        "path": path,
        "vendor_id": interface.vendor_id,
        "product_id": interface.product_id,
        "interface_number": interface.usb_interface,
        "product_string": interface.name,
        "manufacturer_string": "",
        "usage_page": usage_page,
    }


def recorded(device_data: Path, name: str, index: int = 0) -> HidRecordedInterface:
    with (device_data / "hid" / name).open() as handle:
        return parse_hid_recording(handle)[index]


def test_reader_thread_delivers_samples_then_dies_on_unplug(device_data: Path) -> None:
    interface = recorded(device_data, "Wacom_Intuos_S_056a_030E.hid")
    reports = [report for _, report in interface.reports[:400]]
    device = FakeDevice(reports)
    profile = next(p for p in default_profiles() if p.product_id == 0x030E)
    ticks = itertools.count()
    source = HidPenSource(
        name="Intuos S",
        opener=lambda: device,
        parser=BambooPenParser(profile.ranges),
        mapping=unit_mapping(profile.ranges),
        profile=profile,
        clock=lambda: float(next(ticks)),
    )
    samples: list[PenSample] = []
    source.start(samples.append)
    assert source._thread is not None
    source._thread.join(timeout=10)
    assert not source.alive and device.closed
    assert source.error is not None and "device gone" in source.error
    assert device.feature_reports == [b"\x02\x02"]  # the profile's full-mode switch
    expected = [f for r in reports if (f := BambooPenParser(profile.ranges).decode(r, 0.0))]
    assert len(samples) == len(expected) > 200
    times = [sample.time for sample in samples]
    assert times == sorted(times) and len(set(times)) == len(times)  # stamped at each read
    assert all(0.0 <= s.pressure <= 1.0 for s in samples)
    assert any(sample.tip_down for sample in samples)


def test_stop_ends_the_reader() -> None:
    class Silent(FakeDevice):
        def read(self, size: int, timeout_ms: int = 0) -> list[int]:
            return []

    device = Silent([])
    source = HidPenSource(
        name="silent",
        opener=lambda: device,
        parser=BambooPenParser(default_profiles()[0].ranges),
        mapping=unit_mapping(default_profiles()[0].ranges),
    )
    source.start(lambda sample: None)
    assert source.alive
    source.stop()
    source.stop()  # idempotent
    assert not source.alive and device.closed and source.error is None


def test_a_device_that_cannot_open_raises_oserror() -> None:
    def broken() -> Any:
        raise OSError("permission denied")

    source = HidPenSource(
        name="broken",
        opener=broken,
        parser=BambooPenParser(default_profiles()[0].ranges),
        mapping=unit_mapping(default_profiles()[0].ranges),
    )
    with pytest.raises(OSError, match="cannot open"):
        source.start(lambda sample: None)
    assert not source.alive


def test_discovery_finds_profiled_and_generic_tablets_and_skips_others(
    device_data: Path,
) -> None:
    wacom = recorded(device_data, "Wacom_Intuos_S_056a_030E.hid")
    ntrig = recorded(device_data, "n-trig_1b96_1000.hid")
    keyboard = HidRecordedInterface(0, name="Keyboard", vendor_id=0x046D, product_id=0xC31C)
    hid = FakeHid(
        {
            b"1-1:1.0": (entry(b"1-1:1.0", wacom), FakeDevice([], wacom.descriptor)),
            b"1-2:1.0": (
                entry(b"1-2:1.0", ntrig, usage_page=0x0D),
                FakeDevice([], ntrig.descriptor),
            ),
            b"1-3:1.0": (entry(b"1-3:1.0", keyboard, usage_page=0x01), FakeDevice([])),
        }
    )
    candidates = discover_hid(default_profiles(), "libusb", module=hid)
    kinds = {c.path: c.kind for c in candidates}
    assert kinds == {"1-1:1.0": "profiled-hid", "1-2:1.0": "generic-hid"}
    assert b"1-3:1.0" not in hid.opened  # a keyboard is never opened
    generic = next(c for c in candidates if c.kind == "generic-hid")
    source = generic.open()
    assert source.name == "N-trig DuoSense" and not source.alive


def test_record_hid_writes_a_recording_that_reads_back(device_data: Path, tmp_path: Path) -> None:
    ntrig = recorded(device_data, "n-trig_1b96_1000.hid")
    reports = [report for _, report in ntrig.reports]
    hid = FakeHid({b"1-2:1.0": (entry(b"1-2:1.0", ntrig), FakeDevice(reports, ntrig.descriptor))})
    output = io.StringIO()
    count = record_hid("1b96:1000", output, module=hid)
    assert count == len(reports)
    path = tmp_path / "live.hid"
    path.write_text(output.getvalue())
    again = read_hid_recording(path)
    original = read_hid_recording(device_data / "hid" / "n-trig_1b96_1000.hid")
    assert [(f.x, f.y, f.pressure) for f in again.frames] == [
        (f.x, f.y, f.pressure) for f in original.frames
    ]
    with pytest.raises(ValueError, match="no HID device"):
        record_hid("dead:beef", io.StringIO(), module=hid)


def test_cli_record_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["record", "--device", "dead:beef", "-o", str(tmp_path / "x.hid")]) == 2
    assert main(["record", "--device", "/dev/input/event999", "-o", str(tmp_path / "x.ev")]) == 2
    assert main(["record", "--device", "1:2", "-o", str(tmp_path / "y.hid"), "--seconds", "0"]) == 2
    errors = capsys.readouterr().err.strip().splitlines()
    assert len(errors) == 3 and all(line.startswith("motion-doodles record:") for line in errors)


def test_discovered_source_maps_onto_the_surface(device_data: Path) -> None:
    from drivers.mapping import mapping_factory

    ntrig = recorded(device_data, "n-trig_1b96_1000.hid")
    reports = [report for _, report in ntrig.reports]
    hid = FakeHid(
        {
            b"1-2:1.0": (
                entry(b"1-2:1.0", ntrig, usage_page=0x0D),
                FakeDevice(reports, ntrig.descriptor),
            )
        }
    )
    (candidate,) = discover_hid((), "libusb", mapping=mapping_factory((1920.0, 1080.0)), module=hid)
    source = candidate.open()
    samples: list[PenSample] = []
    source.start(samples.append)
    assert isinstance(source, HidPenSource) and source._thread is not None
    source._thread.join(timeout=10)
    assert not source.alive and len(samples) > 1000
    assert all(0 <= s.x <= 1920 and 0 <= s.y <= 1080 for s in samples)
    assert any(s.tip_down for s in samples) and {s.source for s in samples} == {"N-trig DuoSense"}


def test_sysfs_descriptor_is_read_without_opening(tmp_path: Path) -> None:
    from drivers.hid.device import sysfs_report_descriptor

    node = tmp_path / "hidraw3" / "device"
    node.mkdir(parents=True)
    (node / "report_descriptor").write_bytes(b"\x05\x0d\x09\x02")
    assert sysfs_report_descriptor(b"/dev/hidraw3", root=tmp_path) == b"\x05\x0d\x09\x02"
    assert sysfs_report_descriptor(b"/dev/hidraw4", root=tmp_path) is None
    assert sysfs_report_descriptor(b"1-2:1.0", root=tmp_path) is None


def test_backend_modules() -> None:
    from drivers.hid.device import hid_module

    assert hid_module("libusb").__name__ == "hid"
    assert hid_module("hidraw").__name__ in ("hidraw", "hid")  # hid off Linux


def test_tablets_not_taken_are_named_with_a_reason_to_act_on() -> None:
    """An unknown Wacom id, and a known tablet whose pen report its interface lacks."""
    keyboard_descriptor = bytes.fromhex(
        "05 01 09 06 a1 01 85 01 05 07 19 e0 29 e7 75 01 95 08 81 02 c0"
    )
    unknown = HidRecordedInterface(
        0, name="Wacom Intuos", vendor_id=0x056A, product_id=0x7FFF, descriptor=keyboard_descriptor
    )
    known = HidRecordedInterface(
        0, name="Intuos S", vendor_id=0x056A, product_id=0x030E, descriptor=keyboard_descriptor
    )
    hid = FakeHid(
        {
            b"1-1:1.0": (entry(b"1-1:1.0", unknown, 0x0D), FakeDevice([], keyboard_descriptor)),
            b"1-2:1.0": (entry(b"1-2:1.0", known, 0x0D), FakeDevice([], keyboard_descriptor)),
        }
    )
    from drivers.hid.device import LAST_REASONS

    candidates = discover_hid(default_profiles(), "libusb", module=hid)
    assert [c.kind for c in candidates] == []
    assert len(LAST_REASONS) == 2
    assert any(
        "056a:7fff" in r and "not a known tablet" in r and "evdev" in r for r in LAST_REASONS
    )
    assert any("056a:030e" in r and "known tablet" in r and "0x02" in r for r in LAST_REASONS)
