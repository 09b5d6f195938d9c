"""Pen input: every device the kiosk can read, turned into :class:`PenSample` values.

Sub-modules, one per protocol or interface (see each docstring): HID report
descriptors and vendor report formats, serial digitizers, Linux evdev, the
mouse and touch fallback, device-recording files, device selection and
hot-plug. Nothing here imports the application (``kiosk``).
"""

import os as _os

# pygame prints a banner on stdout when imported; command output must stay clean.
_os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")


from drivers.sample import PenSample

__all__ = ["PenSample"]
