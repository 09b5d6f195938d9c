"""One module per motion controller, each exposing ``CONTROLLER`` (see :mod:`.base`).

A new motion is one new module here with a ``CONTROLLER`` that satisfies
:class:`~kiosk.doodle.controllers.base.Controller`, one line in
:data:`kiosk.doodle.registry.CONTROLLER_MODULES` and its name in the
``doodle.controllers`` setting.
"""
