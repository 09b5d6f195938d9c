"""Settings sections checked against their schema, with errors that name the key.

A settings section is a frozen :class:`msgspec.Struct` whose fields declare
their type, range and description once (``Annotated[float, Meta(ge=..., le=...,
description=...)]``, see :mod:`drivers.schema`). Pure modules define their own
sections (``RecognitionSettings`` in ``kiosk.sketch.model``, ``DoodleSettings``
in ``kiosk.doodle.model``), the drivers theirs (``drivers.settings``);
``kiosk.config`` gathers them into the kiosk's configuration and generates
``config/default.toml`` from them.

:func:`section_from_table` builds a section from a TOML table, rejecting
unknown keys, wrong types, values out of range and values without meaning
with a :class:`ConfigError` that names the key (exit code 2).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

import msgspec

from drivers.schema import SchemaError, convert, to_table
from kiosk.errors import UnusableInput

__all__ = ["ConfigError", "config_error", "section_from_table", "section_to_table"]

T = TypeVar("T", bound=msgspec.Struct)


class ConfigError(UnusableInput):
    """A configuration problem; the message names the key (exit code 2)."""


def config_error(error: SchemaError, where: str = "") -> ConfigError:
    """``config: [where: ]key: message`` for what the schema refused."""
    place = f"{where}: " if where else ""
    return ConfigError(f"config: {place}{error}")


def section_from_table(
    cls: type[T], table: Mapping[str, Any], prefix: str, base: T | None = None
) -> T:
    """A ``cls`` instance from ``table`` laid over ``base`` (or the defaults).

    ``prefix`` is the section name used in error messages (``doodle`` gives
    ``doodle.ground_tolerance``).
    """
    if not isinstance(table, Mapping):
        raise ConfigError(f"config: [{prefix}] must be a table")
    merged = {**section_to_table(base), **table} if base is not None else dict(table)
    try:
        return convert(merged, cls, prefix)
    except SchemaError as error:
        raise config_error(error) from None


def section_to_table(section: msgspec.Struct) -> dict[str, Any]:
    """The section's values as a TOML-ready table."""
    return to_table(section)
