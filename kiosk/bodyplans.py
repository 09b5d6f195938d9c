"""The species' body plans, read from their data files, and what picks one for an animation.

Each species is one TOML file in ``config/species/`` (package data: found as
``kiosk/data/species`` through :func:`drivers.datafiles.package_data`, that
is :mod:`importlib.resources`): its gaits, spine stiffness, head and tail
carriage, carpus lock and joint limits, and one ``[[forms]]`` entry per
drawn form (``cat`` and ``kitten``; ``dog`` and ``dachshund``) with the
form's typical standing height, mass and look (how it is drawn: the
prototype :func:`kiosk.sketch.species.classify` compares a drawing with).
Adding a species is adding a file.

Names a visitor or a command line may give are species (``cat``) and forms
(``kitten``). :func:`parse_mix` reads ``cat:0.3,horse:0.7``;
:func:`choose` turns a guess, a ``--species`` and a ``--mix`` into the
:class:`~kiosk.animation.body.BodyPlan` the animation gets.

This module reads files: it stays outside the pure core, which only ever
sees the plain dataclasses.
"""

from __future__ import annotations

import functools
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from drivers.datafiles import package_data
from kiosk.animation.body import GAIT_NAMES, BodyPlan, Gait, blend
from kiosk.errors import UnusableInput
from kiosk.sketch.model import LEG_NAMES, Character
from kiosk.sketch.species import MEASURES, Look, SpeciesGuess, classify

__all__ = [
    "Species",
    "body_for",
    "choice_of",
    "choose",
    "for_choice",
    "guess",
    "looks",
    "mix_json",
    "names",
    "parse_mix",
    "species_table",
]

_GAIT_FIELDS = {f.name for f in fields(Gait)}
_PLAN_KEYS = {
    "spine_stiffness",
    "head_carriage",
    "head_steadiness",
    "tail_carriage",
    "tail_sway",
    "carpus_locked",
    "canter_below_froude",
    "trot_above_froude",
    "gallop_above_froude",
}


@dataclass(frozen=True)
class Species:
    """One species file: a body plan per form (the first is the species' own size) and looks."""

    name: str
    forms: Mapping[str, BodyPlan]
    looks: tuple[Look, ...]

    @property
    def default(self) -> BodyPlan:
        return next(iter(self.forms.values()))


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{where}: expected a number, got {value!r}")
    return float(value)


def _gait(table: Mapping[str, Any], where: str) -> Gait:
    unknown = set(table) - _GAIT_FIELDS
    if unknown:
        raise ValueError(f"{where}: unknown keys {sorted(unknown)}")
    footfall = table.get("footfall", {})
    if set(footfall) != set(LEG_NAMES):
        raise ValueError(f"{where}.footfall: must give a phase for each of {list(LEG_NAMES)}")
    values: dict[str, Any] = {"footfall": {k: _number(footfall[k], where) for k in LEG_NAMES}}
    for key, value in table.items():
        if key == "footfall":
            continue
        if key in ("lead",):
            values[key] = str(value)
        elif key in ("bobs_per_cycle", "touches_per_cycle"):
            values[key] = int(value)
        else:
            values[key] = _number(value, f"{where}.{key}")
    return Gait(**values)


def parse_species(text: str, source: str = "<species>") -> Species:
    """One species from its TOML text (see the module docstring); ``ValueError`` if malformed."""
    data = tomllib.loads(text)
    name = str(data["species"])
    gaits = {g: _gait(t, f"{source}: gaits.{g}") for g, t in data.get("gaits", {}).items()}
    for g in gaits:
        if g not in GAIT_NAMES:
            raise ValueError(f"{source}: unknown gait {g!r}")
    for needed in ("walk", "trot", "gallop"):
        if needed not in gaits:
            raise ValueError(f"{source}: no {needed} gait")
    common = {k: _number(data[k], f"{source}: {k}") for k in _PLAN_KEYS if k in data}
    limits = {
        str(k): (_number(v[0], source), _number(v[1], source))
        for k, v in data.get("joint_limits", {}).items()
    }
    forms: dict[str, BodyPlan] = {}
    found: list[Look] = []
    for entry in data.get("forms", []):
        form = str(entry["form"])
        plan = BodyPlan(
            species=name,
            form=form,
            standing_height_m=_number(entry["standing_height_m"], f"{source}: {form}"),
            mass_kg=_number(entry["mass_kg"], f"{source}: {form}"),
            gaits=gaits,
            joint_limits=limits,
            mix={form: 1.0},
            **common,
        )
        if plan.standing_height_m <= 0.0:
            raise ValueError(f"{source}: {form}: standing height must be positive")
        forms[form] = plan
        look = entry.get("look", {})
        unknown = set(look) - set(MEASURES)
        if unknown:
            raise ValueError(f"{source}: {form}: unknown look measures {sorted(unknown)}")
        found.append(
            Look(
                species=name,
                form=form,
                measures={
                    k: (_number(v[0], source), _number(v[1], source)) for k, v in look.items()
                },
                prior=_number(entry.get("prior", 1.0), source),
            )
        )
    if not forms:
        raise ValueError(f"{source}: no [[forms]]")
    return Species(name=name, forms=forms, looks=tuple(found))


