"""``python -m kiosk``: the same command line as ``motion-doodles``."""

from kiosk.cli import main

raise SystemExit(main())
