"""DoodleSettings: every threshold documented, defaults in range, readable from TOML tables."""

from __future__ import annotations

import pytest

from drivers.schema import field_docs
from kiosk.doodle.model import DoodleSettings
from kiosk.settings import ConfigError, section_from_table, section_to_table


def test_every_setting_is_documented_and_its_default_in_range() -> None:
    for field in field_docs(DoodleSettings):
        assert len(field.description) > 20, field.name
        if field.bounds:
            low, high = (float(v) for v in field.bounds.removeprefix("Range ")[:-1].split(" to "))
            assert low <= field.default <= high, field.name
        else:
            assert isinstance(field.default, tuple), field.name
    # The schema's ranges are enforced: each default is also what a table without the key gives.
    assert section_from_table(DoodleSettings, {}, "doodle") == DoodleSettings()


def test_the_contract_defaults() -> None:
    settings = DoodleSettings()
    assert settings.jump_line_factor == 1.0
    assert settings.ground_tolerance == 0.08
    assert settings.gallop_spacing == 1.2
    assert settings.stand_tolerance == 0.05
    assert settings.stand_min_time == 0.4


def test_settings_round_trip_through_a_table() -> None:
    table = section_to_table(DoodleSettings(arc_min_height=0.2, controllers=("trot", "walk")))
    again = section_from_table(DoodleSettings, table, "doodle")
    assert again == DoodleSettings(arc_min_height=0.2, controllers=("trot", "walk"))


def test_a_value_out_of_range_names_the_key() -> None:
    with pytest.raises(ConfigError, match=r"doodle\.loop_min_area"):
        section_from_table(DoodleSettings, {"loop_min_area": -1.0}, "doodle")


def test_a_ground_band_over_the_jump_line_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"doodle\.ground_tolerance"):
        section_from_table(
            DoodleSettings, {"ground_tolerance": 0.6, "jump_line_factor": 0.5}, "doodle"
        )


@pytest.mark.parametrize(
    ("controllers", "key"),
    [([], "doodle.controllers"), (["trot", "walk", "trot"], "doodle.controllers[2]")],
)
def test_controllers_must_be_a_list_without_repeats(controllers: list[str], key: str) -> None:
    with pytest.raises(ConfigError) as caught:
        section_from_table(DoodleSettings, {"controllers": controllers}, "doodle")
    assert f"{key}:" in str(caught.value)
