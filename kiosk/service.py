"""Talking to the service manager: sd_notify over a datagram socket, with the standard library.

Under systemd (``Type=notify``) ``$NOTIFY_SOCKET`` names a Unix datagram
socket; a path starting with ``@`` is in the abstract namespace (the ``@``
becomes a NUL byte). Messages are ``KEY=value`` lines: ``READY=1`` once the
first frame is shown, ``WATCHDOG=1`` at least every half of
``$WATCHDOG_USEC`` (when ``$WATCHDOG_PID`` is set it must be our pid),
``STOPPING=1`` on the way out and ``STATUS=...`` for ``systemctl status``.

Without ``$NOTIFY_SOCKET`` every method does nothing, so the kiosk runs the
same outside systemd. A failed send is logged once and never raised: the
service manager going away must not take the kiosk down.
"""

from __future__ import annotations

import logging
import os
import socket
import time
from collections.abc import Mapping

__all__ = ["Notifier"]

log = logging.getLogger(__name__)


class Notifier:
    """sd_notify messages to ``address`` (``None``: a notifier that does nothing).

    ``watchdog_interval`` is ``$WATCHDOG_USEC`` in seconds (``None`` when the
    service has no watchdog); :meth:`watchdog` pings at half of it.
    """

    def __init__(self, address: str | None, watchdog_interval: float | None = None) -> None:
        self.address = address
        self.watchdog_interval = watchdog_interval
        self.ready_sent = False
        self._last_ping: float | None = None
        self._socket: socket.socket | None = None
        self._warned = False

    @classmethod
    def from_environment(cls, environ: Mapping[str, str] | None = None) -> Notifier:
        """The notifier systemd asked for through the environment (a no-op one outside it)."""
        env = os.environ if environ is None else environ
        address = env.get("NOTIFY_SOCKET") or None
        interval: float | None = None
        usec = env.get("WATCHDOG_USEC", "")
        pid = env.get("WATCHDOG_PID", "")
        if usec.isdigit() and int(usec) > 0 and (not pid or pid == str(os.getpid())):
            interval = int(usec) / 1_000_000
        return cls(address, interval)

    @property
    def enabled(self) -> bool:
        return self.address is not None

    def send(self, message: str) -> bool:
        """Send one datagram; True when it went out (False without a socket or on error)."""
        if self.address is None:
            return False
        target = self.address
        if target.startswith("@"):
            target = "\0" + target[1:]
        try:
            if self._socket is None:
                self._socket = socket.socket(
                    socket.AF_UNIX, socket.SOCK_DGRAM | socket.SOCK_CLOEXEC
                )
            self._socket.sendto(message.encode("utf-8"), target)
        except OSError as error:
            if not self._warned:
                log.warning("sd_notify to %s failed: %s", self.address, error)
                self._warned = True
            return False
        return True

    def ready(self) -> None:
        """``READY=1``, once: the first frame is on the screen."""
        if not self.ready_sent:
            self.ready_sent = True
            self.send("READY=1")

    def watchdog(self, now: float | None = None) -> bool:
        """``WATCHDOG=1`` when half the watchdog interval has passed since the last one.

        ``now`` is monotonic seconds (the clock's own when omitted). Returns
        True when a ping was sent.
        """
        if self.watchdog_interval is None or self.address is None:
            return False
        moment = time.monotonic() if now is None else now
        if self._last_ping is not None and moment - self._last_ping < self.watchdog_interval / 2:
            return False
        self._last_ping = moment
        return self.send("WATCHDOG=1")

    def status(self, text: str) -> None:
        """``STATUS=text`` (one line) for ``systemctl status``."""
        self.send("STATUS=" + " ".join(text.split()))

    def stopping(self) -> None:
        self.send("STOPPING=1")

    def close(self) -> None:
        if self._socket is not None:
            self._socket.close()
            self._socket = None
