"""Tablets the Linux kernel already drives, read through python-evdev (the ``linux`` extra).

:func:`discover_evdev` lists ``/dev/input/event*`` nodes whose capabilities
look like a pen: ``ABS_X`` and ``ABS_Y`` plus ``BTN_TOOL_PEN`` (or, for
tablets such as the UC-Logic family that declare no tool key,
``BTN_TOUCH`` with ``ABS_PRESSURE`` and ``BTN_STYLUS``). Touchscreens
(``ABS_MT_*`` without a pen tool) and mice do not qualify.

:class:`EvdevPenSource` opens one node, builds the mapping from the axes
the device declares (:func:`~drivers.evdev_decode.ranges_from_absinfo`),
and runs a reader thread: ``select`` on the node, ``time.monotonic()`` at
each read (not the kernel's time stamp, which is wall-clock time), events
through :class:`~drivers.evdev_decode.EvdevFrameDecoder`, samples to ``put``.
After ``SYN_DROPPED`` it re-reads the axes and pressed keys from the device
as the kernel's documentation asks. Unplugging the tablet makes reads fail
with ``ENODEV``: the source ends with ``alive`` False and a ``reason``.

python-evdev is imported only when a device is listed or opened, so the
package works (and this module imports) without it.
"""

from __future__ import annotations

import contextlib
import logging
import select
import time
from collections.abc import Callable, Collection, Mapping
from typing import Any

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
    TOOL_KEYS,
    EvdevFrameDecoder,
    absinfo_of,
    ranges_from_absinfo,
)
from drivers.mapping import MappingFactory, SurfaceMapping
from drivers.source import DeviceCandidate, PenSource, ReaderThread, SampleSink

__all__ = ["EvdevPenSource", "absinfo_of", "discover_evdev", "is_pen_device"]

log = logging.getLogger(__name__)

#: Opens a node: ``path -> evdev.InputDevice``-like object.
DeviceOpener = Callable[[str], Any]


def _evdev() -> Any:
    try:
        import evdev
    except ImportError:
        return None
    return evdev


def _open_input_device(path: str) -> Any:
    evdev = _evdev()
    if evdev is None:
        raise RuntimeError("reading evdev devices needs python-evdev (the 'linux' extra)")
    return evdev.InputDevice(path)


def _list_nodes() -> list[str]:
    evdev = _evdev()
    if evdev is None:
        return []
    try:
        return list(evdev.list_devices())
    except OSError:
        return []


def _codes(entries: Collection[Any]) -> set[int]:
    return {int(entry[0]) if isinstance(entry, tuple) else int(entry) for entry in entries}


def is_pen_device(capabilities: Mapping[int, Collection[Any]]) -> bool:
    """True for a pen tablet: ABS_X + ABS_Y and a pen tool (or touch, pressure and a stylus button).

    ``capabilities`` is python-evdev's ``capabilities()`` (codes, or
    ``(code, absinfo)`` pairs for EV_ABS).
    """
    axes = _codes(capabilities.get(EV_ABS, ()))
    keys = _codes(capabilities.get(EV_KEY, ()))
    if not {ABS_X, ABS_Y} <= axes:
        return False
    if BTN_TOOL_PEN in keys:
        return True
    return BTN_TOUCH in keys and BTN_STYLUS in keys and ABS_PRESSURE in axes


