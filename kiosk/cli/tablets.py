"""``motion-doodles tablets [--json]``: every tablet the HID layer knows.

One line per tablet (vendor folder, ``vendor:product`` in hex, name, parser,
where its facts came from), from the profiles in ``drivers/data/tablets``
(:func:`drivers.hid.profiles.known_tablets`). A tablet not listed may still
work: a standard HID digitizer through its report descriptor, a UC-Logic
tablet (Huion, Gaomon, XP-Pen) through its parameter string, and on Linux
any tablet the kernel drives through evdev.

With ``--json`` stdout is one object::

    {"count": 243, "vendors": 5,
     "tablets": [{"vendor": "wacom", "vendor_id": "056a", "product_id": "0013",
                  "name": "...", "parser": "wacom-graphire", "source": "...",
                  "verified": "layout", "models": [...]}, ...]}
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from drivers.hid.profiles import ProfileError, known_tablets
from kiosk.errors import UnusableInput


def register(sub: Any) -> None:
    parser = sub.add_parser("tablets", help="list every tablet the HID layer knows")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    try:
        tablets = known_tablets()
    except ProfileError as error:
        raise UnusableInput(str(error)) from error
    if args.json:
        entries = [
            {
                "vendor": t.vendor,
                "vendor_id": f"{t.vendor_id:04x}",
                "product_id": f"{t.product_id:04x}",
                "name": t.name,
                "parser": t.parser,
                "source": t.source,
                "verified": t.verified,
                "models": list(t.models),
            }
            for t in tablets
        ]
        vendors = len({t.vendor_id for t in tablets})
        print(json.dumps({"count": len(entries), "vendors": vendors, "tablets": entries}))
        return 0
    for t in tablets:
        print(f"{t.vendor:<9} {t.vendor_id:04x}:{t.product_id:04x}  {t.parser:<18} {t.name}")
        print(f"{'':<9} {'':<9}  {'':<18} facts: {t.source}")
    print(f"{len(tablets)} tablets from {len({t.vendor_id for t in tablets})} vendors")
    return 0
