"""``motion-doodles tablets``: every known tablet, with its parser and where its facts came from."""

from __future__ import annotations

import json

import pytest

from drivers.hid.parsers import PARSERS
from kiosk.cli import main


def test_tablets_json_lists_at_least_200_from_4_vendors(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tablets", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    tablets = listing["tablets"]
    assert listing["count"] == len(tablets) >= 200
    assert listing["vendors"] >= 4 and len({t["vendor_id"] for t in tablets}) >= 4
    assert all(t["parser"] in PARSERS and t["source"] and t["name"] for t in tablets)
    ids = [(t["vendor_id"], t["product_id"]) for t in tablets]
    assert len(ids) == len(set(ids))
    by_id = {(t["vendor_id"], t["product_id"]): t for t in tablets}
    # The current models the issue names, and one of each older family.
    assert by_id[("056a", "0374")]["parser"] == "wacom-generic"  # Intuos CTL-4100
    assert by_id[("056a", "0013")]["parser"] == "wacom-graphire"  # Graphire3
    assert by_id[("056a", "00ce")]["parser"] == "wacom-dtu"  # DTU-2231
    assert by_id[("056a", "00fb")]["parser"] == "wacom-dtus"  # DTU-1031
    assert any(t["vendor_id"] == "28bd" and t["parser"] == "ugee-v2" for t in tablets)


def test_tablets_text_has_one_line_per_tablet_and_a_total(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["tablets"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-1].endswith("vendors") and int(lines[-1].split()[0]) >= 200
    assert any("056a:0013" in line and "wacom-graphire" in line for line in lines)
    assert sum("facts:" in line for line in lines) == int(lines[-1].split()[0])
