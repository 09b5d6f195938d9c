"""Pen input: every device the kiosk can read, turned into :class:`PenSample` values.

Sub-modules, one per protocol or interface (see each docstring): HID report
descriptors and vendor report formats, serial digitizers, Linux evdev, the
mouse and touch fallback, device-recording files, device selection and
hot-plug. Nothing here imports the application (``kiosk``).
"""

from drivers.sample import PenSample

__all__ = ["PenSample"]
