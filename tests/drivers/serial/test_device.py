"""Serial drivers against fake tablets on a pty and pyserial's ``loop://``."""

from __future__ import annotations

import itertools
from collections.abc import Iterator

import pytest
import serial

from drivers.mapping import SurfaceMapping, mapping_factory
from drivers.raw import AxisRanges
from drivers.sample import PenSample
from drivers.serial import isdv4, protocol4
from drivers.serial.device import (
    SerialPenSource,
    SerialTablet,
    discover_serial,
    probe_isdv4,
    probe_port,
    probe_protocol4,
)
from tests.drivers.serial.fake_tablet import (
    FakeIsdv4Tablet,
    FakeProtocol4Tablet,
    wait_until,
)

QUERY = isdv4.Isdv4Query(
    x_max=24000, y_max=18000, pressure_max=255, tilt_x_max=0, tilt_y_max=0, version=0x20
)
FAST = {"reply_timeout": 0.3}


@pytest.fixture
def isdv4_tablet() -> Iterator[FakeIsdv4Tablet]:
    tablet = FakeIsdv4Tablet(QUERY)
    yield tablet
    tablet.close()


@pytest.fixture
def protocol4_tablet() -> Iterator[FakeProtocol4Tablet]:
    tablet = FakeProtocol4Tablet()
    yield tablet
    tablet.close()


def test_probe_isdv4_reads_the_query_reply(isdv4_tablet: FakeIsdv4Tablet) -> None:
    tablet = probe_isdv4(isdv4_tablet.path, settle=0.01, **FAST)
    assert tablet is not None
    assert tablet.protocol == "isdv4" and tablet.baudrate == 38400
    assert tablet.ranges == QUERY.ranges()
    assert tablet.query == QUERY
    assert b"0" in isdv4_tablet.commands and b"*" in isdv4_tablet.commands
    assert "24000 x 18000" in tablet.detail and "240 x 180 mm" in tablet.detail


def test_probe_protocol4_reads_model_coordinates_and_resolution(
    protocol4_tablet: FakeProtocol4Tablet,
) -> None:
    tablet = probe_protocol4(protocol4_tablet.path, settle=0.01, **FAST)
    assert tablet is not None
    assert tablet.name == "Wacom KT-0405-R00" and tablet.firmware == "V1.3"
    assert (tablet.ranges.x_max, tablet.ranges.y_max) == (20320, 15240)
    assert tablet.ranges.width_mm == pytest.approx(20320 / 1270 * 25.4)


def test_probe_port_falls_back_from_isdv4_to_protocol4(
    protocol4_tablet: FakeProtocol4Tablet,
) -> None:
    tablet = probe_port(protocol4_tablet.path, isdv4_settle=0.01, protocol4_settle=0.01, **FAST)
    assert tablet is not None and tablet.protocol == "protocol4"


def test_probe_of_a_missing_port_is_none() -> None:
    assert probe_port("/dev/does-not-exist-motion-doodles", **FAST) is None


def test_silent_port_is_not_a_tablet(isdv4_tablet: FakeIsdv4Tablet) -> None:
    isdv4_tablet.answering = False
    assert probe_port(isdv4_tablet.path, isdv4_settle=0.01, protocol4_settle=0.01, **FAST) is None


def start_source(
    tablet: SerialTablet, silence_timeout: float = 2.0
) -> tuple[SerialPenSource, list[PenSample]]:
    samples: list[PenSample] = []
    mapping = SurfaceMapping(tablet.ranges, (1200, 900))
    source = SerialPenSource(tablet, mapping, silence_timeout=silence_timeout)
    source.start(samples.append)
    return source, samples


def test_isdv4_source_streams_mapped_samples(isdv4_tablet: FakeIsdv4Tablet) -> None:
    tablet = probe_isdv4(isdv4_tablet.path, settle=0.01, **FAST)
    assert tablet is not None
    source, samples = start_source(tablet)
    try:
        assert wait_until(lambda: isdv4_tablet.sampling)
        stroke = [(12000 + 100 * i, 9000, 128) for i in range(20)]
        isdv4_tablet.send(
            b"".join(isdv4.encode_pen_packet(x, y, p, tip=True) for x, y, p in stroke)
            + isdv4.encode_pen_packet(14000, 9000, 0, tip=False)
        )
        assert wait_until(lambda: len(samples) == 21)
        assert source.alive and source.reason is None
    finally:
        source.stop()
    assert not source.alive
    first = samples[0]
    assert (first.x, first.y) == pytest.approx((600.0, 450.0))
    assert first.tip_down and first.pressure == pytest.approx(128 / 255)
    assert first.source == "serial:isdv4"
    assert not samples[-1].tip_down
    assert all(a.time <= b.time for a, b in itertools.pairwise(samples))
    assert wait_until(lambda: isdv4_tablet.commands[-1] == b"0")  # stop sent on stop()


