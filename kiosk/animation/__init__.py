"""Animation: key frames, Catmull-Rom splines, CCD inverse kinematics, foot plants, skinning (pure).

``kiosk.animation.model`` holds the result types (:class:`Pose`,
:class:`Animation`); the entry point is :func:`kiosk.animation.animate`
(``animate(character, segments, fps=60.0, speed=1.0) -> Animation``);
``kiosk.animation.skinning`` fits the drawn strokes onto a pose
(``bind(character) -> Skin``, ``Skin.deform(pose)``);
``kiosk.animation.streaming`` plays while the doodle is being drawn.
"""

from kiosk.animation import skinning, streaming
from kiosk.animation.animate import animate

__all__ = ["animate", "skinning", "streaming"]
