"""One module per motion controller, each exposing ``CONTROLLER`` (see :mod:`.base`).

A new motion is one new module here with a ``CONTROLLER`` that satisfies
:class:`~kiosk.doodle.controllers.base.Controller`, its animator in
:mod:`kiosk.animation.controllers`, and one entry in :data:`kiosk.motions.MOTIONS`.
"""
