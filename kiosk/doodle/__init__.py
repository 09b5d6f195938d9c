"""Motion doodles: the motion sketch to a queue of controller segments (pure).

``kiosk.doodle.model`` holds :class:`~kiosk.doodle.model.Segment` and the
settings; ``kiosk.doodle.path`` turns strokes into one even pen path;
``kiosk.doodle.pieces`` cuts it into holds, loops and arcs;
``kiosk.doodle.controllers`` holds one module per motion behind a small
recognise / consume interface, listed in ``kiosk.doodle.registry``;
``kiosk.doodle.interpret`` runs them over a doodle (``interpret``,
``interpret_partial``, ``DoodleInterpreter``); ``kiosk.doodle.style`` gives
each segment type its colour and label for the kiosk.

Nothing here imports pygame, reads files or looks at a clock: time comes
with the strokes. This package imports nothing itself, so that the
configuration can read ``DoodleSettings`` cheaply.
"""
