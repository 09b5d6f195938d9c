"""HID tablets: report descriptors, the generic digitizer, vendor formats, profiles, devices.

Modules: :mod:`~drivers.hid.descriptor` (report descriptor parser),
:mod:`~drivers.hid.usages` (usage tables, data), :mod:`~drivers.hid.digitizer`
(standard HID pens and touch), :mod:`~drivers.hid.wacom` and
:mod:`~drivers.hid.uclogic` (vendor report formats), :mod:`~drivers.hid.profiles`
(``config/tablets`` files), :mod:`~drivers.hid.parser_names` (the names a
profile may give, which the profiles check without importing the parsers),
:mod:`~drivers.hid.parsers` (the parser registry)
and :mod:`~drivers.hid.device` (live tablets through hidapi). Nothing here
imports the application.
"""
