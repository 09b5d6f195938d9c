"""The application: the fixed-rate pygame loop, the screens, and drawing.

Not pure: this is where pygame, files and clocks live. It drives the pure
core (``kiosk.strokes``, ``kiosk.sketch``, ``kiosk.doodle``, ``kiosk.animation``).
"""