@functools.cache
def species_table() -> dict[str, Species]:
    """Every species of the package's data files, by name (read once)."""
    out: dict[str, Species] = {}
    for path in sorted(package_data("kiosk", "species").glob("*.toml")):
        species = parse_species(path.read_text(encoding="utf-8"), path.name)
        out[species.name] = species
    return out


def looks() -> list[Look]:
    """Every form's look, for :func:`kiosk.sketch.species.classify`."""
    return [look for species in species_table().values() for look in species.looks]


def names() -> list[str]:
    """Every name :func:`body_for` knows: species, then forms that are not species."""
    table = species_table()
    forms = [f for s in table.values() for f in s.forms if f not in table]
    return [*table, *forms]


def guess(character: Character) -> SpeciesGuess:
    """The species the drawing looks like (see :mod:`kiosk.sketch.species`)."""
    return classify(character, looks())


def body_for(name: str, like: SpeciesGuess | None = None) -> BodyPlan:
    """The body plan called ``name`` (a species or a form); ``UnusableInput`` if unknown.

    A species name keeps the guessed form when the guess is of that species
    (a drawn dachshund played as ``dog`` stays dachshund-sized).
    """
    table = species_table()
    key = name.strip().lower()
    if key in table:
        species = table[key]
        if like is not None and like.species == key and like.form in species.forms:
            return species.forms[like.form]
        return species.default
    for species in table.values():
        if key in species.forms:
            return species.forms[key]
    raise UnusableInput(f"unknown species {name!r} (known: {', '.join(names())})")


def parse_mix(text: str) -> list[tuple[str, float]]:
    """``cat:0.3,horse:0.7`` as ``[("cat", 0.3), ("horse", 0.7)]``; ``UnusableInput`` if bad.

    Names must be known (:func:`names`), weights positive finite numbers.
    """
    out: list[tuple[str, float]] = []
    items = [item.strip() for item in text.split(",")]
    if not text.strip() or any(not item for item in items):
        raise UnusableInput(f"--mix {text!r}: expected NAME:WEIGHT,NAME:WEIGHT")
    for item in items:
        name, colon, weight_text = item.partition(":")
        if not colon or not name.strip():
            raise UnusableInput(f"--mix {text!r}: {item!r} is not NAME:WEIGHT")
        try:
            weight = float(weight_text)
        except ValueError:
            raise UnusableInput(f"--mix {text!r}: weight {weight_text!r} is not a number") from None
        if not (math.isfinite(weight) and weight > 0.0):
            raise UnusableInput(
                f"--mix {text!r}: weight of {name.strip()} must be a positive finite number"
            )
        body_for(name)  # raises for an unknown name
        out.append((name.strip().lower(), weight))
    return out


def choose(
    character: Character | None = None,
    species: str | None = None,
    mix: str | list[tuple[str, float]] | None = None,
    like: SpeciesGuess | None = None,
) -> BodyPlan:
    """The body plan to animate with: ``mix`` if given, else ``species``, else the guess.

    ``like`` is the drawing's guess (made from ``character`` when missing and
    needed).
    """
    if mix is not None:
        pairs = parse_mix(mix) if isinstance(mix, str) else mix
        if like is None and character is not None:
            like = guess(character)
        return blend([(body_for(name, like), weight) for name, weight in pairs])
    if like is None and character is not None:
        like = guess(character)
    if species is not None:
        return body_for(species, like)
    if like is None:
        return body_for("cat")
    return body_for(like.form)


#: The choices the kiosk's play screen offers, in order.
KIOSK_CHOICES: tuple[str, ...] = ("guess", "cat", "dog", "horse", "mix")


def for_choice(choice: str, like: SpeciesGuess | None) -> BodyPlan:
    """The body plan for a kiosk choice: ``guess`` (the drawing's), a species or form name,
    ``mix`` (the guess half and half with a horse, or a horse's with a cat), or
    ``mix=NAME:W,...``."""
    if choice == "guess":
        return choose(like=like)
    if choice == "mix":
        species = like.species if like is not None else "cat"
        other = "cat" if species == "horse" else "horse"
        return blend([(body_for(species, like), 0.5), (body_for(other), 0.5)])
    if choice.startswith("mix="):
        return choose(mix=choice[4:], like=like)
    return body_for(choice, like)


def choice_of(species: str | None, mix: str | None) -> str:
    """The kiosk choice for a command line's ``--species`` and ``--mix`` (checked here)."""
    if mix is not None:
        parse_mix(mix)
        return f"mix={mix}"
    if species is not None:
        body_for(species)
        return species.strip().lower()
    return "guess"


def mix_json(body: BodyPlan) -> str | dict[str, float]:
    """What ``animate --json`` says the species was: a name, or the mix's weights."""
    if len(body.mix) > 1:
        return {name: round(weight, 6) for name, weight in body.mix.items()}
    return body.species
