"""Live serial digitizers: probing a port, and :class:`SerialPenSource`, the reader thread.

Probing opens the port, asks the tablet who it is and closes it again:

* ISDV4 (:func:`probe_isdv4`): at 38400 then 19200 baud, ``'0'`` (stop),
  a pause, ``'*'`` (query), then the 11-byte query reply gives the ranges;
* Protocol IV (:func:`probe_protocol4`): at 9600 baud, reset ``\\r#``, stop,
  then the ASCII ``~#`` (model), ``~C`` (max coordinates) and ``~R``
  (resolution) queries.

:class:`SerialPenSource` reopens the port, starts sampling and runs a
reader thread that stamps each read with ``time.monotonic()``, decodes it
and hands the mapped samples to ``put``. A tablet sends nothing while the
pen is away, so silence alone proves nothing: after ``silence_timeout``
seconds without a byte the source sends a harmless query (ISDV4 ``'*'``,
Protocol IV ``~#``); when that gets no answer within another
``silence_timeout`` the device is declared gone (``alive`` False,
``reason`` says why). A read error (a USB-serial adapter pulled out) ends
the source at once.

Ports are opened with :func:`serial.serial_for_url`, so ``loop://`` and
``socket://`` URLs work as well as device paths. Only ports the
configuration names are probed: probing writes to the port.
"""

from __future__ import annotations

import contextlib
import logging
import os
import select
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import serial

from drivers.mapping import MappingFactory, SurfaceMapping
from drivers.raw import AxisRanges, RawPenFrame
from drivers.serial import isdv4, protocol4
from drivers.source import DeviceCandidate, PenSource, ReaderThread, SampleSink

__all__ = [
    "PortOpener",
    "SerialPenSource",
    "SerialTablet",
    "discover_serial",
    "probe_isdv4",
    "probe_port",
    "probe_protocol4",
]

log = logging.getLogger(__name__)

#: Opens a port: ``(url, baudrate, timeout) -> serial.Serial``-like object.
PortOpener = Callable[[str, int, float], Any]


def _open_port(url: str, baudrate: int, timeout: float) -> Any:
    return serial.serial_for_url(url, baudrate=baudrate, timeout=timeout)


@dataclass(frozen=True)
class SerialTablet:
    """A tablet found on a port: ``protocol`` is ``"isdv4"`` or ``"protocol4"``."""

    protocol: str
    port: str
    baudrate: int
    name: str
    ranges: AxisRanges
    tilt: bool = False
    query: isdv4.Isdv4Query | None = None
    firmware: str = ""

    @property
    def detail(self) -> str:
        ranges = self.ranges
        text = (
            f"{self.protocol} at {self.baudrate} baud, {ranges.x_max} x {ranges.y_max}, "
            f"pressure {ranges.pressure_max}"
        )
        if ranges.width_mm and ranges.height_mm:
            text += f", {ranges.width_mm:.0f} x {ranges.height_mm:.0f} mm"
        if self.firmware:
            text += f", firmware {self.firmware}"
        return text


def _read_until(port: Any, done: Callable[[bytes], bool], timeout: float) -> bytes:
    deadline = time.monotonic() + timeout
    received = b""
    while time.monotonic() < deadline:
        chunk = port.read(max(1, getattr(port, "in_waiting", 0) or 1))
        if chunk:
            received += chunk
            if done(received):
                break
    return received


def probe_isdv4(
    url: str,
    *,
    baudrates: Sequence[int] = isdv4.BAUD_RATES,
    reply_timeout: float = 1.0,
    settle: float = 0.25,
    opener: PortOpener = _open_port,
) -> SerialTablet | None:
    """Query an ISDV4 tablet on ``url``; None when nothing answers like one."""
    for baudrate in baudrates:
        try:
            port = opener(url, baudrate, 0.05)
        except (serial.SerialException, OSError, ValueError) as error:
            log.info("cannot open %s: %s", url, error)
            return None
        try:
            port.write(isdv4.COMMAND_STOP)
            time.sleep(settle)
            port.reset_input_buffer()
            port.write(isdv4.COMMAND_QUERY)
            received = _read_until(port, _has_query, reply_timeout)
            decoder = isdv4.Isdv4Decoder()
            decoder.feed(received, 0.0)
            query = decoder.query
        except (serial.SerialException, OSError) as error:
            log.info("probing %s for ISDV4 at %d baud failed: %s", url, baudrate, error)
            query = None
        finally:
            port.close()
        if query is not None and query.x_max > 0 and query.y_max > 0:
            return SerialTablet(
                protocol="isdv4",
                port=url,
                baudrate=baudrate,
                name="Wacom ISDV4 pen",
                ranges=query.ranges(),
                tilt=query.has_tilt,
                query=query,
                firmware=f"0x{query.version:x}",
            )
    return None


