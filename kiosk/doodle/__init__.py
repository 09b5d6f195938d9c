"""Motion doodles: the motion sketch to a queue of controller segments (pure).

``kiosk.doodle.model`` holds :class:`~kiosk.doodle.model.Segment` and the
settings; ``kiosk.doodle.controllers`` one module per motion behind a small
recognise / consume interface and a registry; ``kiosk.doodle.interpret``
runs them over a doodle.
"""
