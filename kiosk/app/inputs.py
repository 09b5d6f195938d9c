"""Opening the pen input that ``--input`` names: :func:`open_input`.

``SOURCE`` is one of

- ``auto`` (the default): the best pen device by the configured preference
  (``drivers.selection.discover``), kept running by
  ``drivers.hotplug.HotplugInput``: when it is unplugged the mouse and touch
  fallback takes over, and a tablet plugged in later takes over again;
- ``mouse``: only the mouse and touch fallback;
- ``hid``: HID tablets only (profiled, then generic);
- ``evdev:PATH`` / ``serial:PORT``: that event node or serial port only;
- ``replay:FILE``: a recorded drawing played back at its own pace as if a
  tablet were drawing it.

Every device form runs under the hot-plug watcher with the mouse as
fallback, so the kiosk always starts and always has an input. The drivers
are imported when a device form is asked for (directly: a build without
them fails at start, it does not quietly run on the mouse). What is opened
is described by an :class:`InputPlan`: the pen sources to start, and where
pygame's mouse and finger samples go while the fallback is in use.

This module opens devices; it must not read or interpret samples.
"""

from __future__ import annotations

import logging
import os
import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from drivers.notice import Notice
from drivers.queue import SampleQueue
from drivers.sample import PenSample
from drivers.source import DeviceCandidate, PenSource, SampleSink
from kiosk.config import KioskConfig
from kiosk.errors import UnusableInput

__all__ = ["InputPlan", "open_input", "parse_source"]

log = logging.getLogger(__name__)

_KINDS = ("auto", "mouse", "hid", "evdev", "serial", "replay")


def parse_source(spec: str) -> tuple[str, str]:
    """``("evdev", "/dev/input/event5")`` for ``"evdev:/dev/input/event5"``; checks the kind."""
    kind, _, argument = spec.partition(":")
    kind = kind.strip().lower()
    if kind not in _KINDS:
        raise UnusableInput(
            f"--input {spec!r}: expected auto, mouse, hid, evdev:PATH, serial:PORT or replay:FILE"
        )
    if kind in ("evdev", "serial", "replay") and not argument:
        raise UnusableInput(f"--input {spec!r}: {kind} needs a {kind}:{_ARGUMENT_NAMES[kind]}")
    if kind in ("auto", "mouse", "hid") and argument:
        raise UnusableInput(f"--input {spec!r}: {kind} takes no argument")
    return kind, argument


_ARGUMENT_NAMES = {"evdev": "PATH", "serial": "PORT", "replay": "FILE"}


@dataclass
class InputPlan:
    """What :func:`open_input` opened.

    ``sources`` are started with :meth:`start` (each gets the queue's ``put``);
    ``pointer`` says whether mouse and touch events are pen input at all, and
    ``pointer_enabled()`` whether they are right now (off while a tablet is in
    use: its kernel driver moves the system cursor too); ``pointer_sink``
    receives them instead of the queue when set.
    """

    description: str
    sources: list[PenSource] = field(default_factory=list)
    pointer: bool = True
    pointer_enabled: Callable[[], bool] = lambda: True
    #: Where pointer samples go (None: straight into the loop's queue).
    pointer_sink: SampleSink | None = None
    #: Notices for the screen (a tablet unplugged or connected), as data the app
    #: translates; filled by reader threads.
    notices: deque[Notice] = field(default_factory=lambda: deque(maxlen=8))

    def drain_notices(self) -> list[Notice]:
        """The notices since the last call, oldest first."""
        out = []
        while self.notices:
            out.append(self.notices.popleft())
        return out

    def start(self, queue: SampleQueue) -> None:
        for source in self.sources:
            source.start(queue.put)

    def stop(self) -> None:
        for source in self.sources:
            try:
                source.stop()
            except Exception:  # a dying device must not stop the shutdown
                log.warning("stopping %s failed", getattr(source, "name", source), exc_info=True)


def _mouse(reason: str | None = None) -> InputPlan:
    if reason:
        log.warning("%s; using the mouse and touch fallback", reason)
    return InputPlan(description="mouse", pointer=True)


def open_input(spec: str, config: KioskConfig, surface_size: tuple[int, int]) -> InputPlan:
    """The input ``spec`` names (see the module docstring); ``UnusableInput`` for a bad spec."""
    kind, argument = parse_source(spec)
    if kind == "mouse":
        return _mouse()
    if kind == "replay":
        return _replay(Path(argument))
    preference: tuple[str, ...] = tuple(config.input.preference)
    ports: tuple[str, ...] = tuple(config.input.serial_ports)
    if kind == "hid":
        preference = ("profiled-hid", "generic-hid")
    elif kind == "evdev":
        preference = ("evdev",)
    elif kind == "serial":
        preference, ports = ("serial",), (argument,)
    return _watched(kind, argument, preference, ports, config, surface_size)


def _replay(path: Path) -> InputPlan:
    from kiosk.app.replay import ReplayFeed, load_samples

    feed = ReplayFeed([load_samples(path)], name=f"replay:{path.name}")
    return InputPlan(description=f"replay of {path}", sources=[feed], pointer=False)


