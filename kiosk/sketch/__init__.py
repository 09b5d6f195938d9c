"""Character sketching: twelve strokes to a labelled 26-joint skeleton (pure).

``kiosk.sketch.model`` names the parts and joints and holds the result type,
:class:`~kiosk.sketch.model.Character`; ``kiosk.sketch.recognize`` reads a
drawing into one.
"""
