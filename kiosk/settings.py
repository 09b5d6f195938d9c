"""Typed, documented settings sections, and their validation from plain TOML tables.

A settings section is a frozen dataclass whose fields carry ``metadata`` with
``doc`` (one line for ``config/default.toml``) and either ``range`` (inclusive
``(low, high)`` for numbers) or ``choices`` (allowed values). Pure modules
define their own sections (``DoodleSettings`` in ``kiosk.doodle.model`` ...);
``kiosk.config`` gathers them into the kiosk's configuration.

:func:`section_from_table` builds a section from a TOML table, rejecting
unknown keys, wrong types and values out of range with an
:class:`~kiosk.errors.UnusableInput` that names the key.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping
from typing import Any, TypeVar

from kiosk.errors import UnusableInput

__all__ = ["ConfigError", "section_from_table", "section_to_table"]

T = TypeVar("T")


class ConfigError(UnusableInput):
    """A configuration problem; the message names the key (exit code 2)."""


def _field_types(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _check_value(key: str, value: Any, expected: Any, meta: Mapping[str, Any]) -> Any:
    origin = typing.get_origin(expected)
    args = typing.get_args(expected)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        return _check_value(key, value, inner[0], meta)
    if origin in (tuple, list):
        if not isinstance(value, list | tuple):
            raise ConfigError(f"config: {key} must be a list, not {type(value).__name__}")
        item = args[0] if args else Any
        return tuple(_check_value(f"{key}[{i}]", v, item, {}) for i, v in enumerate(value))
    if expected is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"config: {key} must be true or false, not {value!r}")
    elif expected is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"config: {key} must be a whole number, not {value!r}")
    elif expected is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"config: {key} must be a number, not {value!r}")
        value = float(value)
        if value != value:
            raise ConfigError(f"config: {key} must be a number, not NaN")
    elif expected is str and not isinstance(value, str):
        raise ConfigError(f"config: {key} must be a string, not {value!r}")
    if "range" in meta:
        low, high = meta["range"]
        if not low <= value <= high:
            raise ConfigError(f"config: {key} = {value!r} is out of range [{low}, {high}]")
    if "choices" in meta and value not in meta["choices"]:
        allowed = ", ".join(repr(c) for c in meta["choices"])
        raise ConfigError(f"config: {key} = {value!r} is not one of {allowed}")
    return value


def section_from_table(
    cls: type[T], table: Mapping[str, Any], prefix: str, base: T | None = None
) -> T:
    """A ``cls`` instance from ``table`` laid over ``base`` (or the defaults).

    ``prefix`` is the section name used in error messages (``doodle`` gives
    ``doodle.ground_tolerance``).
    """
    if not isinstance(table, Mapping):
        raise ConfigError(f"config: [{prefix}] must be a table")
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    hints = _field_types(cls)
    values: dict[str, Any] = {}
    for key, value in table.items():
        if key not in fields:
            raise ConfigError(f"config: unknown key {prefix}.{key}")
        values[key] = _check_value(f"{prefix}.{key}", value, hints[key], fields[key].metadata)
    start = base if base is not None else cls()
    return dataclasses.replace(start, **values)  # type: ignore[type-var]


def section_to_table(section: Any) -> dict[str, Any]:
    """The section's values as a TOML-ready table."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(section):
        value = getattr(section, f.name)
        out[f.name] = list(value) if isinstance(value, tuple) else value
    return out
