"""Hot-plug: keep the best pen input running, fall back to the mouse, switch back.

:class:`HotplugInput` is a :class:`~drivers.source.PenSource` that owns the
current device's source. Each :meth:`HotplugInput.poll` (from its monitor
thread, every 0.1 s by default, or from the caller) checks it:

* the device went away (``alive`` False, or it raised
  :class:`~drivers.source.SourceGone`): if the pen was down, a pen-up is
  synthesised at the last position so the stroke in progress ends cleanly
  and nothing drawn is lost; the source is stopped; the fallback (the
  mouse) takes over and a :class:`~drivers.notice.Notice` (code
  ``unplugged``) is queued for the screen. Detection is as fast as the source notices: at
  once for USB (evdev, HID), about twice the serial silence timeout for a
  serial tablet that hangs;
* while on the fallback, every ``rescan_interval`` seconds the discoverer is
  run again and the first device candidate that opens and starts takes
  over, with a notice (code ``connected``, the device's ``name``);
* while on a tablet, every ``upgrade_interval`` seconds (default 3; 0 turns
  it off), and only while the pen is not down, the kinds the preference
  ranks above the current one are looked for; one that opens and starts
  takes over (same notice), so a better tablet plugged in later is used. A
  candidate that failed is not tried again until it has disappeared from
  discovery. Only the better kinds are probed, never the device in use: with
  ``discover_kinds`` (built from the configuration, or given) only their
  discoverers run; with only a plain ``discover`` the rescan is skipped
  while a serial tablet is in use (its port would be probed too).

The clock is injectable so tests run without waiting. Samples from a source
that is no longer current are dropped.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import deque
from collections.abc import Callable, Collection, Sequence
from dataclasses import replace

from drivers.notice import CONNECTED, UNPLUGGED, Notice
from drivers.sample import PenSample
from drivers.settings import InputSettings, TabletSettings
from drivers.source import DeviceCandidate, PenSource, SampleSink, SourceGone

__all__ = ["NOTICE_UNPLUGGED", "HotplugInput", "connected_notice"]

log = logging.getLogger(__name__)

#: Finds the candidates of some device kinds only (best first).
KindDiscoverer = Callable[[frozenset[str]], list[DeviceCandidate]]

#: The notice when the tablet in use goes away.
NOTICE_UNPLUGGED = Notice(UNPLUGGED)


def connected_notice(name: str) -> Notice:
    """The notice when the tablet called ``name`` takes over."""
    return Notice.of(CONNECTED, name=name)


class HotplugInput:
    """The current pen source, with fallback and return; itself a :class:`PenSource`.

    Built from the typed pen-input settings (:class:`drivers.settings.InputSettings`,
    default: its defaults) and ``tablet`` (:class:`~drivers.settings.TabletSettings`,
    how the tablet maps onto ``surface_size``, the drawing surface). Or pass
    ``discover`` (candidates best first); ``surface_size`` is then unused.
    Candidates of kind ``mouse`` are skipped: ``fallback`` makes the mouse
    source (default :class:`drivers.selection.PointerSource`).
    ``discover_kinds`` finds only the kinds it is given (for the rescan for
    a better device). ``rescan_interval``, ``preference`` (ranks the kinds)
    and ``upgrade_interval`` (spaces those rescans, 0 turns them off) default
    to the settings' ``hotplug_interval``, ``preference`` and
    ``hotplug_upgrade_interval``.

    :meth:`start` takes the sink every sample goes to (the loop's queue) and
    by default runs a monitor thread that calls :meth:`poll` every
    ``monitor_interval`` seconds; with ``monitor=False`` the caller polls.
    ``on_notice`` is called with each notice as well as queuing it.
    """

    def __init__(
        self,
        settings: InputSettings | None,
        surface_size: tuple[float, float] | None,
        *,
        tablet: TabletSettings | None = None,
        discover: Callable[[], list[DeviceCandidate]] | None = None,
        fallback: Callable[[], PenSource] | None = None,
        rescan_interval: float | None = None,
        discover_kinds: KindDiscoverer | None = None,
        preference: Sequence[str] | None = None,
        upgrade_interval: float | None = None,
        clock: Callable[[], float] = time.monotonic,
        on_notice: Callable[[Notice], None] | None = None,
        monitor: bool = True,
        monitor_interval: float = 0.1,
    ) -> None:
        inputs = settings if settings is not None else InputSettings()
        # A plain discover also probes the serial port in use: see _try_better.
        self._probes_all_kinds = discover_kinds is None
        if discover is None:
            if surface_size is None:
                raise ValueError("HotplugInput needs the surface size or a discover function")
            tablet = tablet if tablet is not None else TabletSettings()
            discover, by_kind = _discover_from_settings(inputs, tablet, surface_size)
            discover_kinds = discover_kinds or by_kind
            self._probes_all_kinds = False
        if discover_kinds is None:
            plain = discover

            def discover_kinds(kinds: frozenset[str]) -> list[DeviceCandidate]:
                return [candidate for candidate in plain() if candidate.kind in kinds]

        if rescan_interval is None:
            rescan_interval = inputs.hotplug_interval
        if upgrade_interval is None:
            upgrade_interval = inputs.hotplug_upgrade_interval
        if preference is None:
            preference = inputs.preference
        if fallback is None:
            from drivers.selection import PointerSource

            fallback = PointerSource
        self._discover = discover
        self._discover_kinds: KindDiscoverer = discover_kinds
        self.preference: tuple[str, ...] = tuple(dict.fromkeys(preference))
        self.upgrade_interval = upgrade_interval
        self._last_upgrade_scan: float | None = None
        #: (kind, path) of better candidates that failed to open or start.
        self._failed_upgrades: set[tuple[str, str]] = set()
        self._put: SampleSink = _discard
        self._fallback_factory = fallback
        self.rescan_interval = rescan_interval
        self._clock = clock
        self._on_notice = on_notice
        self._use_monitor = monitor
        self._monitor_interval = monitor_interval
        self.notices: deque[Notice] = deque(maxlen=32)
        self._lock = threading.RLock()
        self._sample_lock = threading.Lock()
        self._source: PenSource | None = None
        self._candidate: DeviceCandidate | None = None
        self._on_fallback = True
        self._last_sample: PenSample | None = None
        self._last_scan: float | None = None
        self._monitor: threading.Thread | None = None
        self._stopping = threading.Event()
        self._started = False

    # --- state -----------------------------------------------------------------

    @property
    def name(self) -> str:
        source = self._source
        return f"hot-plug: {source.name if source is not None else 'not started'}"

    @property
    def alive(self) -> bool:
        """True from :meth:`start` to :meth:`stop`: there is always the fallback."""
        return self._started and not self._stopping.is_set()

    @property
    def source(self) -> PenSource | None:
        return self._source

    @property
    def candidate(self) -> DeviceCandidate | None:
        """The device in use, or None while the fallback runs."""
        return None if self._on_fallback else self._candidate

    @property
    def on_fallback(self) -> bool:
        return self._on_fallback

    @property
    def pen_active(self) -> bool:
        """True while a tablet (not the fallback) is the input."""
        return self._started and not self._on_fallback

    def drain_notices(self) -> list[Notice]:
        """The notices queued since the last call, oldest first."""
        with self._lock:
            notices = list(self.notices)
            self.notices.clear()
        return notices

    # --- running ---------------------------------------------------------------

    def start(self, put: SampleSink) -> None:
        """Open the best device (or the fallback); samples go to ``put``."""
        if self._started:
            raise RuntimeError("HotplugInput is already started")
        self._put = put
        self._started = True
        with self._lock:
            if not self._try_devices(announce=False):
                self._use_fallback()
            self._last_scan = self._clock()
        if self._use_monitor:
            self._monitor = threading.Thread(
                target=self._monitor_loop,
                args=(self._monitor_interval,),
                name="hotplug",
                daemon=True,
            )
            self._monitor.start()

    def _monitor_loop(self, interval: float) -> None:
        while not self._stopping.wait(interval):
            try:
                self.poll()
            except Exception:  # the monitor must outlive any one driver's failure
                log.exception("hot-plug poll failed")

    def stop(self) -> None:
        self._stopping.set()
        monitor = self._monitor
        if monitor is not None and monitor is not threading.current_thread():
            monitor.join(timeout=2.0)
        with self._lock:
            self._release()

    def poll(self) -> None:
        """Check the current source; fall back or switch back as needed."""
        with self._lock:
            if self._stopping.is_set():
                return
            source = self._source
            if not self._on_fallback and source is not None and not _is_alive(source):
                reason = getattr(source, "reason", None)
                log.warning("%s went away: %s", source.name, reason or "no reason given")
                self._release()
                self._use_fallback()
                self._notice(NOTICE_UNPLUGGED)
                self._last_scan = self._clock()
                return
            now = self._clock()
            if self._on_fallback:
                if self._last_scan is None or now - self._last_scan >= self.rescan_interval:
                    self._last_scan = now
                    self._try_devices(announce=True)
            elif self.upgrade_interval > 0 and not self._pen_down():
                last = self._last_upgrade_scan
                if last is None or now - last >= self.upgrade_interval:
                    self._last_upgrade_scan = now
                    self._try_better()

    # --- internals ---------------------------------------------------------------

    def _forwarder(self, source_id: int) -> SampleSink:
        def forward(sample: PenSample) -> None:
            # Only the sample lock: the reader thread must never wait for the
            # main lock, which is held while its source is being stopped.
            with self._sample_lock:
                if id(self._source) != source_id:
                    return  # a source we already left
                self._last_sample = sample
                self._put(sample)

        return forward

    def _start(self, source: PenSource) -> None:
        with self._sample_lock:
            self._source = source
            self._last_sample = None
        source.start(self._forwarder(id(source)))

    def _try_devices(self, announce: bool) -> bool:
        try:
            candidates = self._discover()
        except Exception as error:
            log.warning("device discovery failed: %s", error)
            return False
        for candidate in candidates:
            if candidate.kind == "mouse":
                continue
            try:
                source = candidate.open()
            except Exception as error:
                log.warning("cannot open %s: %s", candidate.name, error)
                continue
            previous = self._source
            self._release()
            try:
                self._start(source)
            except Exception as error:
                log.warning("cannot start %s: %s", candidate.name, error)
                with self._sample_lock:
                    self._source = None
                _quiet_stop(source)
                if previous is not None:
                    self._use_fallback()
                continue
            self._candidate = candidate
            self._on_fallback = False
            self._last_upgrade_scan = self._clock()
            if announce:
                self._notice(connected_notice(candidate.name))
            log.info("using %s (%s)", candidate.name, candidate.path)
            return True
        return False

    def _pen_down(self) -> bool:
        with self._sample_lock:
            last = self._last_sample
        return last is not None and last.tip_down

    def better_kinds(self, kind: str) -> frozenset[str]:
        """The device kinds the preference ranks above ``kind`` (never the mouse)."""
        if kind not in self.preference:
            return frozenset()
        above = self.preference[: self.preference.index(kind)]
        return frozenset(other for other in above if other != "mouse")

    def _try_better(self) -> None:
        """Switch to a candidate of a better kind than the current one, if one starts."""
        current = self._candidate
        if current is None:
            return
        kinds = self.better_kinds(current.kind)
        if not kinds or (self._probes_all_kinds and current.kind == "serial"):
            return
        try:
            candidates = self._discover_kinds(kinds)
        except Exception as error:
            log.warning("device discovery failed: %s", error)
            return
        rank = {kind: index for index, kind in enumerate(self.preference)}
        present: set[tuple[str, str]] = set()
        better = sorted((c for c in candidates if c.kind in kinds), key=lambda c: rank[c.kind])
        for candidate in better:
            key = (candidate.kind, candidate.path)
            present.add(key)
            if key in self._failed_upgrades:
                continue
            source = self._open_and_start(candidate)
            if source is None:
                self._failed_upgrades.add(key)
                continue
            # The new source runs (its samples are dropped until it is
            # current); only now is the old one stopped, so a failure above
            # never leaves the visitor without the tablet in use.
            self._release()
            with self._sample_lock:
                self._source = source
                self._last_sample = None
            self._candidate = candidate
            log.info("switching to %s (%s)", candidate.name, candidate.path)
            self._notice(connected_notice(candidate.name))
            break
        # A device that went away may come back working: try it again then.
        self._failed_upgrades &= present

    def _open_and_start(self, candidate: DeviceCandidate) -> PenSource | None:
        try:
            source = candidate.open()
        except Exception as error:
            log.warning("cannot open %s: %s", candidate.name, error)
            return None
        try:
            source.start(self._forwarder(id(source)))
        except Exception as error:
            log.warning("cannot start %s: %s", candidate.name, error)
            _quiet_stop(source)
            return None
        return source

    def _use_fallback(self) -> None:
        self._candidate = None
        self._on_fallback = True
        self._start(self._fallback_factory())

    def _release(self) -> None:
        """Stop the current source, ending a stroke in progress with a pen-up."""
        with self._sample_lock:
            source, last = self._source, self._last_sample
            self._source = None
            self._last_sample = None
            if last is not None and last.tip_down:
                self._put(
                    replace(
                        last,
                        time=max(self._clock(), last.time),
                        tip_down=False,
                        pressure=0.0,
                        in_range=False,
                        arrival=0.0,
                    )
                )
        if source is not None:
            _quiet_stop(source)

    def _notice(self, notice: Notice) -> None:
        self.notices.append(notice)
        if self._on_notice is not None:
            try:
                self._on_notice(notice)
            except Exception:
                log.exception("notice callback failed")


def _is_alive(source: PenSource) -> bool:
    try:
        return bool(source.alive)
    except SourceGone:
        return False


def _quiet_stop(source: PenSource) -> None:
    try:
        source.stop()
    except Exception as error:  # a vanished device may fail to close
        log.debug("stopping %s: %s", source.name, error)


def _discover_from_settings(
    inputs: InputSettings, tablet: TabletSettings, surface_size: tuple[float, float]
) -> tuple[Callable[[], list[DeviceCandidate]], KindDiscoverer]:
    """Discovery over the built-in discoverers, as the settings describe it.

    Returns the discovery of every kind, and that of some kinds only (which
    runs only the discoverers that can find them).
    """
    from drivers.mapping import mapping_factory
    from drivers.selection import discover, discoverers_by_kind

    mapping = mapping_factory(
        surface_size,
        area=tablet.area,
        rotation=tablet.rotation,
        keep_aspect=tablet.keep_aspect,
        pressure_gamma=inputs.pressure_gamma,
        tip_threshold=inputs.tip_threshold,
    )
    preference = inputs.preference
    by_kind = discoverers_by_kind(mapping, inputs.serial_ports, hid_backend=inputs.hid_backend)

    def find() -> list[DeviceCandidate]:
        return discover(preference, mapping=mapping, discoverers=list(by_kind.values()))

    def find_kinds(kinds: Collection[str]) -> list[DeviceCandidate]:
        wanted = [kind for kind in preference if kind in kinds]
        chosen = [found for found_kinds, found in by_kind.items() if set(found_kinds) & set(kinds)]
        return discover(wanted, mapping=mapping, discoverers=chosen)

    return find, find_kinds


def _discard(sample: PenSample) -> None:
    """The sink before :meth:`HotplugInput.start`."""
