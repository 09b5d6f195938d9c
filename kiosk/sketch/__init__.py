"""Character sketching: twelve strokes to a labelled 26-joint skeleton (pure).

- ``kiosk.sketch.model``: part and joint names, bones, :class:`~kiosk.sketch.model.Character`,
  :class:`~kiosk.sketch.model.RecognitionSettings`;
- ``kiosk.sketch.geometry``: principal axes and oriented boxes of strokes, how links touch;
- ``kiosk.sketch.labels``: which stroke is which part, read by the drawing's structure;
- ``kiosk.sketch.skeleton``: joints and the 26-joint skeleton of a labelled drawing;
- ``kiosk.sketch.recognize``: :func:`~kiosk.sketch.recognize.recognize`, the entry point;
- ``kiosk.sketch.progress``: :func:`~kiosk.sketch.progress.describe_progress`, live
  feedback at every pen-up.

Nothing here imports pygame, touches files or reads a clock.
"""
