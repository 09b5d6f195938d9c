"""Fake serial tablets on a pseudo-terminal: they answer the set-up commands like real ones.

The test opens ``tablet.path`` (the pty's slave side) exactly as it would
``/dev/ttyS0``; a thread on the master side reads the commands and answers.
``answering = False`` makes the tablet go silent (a hung device);
:meth:`FakeTablet.close` hangs up the line (an unplugged adapter).
"""

from __future__ import annotations

import contextlib
import os
import select
import threading
import time
import tty
from collections.abc import Callable

from drivers.serial import isdv4


class FakeTablet:
    def __init__(self) -> None:
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        tty.setraw(self._master)
        self.path = os.ttyname(self._slave)
        self.answering = True
        self.sampling = False
        self.commands: list[bytes] = []
        self._closed = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def _serve(self) -> None:
        pending = b""
        while not self._closed.is_set():
            try:
                ready, _, _ = select.select([self._master], [], [], 0.01)
                if not ready:
                    continue
                data = os.read(self._master, 1024)
            except OSError:
                return
            if not self.answering:
                continue
            pending = self.handle(pending + data)

    def handle(self, data: bytes) -> bytes:
        """Answer the complete commands in ``data``; return what is left over."""
        raise NotImplementedError

    def write(self, data: bytes) -> None:
        with self._lock:
            if not self._closed.is_set():
                os.write(self._master, data)

    def send(self, data: bytes) -> bool:
        """Send pen packets if the tablet is sampling and answering; True if sent."""
        if self.sampling and self.answering:
            self.write(data)
            return True
        return False

    def close(self) -> None:
        self._closed.set()
        self._thread.join(timeout=1.0)
        for fd in (self._master, self._slave):
            with contextlib.suppress(OSError):
                os.close(fd)


class FakeIsdv4Tablet(FakeTablet):
    def __init__(self, query: isdv4.Isdv4Query) -> None:
        self.query = query
        super().__init__()

    def handle(self, data: bytes) -> bytes:
        for byte in data:
            command = bytes((byte,))
            self.commands.append(command)
            if command == isdv4.COMMAND_STOP:
                self.sampling = False
            elif command == isdv4.COMMAND_START:
                self.sampling = True
            elif command == isdv4.COMMAND_QUERY:
                self.write(isdv4.encode_query_reply(self.query))
        return b""


class FakeProtocol4Tablet(FakeTablet):
    model = b"~#KT-0405-R00 V1.3-2\r"
    coordinates = b"~C20320,15240\r"
    config = b"~RE202C900,002,02,1270,1270\r"

    def handle(self, data: bytes) -> bytes:
        *lines, rest = data.split(b"\r")
        for line in lines:
            command = line.strip(b"\n ")
            self.commands.append(command)
            if command.endswith(b"~#"):
                self.write(self.model)
            elif command.endswith(b"~C"):
                self.write(self.coordinates)
            elif command.endswith(b"~R"):
                self.write(self.config)
            elif command.endswith(b"ST"):
                self.sampling = True
            elif command.endswith(b"SP"):
                self.sampling = False
        return rest


def wait_until(condition: Callable[[], bool], timeout: float = 5.0) -> bool:
    """Poll ``condition`` until it holds (True) or ``timeout`` passes (False)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.005)
    return condition()
