"""Opening the pen input that ``--input`` names: :func:`open_input`.

``SOURCE`` is one of

- ``auto`` (the default): every pen device the drivers find, re-scanned as
  devices come and go (``drivers.hotplug.HotplugInput``), or failing that the
  best device found once (``drivers.selection.discover`` / ``choose``); the
  mouse and touch fallback is on while no tablet is in use;
- ``mouse``: only the mouse and touch fallback;
- ``hid``: the first HID tablet (``drivers.hid.device.discover_hid``);
- ``evdev:PATH`` / ``serial:PORT``: that event node or serial port;
- ``replay:FILE``: a recorded drawing played back at its own pace as if a
  tablet were drawing it.

The device drivers are separate modules, imported only when asked for; a
build without one (or a machine without the device) logs a notice and falls
back to the mouse, so the kiosk always starts. What is opened is described by
an :class:`InputPlan`: the pen sources to start and whether pygame's mouse and
finger events should become pen samples.

This module opens devices; it must not read or interpret samples.
"""

from __future__ import annotations

import importlib
import inspect
import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from drivers.queue import SampleQueue
from drivers.source import DeviceCandidate, PenSource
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
    use: its kernel driver moves the system cursor too).
    """

    description: str
    sources: list[PenSource] = field(default_factory=list)
    pointer: bool = True
    pointer_enabled: Callable[[], bool] = lambda: True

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


def _optional(module: str) -> Any | None:
    """The module, or None if it is not part of this build."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as error:
        if error.name and module.startswith(error.name):
            return None
        raise


def open_input(spec: str, config: KioskConfig, surface_size: tuple[int, int]) -> InputPlan:
    """The input ``spec`` names (see the module docstring); ``UnusableInput`` for a bad spec."""
    kind, argument = parse_source(spec)
    if kind == "mouse":
        return _mouse()
    if kind == "replay":
        return _replay(Path(argument))
    if kind == "auto":
        return _auto(config, surface_size)
    if kind == "hid":
        return _hid(config, surface_size)
    return _by_path(kind, argument, config, surface_size)


def _replay(path: Path) -> InputPlan:
    from kiosk.app.replay import ReplayFeed, load_samples

    feed = ReplayFeed([load_samples(path)], name=f"replay:{path.name}")
    return InputPlan(description=f"replay of {path}", sources=[feed], pointer=False)


def _auto(config: KioskConfig, surface_size: tuple[int, int]) -> InputPlan:
    hotplug = _optional("drivers.hotplug")
    if hotplug is not None and hasattr(hotplug, "HotplugInput"):
        try:
            source = _call_flexibly(hotplug.HotplugInput, config, surface_size)
        except Exception as error:
            return _mouse(f"device watching failed ({error})")

        def tablet_idle() -> bool:
            # The hot-plug source says whether a tablet is in use; without that, assume not.
            active = getattr(source, "pen_active", False)
            return not (active() if callable(active) else bool(active))

        return InputPlan(
            description=f"auto ({getattr(source, 'name', 'hotplug')})",
            sources=[source],
            pointer=True,
            pointer_enabled=tablet_idle,
        )
    chosen = _discover_and_choose(config, surface_size)
    if chosen is None:
        return _mouse("no pen device found" if hotplug is None else None)
    if chosen.kind == "mouse":
        return _mouse()
    return _open_candidate(chosen)


def _discover(config: KioskConfig, surface_size: tuple[int, int]) -> list[DeviceCandidate] | None:
    selection = _optional("drivers.selection")
    if selection is None or not hasattr(selection, "discover"):
        log.info("device discovery is not part of this build")
        return None
    try:
        return list(_call_flexibly(selection.discover, config, surface_size))
    except Exception as error:
        log.warning("device discovery failed: %s", error)
        return None


def _discover_and_choose(
    config: KioskConfig, surface_size: tuple[int, int]
) -> DeviceCandidate | None:
    candidates = _discover(config, surface_size)
    if not candidates:
        return None
    selection = importlib.import_module("drivers.selection")
    choose = getattr(selection, "choose", None)
    if choose is None:
        return candidates[0]
    try:
        chosen = choose(candidates, config.input.preference)
    except TypeError:
        chosen = choose(candidates)
    return chosen


def _call_flexibly(function: Callable[..., Any], config: KioskConfig, size: tuple[int, int]) -> Any:
    """Call a driver entry point with as many of (config, surface size) as it requires.

    The drivers are built separately; this keeps ``open_input`` working
    whether an entry point takes both, only the configuration, or nothing.
    """
    try:
        parameters = inspect.signature(function).parameters.values()
    except (TypeError, ValueError):
        return function(config)
    required = [
        parameter
        for parameter in parameters
        if parameter.kind in (parameter.POSITIONAL_ONLY, parameter.POSITIONAL_OR_KEYWORD)
        and parameter.default is parameter.empty
    ]
    return function(*(config, size)[: len(required)])


def _hid(config: KioskConfig, surface_size: tuple[int, int]) -> InputPlan:
    device = _optional("drivers.hid.device")
    if device is None or not hasattr(device, "discover_hid"):
        return _mouse("HID tablets are not supported in this build")
    try:
        candidates: Sequence[DeviceCandidate] = _call_flexibly(
            device.discover_hid, config, surface_size
        )
    except Exception as error:
        return _mouse(f"HID discovery failed ({error})")
    if not candidates:
        return _mouse("no HID tablet found")
    return _open_candidate(candidates[0])


def _by_path(kind: str, path: str, config: KioskConfig, surface_size: tuple[int, int]) -> InputPlan:
    candidates = _discover(config, surface_size)
    if candidates is None:
        return _mouse(f"{kind} input is not supported in this build")
    for candidate in candidates:
        if candidate.path == path and candidate.kind.endswith(kind):
            return _open_candidate(candidate)
    for candidate in candidates:
        if candidate.path == path:
            return _open_candidate(candidate)
    return _mouse(f"no pen device at {path}")


def _open_candidate(candidate: DeviceCandidate) -> InputPlan:
    try:
        source = candidate.open()
    except Exception as error:
        return _mouse(f"opening {candidate.name} at {candidate.path} failed ({error})")
    log.info("pen input: %s %s at %s", candidate.kind, candidate.name, candidate.path)
    return InputPlan(
        description=f"{candidate.kind} {candidate.name} ({candidate.path})",
        sources=[source],
        pointer=False,
    )
