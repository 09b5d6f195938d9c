"""Animation: key frames, Catmull-Rom splines, CCD inverse kinematics, foot plants, skinning (pure).

``kiosk.animation.model`` holds the result types (:class:`Pose`,
:class:`Animation`); the entry point is ``kiosk.animation.animate``.
"""