def _has_query(received: bytes) -> bool:
    decoder = isdv4.Isdv4Decoder()
    decoder.feed(received, 0.0)
    return decoder.query is not None


def _ask(port: Any, command: bytes, reply_timeout: float) -> bytes:
    port.write(command)
    prefix = command[:2]

    def complete(received: bytes) -> bool:
        start = received.find(prefix)
        return start >= 0 and b"\r" in received[start:]

    received = _read_until(port, complete, reply_timeout)
    start = received.find(prefix)
    if start < 0:
        raise ValueError(f"no reply to {command!r}")
    return received[start:].split(b"\r", 1)[0]


def probe_protocol4(
    url: str,
    *,
    reply_timeout: float = 1.0,
    settle: float = 0.075,
    tilt: bool = False,
    opener: PortOpener = _open_port,
) -> SerialTablet | None:
    """Ask a Protocol IV tablet on ``url`` for its model and ranges; None without an answer."""
    try:
        port = opener(url, protocol4.BAUD_RATE, 0.05)
    except (serial.SerialException, OSError, ValueError) as error:
        log.info("cannot open %s: %s", url, error)
        return None
    try:
        port.write(protocol4.COMMAND_RESET)
        time.sleep(settle)
        port.write(protocol4.COMMAND_STOP)
        time.sleep(settle)
        port.reset_input_buffer()
        model, version = protocol4.parse_model_reply(
            _ask(port, protocol4.COMMAND_MODEL, reply_timeout)
        )
        x_max, y_max = protocol4.parse_coordinates_reply(
            _ask(port, protocol4.COMMAND_COORDINATES, reply_timeout)
        )
        try:
            resolution = protocol4.parse_config_reply(
                _ask(port, protocol4.COMMAND_CONFIG, reply_timeout)
            )
        except ValueError:
            resolution = (protocol4.DEFAULT_LINES_PER_INCH, protocol4.DEFAULT_LINES_PER_INCH)
    except (serial.SerialException, OSError, ValueError) as error:
        log.info("probing %s for Protocol IV failed: %s", url, error)
        return None
    finally:
        port.close()
    if x_max <= 0 or y_max <= 0:
        return None
    return SerialTablet(
        protocol="protocol4",
        port=url,
        baudrate=protocol4.BAUD_RATE,
        name=f"Wacom {model}",
        ranges=AxisRanges(
            x_min=0,
            x_max=x_max,
            y_min=0,
            y_max=y_max,
            pressure_max=protocol4.PRESSURE_MAX,
            width_mm=x_max / resolution[0] * 25.4,
            height_mm=y_max / resolution[1] * 25.4,
        ),
        tilt=tilt,
        firmware="" if version is None else f"V{version}",
    )


def probe_port(
    url: str,
    *,
    reply_timeout: float = 1.0,
    isdv4_settle: float = 0.25,
    protocol4_settle: float = 0.075,
    opener: PortOpener = _open_port,
) -> SerialTablet | None:
    """ISDV4 first (TabletPCs are the common case today), then Protocol IV."""
    return probe_isdv4(
        url, reply_timeout=reply_timeout, settle=isdv4_settle, opener=opener
    ) or probe_protocol4(url, reply_timeout=reply_timeout, settle=protocol4_settle, opener=opener)


def _reader(port: Any) -> Callable[[float], bytes]:
    """A function reading whatever has arrived within ``timeout`` seconds.

    On a POSIX port it reads the descriptor directly: pyserial's ``read``
    takes one byte first and may leave the rest of a packet for the next
    wake-up (seen on ptys), which costs a packet interval of latency.
    """
    try:
        descriptor = port.fileno()
    except (AttributeError, OSError, ValueError, serial.SerialException):
        descriptor = None
    if descriptor is None or not isinstance(descriptor, int):

        def read_port(timeout: float) -> bytes:
            return bytes(port.read(max(1, port.in_waiting or 1)))

        return read_port

    def read_descriptor(timeout: float) -> bytes:
        ready, _, _ = select.select([descriptor], [], [], timeout)
        if not ready:
            return b""
        try:
            data = os.read(descriptor, 4096)
        except BlockingIOError:
            return b""
        if not data:
            # Readable but empty: the other end hung up (an adapter pulled out).
            raise serial.SerialException("the port reports data but returns none")
        return data

    return read_descriptor


