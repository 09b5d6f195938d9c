"""Serial pen digitizers read through pyserial: Wacom ISDV4 (TabletPC) and Wacom Protocol IV.

:mod:`drivers.serial.isdv4` and :mod:`drivers.serial.protocol4` are pure
stream decoders (bytes in, :class:`~drivers.raw.RawPenFrame` out) that
resynchronise on the sync bit after garbage; :mod:`drivers.serial.device`
opens a port, queries the tablet and runs the reader thread.
"""
