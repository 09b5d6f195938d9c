"""The controller registry: names, order from the settings, and a new motion as a plugin."""

from __future__ import annotations

import pytest

from kiosk.doodle import registry
from kiosk.doodle.controllers.base import Controller
from kiosk.doodle.interpret import interpret
from kiosk.doodle.model import DEFAULT_CONTROLLERS, MOTION_TYPES, DoodleSettings
from kiosk.errors import NotInterpretable, UnusableInput
from kiosk.settings import ConfigError, section_from_table
from tests.characters import make_cat
from tests.doodle.synthetic import DoodleBuilder

CAT = make_cat()


def test_every_motion_of_the_contract_has_a_controller_of_that_name() -> None:
    assert set(MOTION_TYPES) == set(DEFAULT_CONTROLLERS)
    for controller in registry.load_controllers(MOTION_TYPES):
        assert isinstance(controller, Controller)
    assert [c.name for c in registry.load_controllers(MOTION_TYPES)] == list(MOTION_TYPES)


def test_an_unknown_controller_is_a_configuration_error_naming_the_key() -> None:
    with pytest.raises(ValueError, match=r"controllers\[1\]: unknown controller 'leap'"):
        DoodleSettings(controllers=("stand", "leap"))
    with pytest.raises(ConfigError, match=r"doodle\.controllers"):
        section_from_table(DoodleSettings, {"controllers": ["trot", "nope"]}, "doodle")
    with pytest.raises(UnusableInput, match="unknown doodle controller"):
        registry.load_controllers(["nope"])


def test_the_configured_controllers_and_their_order_decide() -> None:
    bumps = DoodleBuilder().trot(steps=3).build().strokes
    only_walk = section_from_table(DoodleSettings, {"controllers": ["walk"]}, "doodle")
    assert only_walk.controllers == ("walk",)
    with pytest.raises(NotInterpretable):
        interpret(bumps, CAT, only_walk)
    assert [s.type for s in interpret(bumps, CAT)] == ["trot"]


def test_a_new_motion_is_one_module_and_a_line_of_configuration(monkeypatch) -> None:
    from kiosk import motions
    from tests.test_motions import HOP

    monkeypatch.setattr(motions, "MOTIONS", (*motions.MOTIONS, HOP))
    settings = DoodleSettings(controllers=("hop", *DEFAULT_CONTROLLERS))
    doodle = DoodleBuilder().trot(steps=1, lift=0.3).jump(apex=0.8).trot(steps=1, lift=0.3).build()
    assert [s.type for s in interpret(doodle.strokes, CAT)] == ["trot"]
    assert [s.type for s in interpret(doodle.strokes, CAT, settings)] == ["trot", "hop", "trot"]


def test_a_module_whose_controller_has_another_name_is_refused(monkeypatch) -> None:
    import dataclasses

    from kiosk import motions
    from tests.test_motions import HOP

    skip = dataclasses.replace(HOP, name="skip")
    monkeypatch.setattr(motions, "MOTIONS", (*motions.MOTIONS, skip))
    with pytest.raises(UnusableInput, match="is called 'hop'"):
        registry.load_controllers(["skip"])
