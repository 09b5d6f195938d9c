"""Drawing files: W3C InkML, the session recording (JSON Lines), and device recordings.

``kiosk.files.drawing.read_drawing`` reads any of them into strokes; the
modules here are the only place in ``kiosk`` (besides the app) that touches files.
"""