def test_protocol4_source_streams_samples(protocol4_tablet: FakeProtocol4Tablet) -> None:
    tablet = probe_protocol4(protocol4_tablet.path, settle=0.01, **FAST)
    assert tablet is not None
    source, samples = start_source(tablet)
    try:
        assert wait_until(lambda: protocol4_tablet.sampling)
        protocol4_tablet.send(
            b"".join(protocol4.encode_packet(1000 * i, 7620, 200, tip=True) for i in range(10))
        )
        assert wait_until(lambda: len(samples) == 10)
    finally:
        source.stop()
    assert samples[0].x == pytest.approx(0.0) and samples[0].tip_down
    assert samples[-1].x > samples[0].x


def test_quiet_but_present_tablet_stays_alive(isdv4_tablet: FakeIsdv4Tablet) -> None:
    tablet = probe_isdv4(isdv4_tablet.path, settle=0.01, **FAST)
    assert tablet is not None
    source, _ = start_source(tablet, silence_timeout=0.1)
    try:
        # The pen is away, so nothing is sent: the source must ask, get the
        # query reply, and restart sampling.
        assert wait_until(lambda: isdv4_tablet.commands.count(b"*") >= 3)
        assert wait_until(lambda: isdv4_tablet.sampling)
        assert source.alive
    finally:
        source.stop()


def test_tablet_that_stops_answering_is_reported(isdv4_tablet: FakeIsdv4Tablet) -> None:
    tablet = probe_isdv4(isdv4_tablet.path, settle=0.01, **FAST)
    assert tablet is not None
    source, _ = start_source(tablet, silence_timeout=0.1)
    try:
        assert wait_until(lambda: isdv4_tablet.sampling)
        isdv4_tablet.answering = False
        assert wait_until(lambda: not source.alive)
        assert source.reason is not None and "stopped answering" in source.reason
    finally:
        source.stop()


def test_hung_up_line_is_reported(isdv4_tablet: FakeIsdv4Tablet) -> None:
    tablet = probe_isdv4(isdv4_tablet.path, settle=0.01, **FAST)
    assert tablet is not None
    source, _ = start_source(tablet, silence_timeout=0.2)
    try:
        assert wait_until(lambda: isdv4_tablet.sampling)
        isdv4_tablet.close()
        assert wait_until(lambda: not source.alive)
        assert source.reason is not None
    finally:
        source.stop()


def test_source_over_loop_url_decodes_what_the_line_carries() -> None:
    port = serial.serial_for_url("loop://", timeout=0.02)
    tablet = SerialTablet(
        protocol="isdv4", port="loop://", baudrate=38400, name="loop", ranges=QUERY.ranges()
    )
    samples: list[PenSample] = []
    source = SerialPenSource(
        tablet,
        SurfaceMapping(QUERY.ranges(), (240, 180)),
        opener=lambda url, baudrate, timeout: port,
    )
    source.start(samples.append)
    try:
        # Garbage on the line first: the decoder must find the packets after it.
        port.write(b"\x01\x02\xff\x03" + isdv4.encode_pen_packet(2400, 1800, 10, tip=True))
        assert wait_until(lambda: len(samples) == 1)
    finally:
        source.stop()
    assert (samples[0].x, samples[0].y) == pytest.approx((24.0, 18.0))


def test_discover_serial_makes_candidates_that_open(isdv4_tablet: FakeIsdv4Tablet) -> None:
    build = mapping_factory((1000, 750))
    candidates = discover_serial(
        [isdv4_tablet.path, "/dev/does-not-exist-motion-doodles"],
        build,
        probe=lambda url: probe_port(url, isdv4_settle=0.01, **FAST),
    )
    assert len(candidates) == 1
    candidate = candidates[0]
    assert candidate.kind == "serial" and candidate.path == isdv4_tablet.path
    source = candidate.open()
    assert isinstance(source, SerialPenSource)
    assert source.mapping.ranges == AxisRanges(0, 24000, 0, 18000, 255, 240.0, 180.0)