class SerialPenSource(ReaderThread):
    """A :class:`~drivers.source.PenSource` reading a probed :class:`SerialTablet`.

    ``mapping`` maps its frames to the drawing surface; ``silence_timeout``
    is how long a silence lasts before the source checks that the tablet is
    still there (see the module docstring); ``read_timeout`` how long one
    read blocks, which bounds how fast :meth:`stop` returns.
    """

    def __init__(
        self,
        tablet: SerialTablet,
        mapping: SurfaceMapping,
        *,
        silence_timeout: float = 2.0,
        read_timeout: float = 0.02,
        opener: PortOpener = _open_port,
    ) -> None:
        self.tablet = tablet
        self.mapping = mapping
        self.name = f"{tablet.name} ({tablet.port})"
        self.silence_timeout = silence_timeout
        self.read_timeout = read_timeout
        self._opener = opener
        self._port: Any = None
        ReaderThread.__init__(self)
        self.frames_read = 0

    def _decoder(self) -> isdv4.Isdv4Decoder | protocol4.Protocol4Decoder:
        if self.tablet.protocol == "isdv4":
            return isdv4.Isdv4Decoder(self.tablet.query)
        return protocol4.Protocol4Decoder(tilt=self.tablet.tilt)

    def _start_commands(self) -> bytes:
        if self.tablet.protocol == "isdv4":
            return isdv4.COMMAND_START
        commands = b"OC1\rIT0\rIN0\rSR\rPH1\r"
        if self.tablet.tilt:
            commands += protocol4.COMMAND_TILT_MODE
        return commands + protocol4.COMMAND_START

    def _probe_command(self) -> bytes:
        if self.tablet.protocol == "isdv4":
            return isdv4.COMMAND_STOP + isdv4.COMMAND_QUERY
        return protocol4.COMMAND_MODEL

    def start(self, put: SampleSink) -> None:
        self._check_not_started(self.name)
        self._port = self._opener(self.tablet.port, self.tablet.baudrate, self.read_timeout)
        self._port.write(self._start_commands())
        self._start_reader(self._read_loop, (put,), f"serial-pen {self.tablet.port}")

    def _read_loop(self, put: SampleSink) -> None:
        port = self._port
        read = _reader(port)
        decoder = self._decoder()
        mapping = self.mapping
        source = f"serial:{self.tablet.protocol}"
        last_byte = time.monotonic()
        probe_sent: float | None = None
        try:
            while not self._stopping.is_set():
                data = read(self.read_timeout)
                now = time.monotonic()
                if data:
                    last_byte = now
                    query = getattr(decoder, "query", None)
                    frames: list[RawPenFrame] = decoder.feed(data, now)
                    if probe_sent is not None:
                        # ISDV4 was stopped for the query: restart it on the
                        # reply, or, should the reply be lost while packets
                        # still flow, once the wait is over.
                        replied = getattr(decoder, "query", None) is not query
                        if self.tablet.protocol != "isdv4":
                            probe_sent = None
                        elif replied or now - probe_sent >= self.silence_timeout:
                            probe_sent = None
                            port.write(isdv4.COMMAND_START)
                    self.frames_read += len(frames)
                    for frame in frames:
                        put(mapping.to_sample(frame, source))
                elif probe_sent is None:
                    if now - last_byte >= self.silence_timeout:
                        port.write(self._probe_command())
                        probe_sent = now
                elif now - probe_sent >= self.silence_timeout:
                    self._reason = (
                        f"{self.name} stopped answering: no reply to a query "
                        f"in {self.silence_timeout:.1f} s"
                    )
                    return
        except (serial.SerialException, OSError, TypeError) as error:
            # pyserial raises TypeError from a port closed under it.
            if not self._stopping.is_set():
                self._reason = f"{self.name} went away: {error}"

    def stop(self) -> None:
        self._join_reader()
        port, self._port = self._port, None
        if port is not None:
            try:
                stop = (
                    isdv4.COMMAND_STOP
                    if self.tablet.protocol == "isdv4"
                    else protocol4.COMMAND_STOP
                )
                port.write(stop)
            except (serial.SerialException, OSError, TypeError):
                pass  # the tablet is gone; nothing to stop
            with contextlib.suppress(serial.SerialException, OSError):
                port.close()


def discover_serial(
    ports: Sequence[str],
    mapping: MappingFactory,
    *,
    probe: Callable[[str], SerialTablet | None] = probe_port,
    silence_timeout: float = 2.0,
) -> list[DeviceCandidate]:
    """Probe each configured port; one ``serial`` candidate per tablet that answers."""
    candidates = []
    for url in ports:
        tablet = probe(url)
        if tablet is None:
            continue

        def open_source(tablet: SerialTablet = tablet) -> PenSource:
            return SerialPenSource(tablet, mapping(tablet.ranges), silence_timeout=silence_timeout)

        candidates.append(
            DeviceCandidate(
                kind="serial", name=tablet.name, path=url, open=open_source, detail=tablet.detail
            )
        )
    return candidates
