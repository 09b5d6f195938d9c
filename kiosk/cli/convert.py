"""``motion-doodles convert``: see the contract (``shared/spec/contract.md``)."""

from __future__ import annotations

import argparse
from typing import Any

from kiosk.errors import UnusableInput


def register(sub: Any) -> None:
    parser = sub.add_parser("convert", help="(not built yet)")
    parser.add_argument("rest", nargs=argparse.REMAINDER)
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    raise UnusableInput("this command is not built yet")