class EvdevPenSource(ReaderThread):
    """A :class:`~drivers.source.PenSource` reading one evdev node.

    ``mapping`` builds the surface mapping from the device's ranges when the
    node is opened. ``grab`` takes the device exclusively (the desktop then
    stops seeing the pen), which a kiosk wants when a window manager runs.
    """

    def __init__(
        self,
        path: str,
        mapping: MappingFactory,
        *,
        name: str = "",
        grab: bool = False,
        open_device: DeviceOpener = _open_input_device,
        poll_interval: float = 0.05,
    ) -> None:
        self.path = path
        self.name = name or path
        self._mapping_factory = mapping
        self.mapping: SurfaceMapping | None = None
        self._grab = grab
        self._open_device = open_device
        self._poll_interval = poll_interval
        self._device: Any = None
        ReaderThread.__init__(self)

    def start(self, put: SampleSink) -> None:
        self._check_not_started(self.name)
        device = self._open_device(self.path)
        self._device = device
        capabilities = device.capabilities(absinfo=True)
        absinfo = absinfo_of(capabilities)
        keys = _codes(capabilities.get(EV_KEY, ()))
        self.mapping = self._mapping_factory(ranges_from_absinfo(absinfo))
        self.name = getattr(device, "name", "") or self.name
        if self._grab:
            device.grab()
        decoder = EvdevFrameDecoder(
            absinfo, tool_keys=not keys.isdisjoint(TOOL_KEYS), touch_key=BTN_TOUCH in keys
        )
        self._start_reader(
            self._read_loop, (device, decoder, self.mapping, put), f"evdev-pen {self.path}"
        )

    def _read_loop(
        self, device: Any, decoder: EvdevFrameDecoder, mapping: SurfaceMapping, put: SampleSink
    ) -> None:
        resync_after_report = False
        try:
            while not self._stopping.is_set():
                ready, _, _ = select.select([device.fileno()], [], [], self._poll_interval)
                if not ready:
                    continue
                try:
                    events = list(device.read())
                except BlockingIOError:
                    continue
                now = time.monotonic()
                for event in events:
                    type_, code = event.type, event.code
                    frame = decoder.event(now, type_, code, event.value)
                    if type_ == EV_SYN:
                        if code == SYN_DROPPED:
                            resync_after_report = True
                        elif code == SYN_REPORT and resync_after_report:
                            resync_after_report = False
                            self._resync(device, decoder)
                    if frame is not None:
                        put(mapping.to_sample(frame, "evdev"))
        except OSError as error:
            if not self._stopping.is_set():
                self._reason = f"{self.name} was unplugged ({error.strerror or error})"

    @staticmethod
    def _resync(device: Any, decoder: EvdevFrameDecoder) -> None:
        values: dict[int, int] = {}
        for code in (ABS_X, ABS_Y, ABS_PRESSURE, 0x19, 0x1A, 0x1B):
            try:
                values[code] = device.absinfo(code).value
            except (OSError, KeyError, ValueError):
                continue
        decoder.resync(values, set(device.active_keys()))

    def stop(self) -> None:
        self._join_reader()
        device, self._device = self._device, None
        if device is not None:
            try:
                if self._grab:
                    device.ungrab()
            except OSError:
                pass  # unplugged: nothing to release
            with contextlib.suppress(OSError):
                device.close()


def discover_evdev(
    mapping: MappingFactory,
    *,
    list_nodes: Callable[[], list[str]] = _list_nodes,
    open_device: DeviceOpener = _open_input_device,
    grab: bool = False,
) -> list[DeviceCandidate]:
    """One ``evdev`` candidate per pen-like input node (empty without python-evdev)."""
    candidates = []
    for path in list_nodes():
        try:
            device = open_device(path)
        except (OSError, RuntimeError) as error:
            log.debug("cannot open %s: %s", path, error)
            continue
        try:
            capabilities = device.capabilities(absinfo=True)
            if not is_pen_device(capabilities):
                continue
            name = device.name
            ranges = ranges_from_absinfo(absinfo_of(capabilities))
            info = device.info
        except (OSError, ValueError) as error:
            log.debug("cannot read %s: %s", path, error)
            continue
        finally:
            with contextlib.suppress(OSError):
                device.close()
        detail = f"usb {info.vendor:04x}:{info.product:04x}, {ranges.x_max} x {ranges.y_max}"
        if ranges.width_mm and ranges.height_mm:
            detail += f" ({ranges.width_mm:.0f} x {ranges.height_mm:.0f} mm)"
        detail += f", pressure {ranges.pressure_max}"

        def open_source(path: str = path, name: str = name) -> PenSource:
            return EvdevPenSource(path, mapping, name=name, grab=grab, open_device=open_device)

        candidates.append(
            DeviceCandidate(kind="evdev", name=name, path=path, open=open_source, detail=detail)
        )
    return candidates
