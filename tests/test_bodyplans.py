"""Body plans as data: every species file loads, the contract's sizes, mixes and bad names."""

from __future__ import annotations

import pytest

from kiosk import bodyplans
from kiosk.animation.body import DEFAULT_BODY, blend
from kiosk.errors import UnusableInput


def test_every_species_file_gives_walk_trot_and_gallop() -> None:
    table = bodyplans.species_table()
    assert {"cat", "dog", "horse"} <= set(table)
    for species in table.values():
        for plan in species.forms.values():
            assert {"walk", "trot", "gallop"} <= set(plan.gaits)
            assert plan.species == species.name
            for gait in plan.gaits.values():
                assert 0.0 < gait.duty < 1.0
        assert len(species.looks) == len(species.forms)


def test_typical_sizes_are_the_contracts() -> None:
    sizes = {name: bodyplans.body_for(name).standing_height_m for name in bodyplans.names()}
    assert sizes["cat"] == 0.30
    assert sizes["kitten"] == 0.16
    assert sizes["dachshund"] == 0.26
    assert sizes["horse"] == 1.60
    assert bodyplans.body_for("kitten").species == "cat"
    assert bodyplans.body_for("dachshund").species == "dog"


def _order(footfall: dict[str, float]) -> list[str]:
    return sorted(footfall, key=lambda leg: footfall[leg])


def test_gallops_rotary_for_cats_and_dogs_transverse_for_horses() -> None:
    # near = left for an animal facing right: LH RH RF LF is rotary, LH RH LF RF transverse.
    rotary = ["rear_near", "rear_far", "fore_far", "fore_near"]
    transverse = ["rear_near", "rear_far", "fore_near", "fore_far"]
    assert _order(dict(bodyplans.body_for("cat").gaits["gallop"].footfall)) == rotary
    assert _order(dict(bodyplans.body_for("dog").gaits["gallop"].footfall)) == rotary
    horse = bodyplans.body_for("horse")
    assert _order(dict(horse.gaits["gallop"].footfall)) == transverse
    assert horse.locks_carpus and horse.spine_stiffness > bodyplans.body_for("cat").spine_stiffness
    canter = horse.gaits["canter"].footfall
    assert len({round(v, 6) for v in canter.values()}) == 3  # three beats
    assert horse.gaits["trot"].duty < 0.5  # a trot with flight


def test_the_default_body_is_the_cat_file() -> None:
    cat = bodyplans.body_for("cat")
    assert DEFAULT_BODY.standing_height_m == cat.standing_height_m
    for name in ("walk", "trot", "gallop"):
        assert dict(DEFAULT_BODY.gaits[name].footfall) == dict(cat.gaits[name].footfall)
        assert DEFAULT_BODY.gaits[name].duty == cat.gaits[name].duty


def test_a_mix_blends_sizes_and_takes_the_heavier_footfalls() -> None:
    cat, horse = bodyplans.body_for("cat"), bodyplans.body_for("horse")
    mix = bodyplans.choose(mix="cat:0.3,horse:0.7")
    assert mix.mix == pytest.approx({"cat": 0.3, "horse": 0.7})
    assert mix.standing_height_m == pytest.approx(0.3 * 0.30 + 0.7 * 1.60)
    assert dict(mix.gaits["gallop"].footfall) == dict(horse.gaits["gallop"].footfall)
    assert cat.spine_stiffness < mix.spine_stiffness < horse.spine_stiffness
    assert "canter" in mix.gaits
    # Weights are normalised.
    assert bodyplans.choose(mix="cat:3,horse:7").standing_height_m == pytest.approx(
        mix.standing_height_m
    )
    assert bodyplans.mix_json(mix) == {"cat": 0.3, "horse": 0.7}
    assert bodyplans.mix_json(cat) == "cat"
    with pytest.raises(ValueError):
        blend([])
    with pytest.raises(ValueError):
        blend([(cat, 0.0)])


@pytest.mark.parametrize(
    "text",
    ["", "cat", "cat:", "cat:x", "cat:0", "cat:-1", "cat:nan", "cat:1e309", "unicorn:1", "cat:1,,"],
)
def test_a_bad_mix_is_unusable_input_naming_the_problem(text: str) -> None:
    with pytest.raises(UnusableInput) as error:
        bodyplans.parse_mix(text)
    assert "\n" not in error.value.message


def test_an_unknown_species_names_the_known_ones() -> None:
    with pytest.raises(UnusableInput, match=r"unknown species 'unicorn'.*horse"):
        bodyplans.body_for("unicorn")


def test_a_species_guess_keeps_its_form() -> None:
    from kiosk.sketch.species import SpeciesGuess

    like = SpeciesGuess("dog", "dachshund", {"dog": 1.0}, {})
    assert bodyplans.body_for("dog", like).form == "dachshund"
    assert bodyplans.body_for("dog").form == "dog"
    assert bodyplans.choose(like=like).form == "dachshund"
    assert bodyplans.choose(species="horse", like=like).form == "horse"


def test_adding_a_species_is_adding_a_file() -> None:
    text = (bodyplans.package_data("kiosk", "species") / "dog.toml").read_text()
    goat = text.replace('species = "dog"', 'species = "goat"')
    species = bodyplans.parse_species(goat, "goat.toml")
    assert species.name == "goat"
    assert {look.species for look in species.looks} == {"goat"}
    with pytest.raises(ValueError, match="gait"):
        bodyplans.parse_species(text.replace("[gaits.trot]", "[gaits.amble]"), "bad.toml")


@pytest.mark.parametrize("weight", ["0", "-1", "nan", "inf", "1e309"])
def test_a_weight_that_is_not_a_positive_finite_number_says_so(weight: str) -> None:
    with pytest.raises(UnusableInput, match="weight of cat must be a positive finite number"):
        bodyplans.parse_mix(f"cat:{weight},horse:1")
