"""The one table of motions: everything reads it, and a new motion is one entry + two modules."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import tomllib
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from kiosk import motions
from kiosk.animation import animate
from kiosk.animation.controllers import load_animators
from kiosk.animation.plan import CONTROLLERS
from kiosk.app.screens.common import motion_colour
from kiosk.app.texts import load_texts
from kiosk.doodle import registry
from kiosk.doodle.interpret import interpret
from kiosk.doodle.model import DEFAULT_CONTROLLERS, MOTION_TYPES, DoodleSettings, Segment
from kiosk.doodle.style import segment_style
from tests.characters import make_cat
from tests.doodle.synthetic import DoodleBuilder

ROOT = Path(__file__).resolve().parent.parent
CAT = make_cat()
HOP = motions.Motion(
    name="hop",
    doodle="tests.doodle.hop_controller",
    animator="tests.animation.hop_animator",
    colour=(86, 180, 233),
    label="motions.hop",
    text="hop",
    travels=True,
)


def test_the_table_holds_the_contracts_motions_once_each() -> None:
    assert sorted(motions.names()) == sorted(["stand", "walk", "trot", "gallop", "jump", "sit"])
    assert len(set(motions.names())) == len(motions.MOTIONS)
    assert MOTION_TYPES == DEFAULT_CONTROLLERS == motions.names()
    assert DoodleSettings().controllers == motions.names()
    assert len({m.colour for m in motions.MOTIONS}) == len(motions.MOTIONS)
    for entry in motions.MOTIONS:
        assert importlib.util.find_spec(entry.doodle) is not None, entry.doodle
        assert importlib.util.find_spec(entry.animator) is not None, entry.animator
        assert entry.name in CONTROLLERS
        assert registry.load_controllers([entry.name])[0].name == entry.name
        assert segment_style(entry.name).colour == entry.colour == motion_colour(entry.name)


def test_every_motion_is_labelled_in_every_language() -> None:
    for path in sorted((ROOT / "config" / "locale").glob("*.toml")):
        table = tomllib.loads(path.read_text(encoding="utf-8"))
        for entry in motions.MOTIONS:
            section, key = entry.label.split(".")
            assert key in table[section], f"{path.name}: no {entry.label}"
    assert load_texts("de").motion("walk") != "walk"


def test_the_screens_use_the_colour_blind_safe_palette() -> None:
    # The old red and green pair is gone: walk is the palette's bluish green, gallop its pink.
    assert motion_colour("walk") == (0, 158, 115)
    assert motion_colour("gallop") == (204, 121, 167)
    screens = ROOT / "kiosk" / "app" / "screens"
    assert "MOTION_COLORS" not in "".join(p.read_text() for p in screens.glob("*.py"))


def test_footholds_and_travel_come_from_the_table() -> None:
    trot = Segment("trot", 0.0, 1.0, 0.0, 100.0, footholds=(20.0, 60.0))
    sit = Segment("sit", 0.0, 1.0, 0.0, 0.0, footholds=(20.0,))
    assert trot.to_json()["footholds"] == [20.0, 60.0]
    assert "footholds" not in sit.to_json()
    assert motions.travels("walk") and not motions.travels("sit")
    assert not motions.travels("nothing") and motions.motion("nothing") is None


def test_the_table_is_pure_data() -> None:
    code = (
        "import sys, kiosk.motions; "
        "print(sorted(m for m in ('pygame', 'numpy', 'kiosk.doodle', 'kiosk.animation') "
        "if m in sys.modules))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"


@pytest.fixture
def hop(monkeypatch: pytest.MonkeyPatch) -> Iterator[motions.Motion]:
    """The table with one more motion, "hop", whose two controllers live in the tests."""
    monkeypatch.setattr(motions, "MOTIONS", (HOP, *motions.MOTIONS))
    yield HOP
    CONTROLLERS.pop("hop", None)
    sys.modules.pop(HOP.animator, None)


def test_a_new_motion_is_one_entry_and_its_two_controllers(hop: motions.Motion) -> None:
    settings = DoodleSettings(controllers=motions.names())
    doodle = DoodleBuilder().trot(steps=1, lift=0.3).jump(apex=0.8).trot(steps=1, lift=0.3).build()
    assert [s.type for s in interpret(doodle.strokes, CAT)] == ["trot"]
    segments = interpret(doodle.strokes, CAT, settings)
    assert [s.type for s in segments] == ["trot", "hop", "trot"]
    assert "hop" in load_animators()
    animation = animate(CAT, segments, fps=30.0)
    hopping = [p for p in animation.frames if p.segment == 1]
    assert hopping, "the hop has frames"
    root = np.array([p.joints[0] for p in hopping])
    assert np.ptp(root[:, 0]) > 1.0 and np.ptp(root[:, 1]) > 1.0  # it moves along, and up
    assert segment_style("hop").colour == motion_colour("hop") == hop.colour
    assert load_texts("en").motion("hop") == "hop"
    unknown = segment_style("leap")
    assert unknown.colour not in {m.colour for m in motions.MOTIONS}