def _watched(
    kind: str,
    path: str,
    preference: tuple[str, ...],
    ports: tuple[str, ...],
    config: KioskConfig,
    surface_size: tuple[int, int],
) -> InputPlan:
    """The devices of ``preference`` (only the one at ``path`` when given) under hot-plug."""
    # Imported here, not at the top: ``motion-doodles --help`` need not load the drivers.
    from drivers import hotplug, selection
    from drivers import mapping as mapping_module

    try:
        mapping = mapping_module.mapping_factory(
            surface_size,
            area=config.tablet.area,
            rotation=config.tablet.rotation,
            keep_aspect=config.tablet.keep_aspect,
            pressure_gamma=config.input.pressure_gamma,
            tip_threshold=config.input.tip_threshold,
        )
    except ValueError as error:
        raise UnusableInput(f"config: tablet mapping: {error}") from error

    wanted = os.path.realpath(path) if path else ""

    def discover_kinds(kinds: frozenset[str]) -> list[DeviceCandidate]:
        # Only the discoverers of these kinds run: the hot-plug watcher's
        # rescan for a better device must not probe the serial port in use.
        found: list[DeviceCandidate] = selection.discover(
            tuple(k for k in preference if k in kinds),
            ports if "serial" in kinds else (),
            mapping=mapping,
            hid_backend=config.input.hid_backend,
        )
        found = [candidate for candidate in found if candidate.kind in kinds]
        if path:
            # /dev/input/by-id/... and /dev/serial/by-id/... name the same node.
            found = [c for c in found if os.path.realpath(c.path) == wanted]
            if not found and kind == "evdev" and "evdev" in kinds and os.path.exists(path):
                # Named explicitly: use it even if it does not look like a pen.
                found = [
                    DeviceCandidate(
                        kind="evdev",
                        name=path,
                        path=path,
                        open=lambda: selection.open_named(f"evdev:{path}", mapping),
                        detail="named by --input",
                    )
                ]
        return found

    def discover() -> list[DeviceCandidate]:
        return discover_kinds(frozenset(preference))

    source = WatchedInput(
        hotplug.HotplugInput,
        discover,
        selection.PointerSource,
        config,
        discover_kinds=discover_kinds,
        preference=preference,
        wanted=f"{kind}:{path}" if path else kind,
    )
    label = kind if not path else f"{kind} {path}"
    plan = InputPlan(
        description=f"{label} (mouse until a pen device is in use)",
        sources=[source],
        pointer=True,
        pointer_enabled=source.on_fallback,
        pointer_sink=source.feed_pointer,
    )
    source.notices = plan.notices
    return plan


class WatchedInput:
    """A :class:`~drivers.source.PenSource` over ``drivers.hotplug.HotplugInput``.

    While the fallback runs, the loop's pointer samples go in through
    :meth:`feed_pointer`, so the watcher sees them as the current source's
    (and ends a mouse stroke in progress with a pen-up when a tablet takes over).
    """

    name = "pen input (hot-plug)"

    def __init__(
        self,
        hotplug_class: Callable[..., Any],
        discover: Callable[[], list[DeviceCandidate]],
        pointer_class: Callable[[], Any],
        config: KioskConfig,
        *,
        discover_kinds: Callable[[frozenset[str]], list[DeviceCandidate]] | None = None,
        preference: tuple[str, ...] | None = None,
        wanted: str = "auto",
    ) -> None:
        self._hotplug_class = hotplug_class
        self._discover = discover
        self._discover_kinds = discover_kinds
        self._preference = preference
        self._wanted = wanted
        self._pointer_class = pointer_class
        self._config = config
        self._hotplug: Any = None
        self._pointer: Any = None
        #: Set by :func:`_watched` to the plan's notices.
        self.notices: deque[Notice] | None = None
        self._notice_lock = threading.Lock()

    def _notice(self, notice: Notice) -> None:
        log.warning("%s", notice.english)
        if self.notices is not None:
            with self._notice_lock:
                self.notices.append(notice)

    def _make_pointer(self) -> Any:
        self._pointer = self._pointer_class()
        return self._pointer

    def start(self, put: SampleSink) -> None:
        self._hotplug = self._hotplug_class(
            self._config.input,
            None,
            tablet=self._config.tablet,
            discover=self._discover,
            fallback=self._make_pointer,
            discover_kinds=self._discover_kinds,
            preference=self._preference,
            on_notice=self._notice,
            monitor=True,
        )
        self._hotplug.start(put)
        candidate = self._hotplug.candidate
        if candidate is not None:
            log.info("pen input: %s %s at %s", candidate.kind, candidate.name, candidate.path)
        elif self._wanted != "auto":
            log.warning(
                "%s: not found or not answering; using the mouse and touch fallback "
                "until it appears",
                self._wanted,
            )
        else:
            log.warning("no pen device found; using the mouse and touch fallback")

    def stop(self) -> None:
        if self._hotplug is not None:
            self._hotplug.stop()

    @property
    def alive(self) -> bool:
        return True

    def on_fallback(self) -> bool:
        return self._hotplug is None or bool(self._hotplug.on_fallback)

    def feed_pointer(self, sample: PenSample) -> None:
        pointer = self._pointer
        if pointer is not None and self.on_fallback():
            pointer.feed(sample)
