"""UC-Logic v1/v2 formats. No UC-Logic hid-recorder file exists here: these
reports are synthesised from the documented layout (see drivers/hid/uclogic.py)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.hid.device import HidPenSource, discover_hid
from drivers.hid.profiles import default_profiles
from drivers.hid.uclogic import (
    UGEE_V2_SWITCH_REPORT,
    UCLogicV1Parser,
    UCLogicV2Parser,
    UGEEV2Parser,
    probe_parameters,
    ranges_from_ugee_v2_parameters,
    ranges_from_v1_parameters,
    ranges_from_v2_parameters,
)
from drivers.raw import AxisRanges

RANGES = AxisRanges(0, 50800, 0, 31750, 8191)


def v2_report(status: int, x: int, y: int, pressure: int, tilt_x: int, tilt_y: int) -> bytes:
    return bytes(
        [
            0x08,
            status,
            x & 0xFF,
            x >> 8 & 0xFF,
            y & 0xFF,
            y >> 8 & 0xFF,
            pressure & 0xFF,
            pressure >> 8,
            x >> 16,
            y >> 16,
            tilt_x & 0xFF,
            tilt_y & 0xFF,
        ]
    )


@settings(max_examples=100, deadline=None)
@given(
    x=st.integers(0, (1 << 24) - 1),
    y=st.integers(0, (1 << 24) - 1),
    pressure=st.integers(0, 65535),
    tilt=st.tuples(st.integers(-60, 60), st.integers(-60, 60)),
    status=st.integers(0, 7),
)
def test_v2_fields_round_trip(
    x: int, y: int, pressure: int, tilt: tuple[int, int], status: int
) -> None:
    frame = UCLogicV2Parser(RANGES).decode(v2_report(0x80 | status, x, y, pressure, *tilt), 3.0)
    assert frame is not None
    assert (frame.x, frame.y, frame.pressure) == (x, y, pressure)
    assert frame.tip_down == bool(status & 1) and frame.buttons == status >> 1
    assert (frame.tilt_x, frame.tilt_y) == (float(tilt[0]), float(-tilt[1]))


def test_v1_in_range_bit_is_inverted() -> None:
    parser = UCLogicV1Parser(RANGES)
    touching = parser.decode(bytes([0x07, 0x81, 0x10, 0x27, 0x20, 0x4E, 0x00, 0x02]), 0.0)
    assert touching is not None and touching.in_range and touching.tip_down
    assert (touching.x, touching.y, touching.pressure) == (10000, 20000, 512)
    away = parser.decode(bytes([0x07, 0xC1, 0, 0, 0, 0, 0, 0]), 0.1)
    assert away is not None and not away.in_range and not away.tip_down


def test_parameters_give_ranges() -> None:
    v2 = bytes([0x14, 0x03]) + (50800).to_bytes(3, "little") + (31750).to_bytes(3, "little")
    v2 += (8191).to_bytes(2, "little") + (5080).to_bytes(2, "little")
    ranges = ranges_from_v2_parameters(v2)
    assert (ranges.x_max, ranges.y_max, ranges.pressure_max) == (50800, 31750, 8191)
    assert ranges.width_mm == pytest.approx(254.0)
    v1 = bytes([0x12, 0x03]) + (40000).to_bytes(2, "little") + (25000).to_bytes(2, "little")
    v1 += b"\x00\x00" + (2047).to_bytes(2, "little") + (4000).to_bytes(2, "little")
    ranges = ranges_from_v1_parameters(v1)
    assert (ranges.x_max, ranges.y_max, ranges.pressure_max) == (40000, 25000, 2047)
    assert ranges.height_mm == pytest.approx(158.75)
    with pytest.raises(ValueError, match="12 bytes"):
        ranges_from_v2_parameters(b"\x01\x02")


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=14), max_size=10))
def test_garbage_never_raises_and_decoding_resumes(garbage: list[bytes]) -> None:
    v1, v2 = UCLogicV1Parser(RANGES), UCLogicV2Parser(RANGES)
    for report in garbage:
        v1.decode(report, 0.0)
        v2.decode(report, 0.0)
    frame = v2.decode(v2_report(0x81, 70000, 1234, 4000, 5, -5), 1.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (70000, 1234, 4000)
    frame = v1.decode(bytes([0x07, 0x81, 0x10, 0x27, 0x20, 0x4E, 0x00, 0x02]), 1.0)
    assert frame is not None and (frame.x, frame.y, frame.pressure) == (10000, 20000, 512)
    assert frame.tip_down and frame.in_range


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=40))
def test_fuzz_parameter_blocks_give_ranges_or_value_error(block: bytes) -> None:
    for parse in (ranges_from_v1_parameters, ranges_from_v2_parameters):
        try:
            ranges = parse(block)
        except ValueError:
            continue
        assert ranges.x_max > ranges.x_min and ranges.y_max > ranges.y_min
        assert ranges.pressure_max >= 1


def le(value: int, size: int = 2) -> bytes:
    return value.to_bytes(size, "little")


#: Parameter blocks as the tablets answer (string descriptor bytes after the
#: 2-byte header): a Huion H640P (v2: 32000 x 20000 units, 8191 levels, 5080
#: lpi), an XP-Pen Deco 01 V2 (UGEE v2: 50800 x 31750, 8 frame buttons, 8191
#: levels, 5080 lpi) and a UC-Logic WP5540U (v1: 11000 x 5500, 1023, 2000 lpi).
H640P_V2 = le(32000, 3) + le(20000, 3) + le(8191) + le(5080) + b"\x00\x00"
DECO01_UGEE = le(50800) + le(31750) + bytes([8, 0]) + le(8191) + le(5080) + b"\x00\x00"
WP5540U_V1 = le(11000) + le(5500) + b"\x00\x00" + le(1023) + le(2000)


class ParameterDevice:
    """A fake hidapi device answering string descriptors, as hidapi does: as text."""

    def __init__(self, strings: dict[int, bytes], reports: list[bytes] | None = None) -> None:
        self.strings = strings
        self.written: list[bytes] = []
        self.reports = list(reports or [])
        self.asked: list[int] = []

    def get_indexed_string(self, index: int) -> str:
        self.asked.append(index)
        if index not in self.strings:
            raise OSError("no such string")
        return self.strings[index].decode("utf-16-le", "surrogatepass")

    def write(self, data: bytes) -> int:
        self.written.append(bytes(data))
        return len(data)

    def send_feature_report(self, data: bytes) -> int:
        return len(data)

    def open_path(self, path: bytes) -> None:
        pass

    def get_report_descriptor(self) -> list[int]:
        return []

    def read(self, size: int, timeout_ms: int = 0) -> list[int]:
        if not self.reports:
            raise OSError("unplugged")
        return list(self.reports.pop(0))

    def close(self) -> None:
        pass


def test_probe_reads_v2_then_v1_as_hid_uclogic_does() -> None:
    huion = ParameterDevice({200: H640P_V2, 100: WP5540U_V1})
    name, ranges = probe_parameters(huion, 0x256C) or ("", None)
    assert name == "uclogic-v2" and ranges is not None
    assert (ranges.x_max, ranges.y_max, ranges.pressure_max) == (32000, 20000, 8191)
    assert ranges.width_mm == pytest.approx(160.0)
    old = ParameterDevice({100: WP5540U_V1})
    name, ranges = probe_parameters(old, 0x5543) or ("", None)
    assert name == "uclogic-v1" and ranges is not None and ranges.x_max == 11000
    assert old.asked == [200, 100]
    assert probe_parameters(ParameterDevice({}), 0x256C) is None
    assert probe_parameters(object(), 0x256C) is None  # a backend that cannot read strings


def test_probe_switches_an_xp_pen_then_reads_its_ugee_v2_parameters() -> None:
    deco = ParameterDevice({100: DECO01_UGEE})
    name, ranges = probe_parameters(deco, 0x28BD) or ("", None)
    assert deco.written == [UGEE_V2_SWITCH_REPORT]
    assert name == "ugee-v2" and ranges is not None
    assert (ranges.x_max, ranges.y_max, ranges.pressure_max) == (50800, 31750, 8191)
    assert ranges == ranges_from_ugee_v2_parameters(b"\x0e\x03" + DECO01_UGEE)


def ugee(status: int, x: int, y: int, pressure: int, tilt: tuple[int, int] = (0, 0)) -> bytes:
    return bytes([2, status]) + le(x) + le(y) + le(pressure) + bytes(t & 0xFF for t in tilt)


def test_ugee_v2_pen_reports() -> None:
    parser = UGEEV2Parser(RANGES)
    frame = parser.decode(ugee(0xA1, 1000, 2000, 3000, (-20, 30)), 0.0)
    assert frame is not None and frame.tip_down and frame.in_range
    assert (frame.x, frame.y, frame.pressure, frame.tilt_x, frame.tilt_y) == (
        1000, 2000, 3000, -20.0, 30.0,
    )  # fmt: skip
    high = parser.decode(ugee(0xA0, 0x1234, 0x5678, 0, (0, 0)) + bytes([0x01, 0x02]), 0.1)
    assert high is not None and (high.x, high.y) == (0x11234, 0x25678)
    assert parser.decode(ugee(0xF0, 0, 0, 0), 0.2) is None  # the frame's buttons
    short = parser.decode(bytes([2, 0xA1]) + le(7) + le(8) + le(9), 0.25)  # an 8-byte XP-Pen
    assert short is not None and (short.x, short.y, short.pressure) == (7, 8, 9)
    assert short.tilt_x is None and short.tip_down
    left = parser.decode(bytes([2, 0xC0] + [0] * 8), 0.3)
    assert left is not None and not left.in_range and (left.x, left.y) == (7, 8)


def test_a_huion_with_no_profile_is_probed_at_start_and_reads_real_ranges() -> None:
    """libusb backend, an id no profile names: the tablet's own parameters decide."""
    from tests.drivers.hid.test_device import FakeHid

    report = bytes([0x08, 0x81]) + le(16000) + le(10000) + le(4000) + bytes([0, 0, 0, 0])
    device = ParameterDevice({200: H640P_V2}, [report])
    entry = {
        "path": b"1-4:1.0",
        "vendor_id": 0x256C,
        "product_id": 0x7777,
        "interface_number": 0,
        "product_string": "Tablet",
        "manufacturer_string": "HUION",
        "usage_page": 0xFF00,
    }
    hid = FakeHid({b"1-4:1.0": (entry, device)})  # type: ignore[dict-item]
    (candidate,) = discover_hid(default_profiles(), "libusb", module=hid)
    assert "UC-Logic" in candidate.detail
    source = candidate.open()
    assert isinstance(source, HidPenSource)
    samples: list[object] = []
    source.start(samples.append)
    assert source._thread is not None
    source._thread.join(timeout=10)
    assert isinstance(source.parser, UCLogicV2Parser)
    assert (source.parser.ranges.x_max, source.parser.ranges.pressure_max) == (32000, 8191)
    assert len(samples) == 1
    # hidraw cannot read strings: the kernel's hid-uclogic has done it there.
    assert discover_hid(default_profiles(), "hidraw", module=hid) == []
