"""Settings schemas declared once with msgspec: types, ranges and descriptions in one place.

What it is for: every settings section (``kiosk.config``, ``drivers.settings``,
the core's ``RecognitionSettings`` and ``DoodleSettings``) and the tablet
profiles are frozen :class:`msgspec.Struct` classes whose fields are written as

    width: Annotated[int, Meta(ge=320, le=7680, description="...")] = 1920

``msgspec.convert`` checks a TOML table against such a class (types, ranges,
unknown keys). This module turns what it says into one line naming the key,
and lists a class's fields with their documentation (for generating
``config/default.toml``). It imports msgspec only, so the drivers, the
kiosk and the pure core may all use it.

Rules that span several values or need meaning (a list in increasing order,
no duplicates) go in the struct's ``__post_init__``, raising :class:`ValueError`
with a message that starts with the field name: ``"controllers: must not be
empty"``. msgspec reports those at the struct (``$.doodle``); :func:`convert`
adds the field, giving ``doodle.controllers: must not be empty``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import msgspec
import msgspec.inspect as mi

__all__ = [
    "FieldDoc",
    "SchemaError",
    "Section",
    "check_fractions",
    "check_unique",
    "convert",
    "field_docs",
    "key_and_message",
    "to_table",
    "toml_value",
]

T = TypeVar("T")


class Section(msgspec.Struct, frozen=True, kw_only=True, forbid_unknown_fields=True):
    """Base of a settings section: immutable, keyword-only, unknown keys rejected."""


class SchemaError(ValueError):
    """A value the schema refuses. ``key`` is dotted (``display.width``, ``area[2]``)."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(f"{key}: {message}" if key else message)
        self.key = key
        self.message = message


_AT = re.compile(r"^(?P<message>.*?)(?: - at `\$(?P<path>[^`]*)`)?$", re.DOTALL)
_UNKNOWN = re.compile(r"^Object contains unknown field `(?P<name>[^`]*)`$")
_MISSING = re.compile(r"^Object missing required field `(?P<name>[^`]*)`$")
_FIELD_FIRST = re.compile(r"^(?P<name>[A-Za-z_]\w*(?:\[\d+\])*): (?P<message>.*)$", re.DOTALL)
_STEP = re.compile(r"\.([^.\[]+)|\[(\d+)\]")


def _join(prefix: str, path: str) -> str:
    path = path.lstrip(".")
    if not prefix:
        return path
    if not path:
        return prefix
    return f"{prefix}{path}" if path.startswith("[") else f"{prefix}.{path}"


def _lookup(data: Any, path: str) -> tuple[bool, Any]:
    """The value at a msgspec path (``.display.width``, ``.ports[1]``) in ``data``, if any."""
    value = data
    for name, index in _STEP.findall(path):
        if name and isinstance(value, Mapping) and name in value:
            value = value[name]
        elif index and isinstance(value, list | tuple) and int(index) < len(value):
            value = value[int(index)]
        else:
            return False, None
    return True, value


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def key_and_message(
    error: msgspec.ValidationError, data: Any = None, prefix: str = ""
) -> tuple[str, str]:
    """The dotted key and a plain message for what ``msgspec.convert`` refused.

    ``data`` is what was converted (to quote the refused value); ``prefix``
    is put before the key (a section name). Examples: ``("display.width",
    "Expected `int` >= 320, got 10")``, ``("display.widht", "unknown key")``.
    """
    match = _AT.match(str(error))
    assert match is not None  # the pattern matches any text
    message, path = match["message"], match["path"] or ""
    unknown = _UNKNOWN.match(message)
    missing = _MISSING.match(message)
    named = _FIELD_FIRST.match(message)
    if unknown:
        return _join(prefix, f"{path}.{unknown['name']}"), "unknown key"
    if missing:
        return _join(prefix, f"{path}.{missing['name']}"), "missing"
    if named and isinstance(error.__cause__, ValueError | TypeError):
        return _join(prefix, f"{path}.{named['name']}"), named["message"]
    found, value = _lookup(data, path)
    if found and message.startswith("Expected") and ", got" not in message:
        message = f"{message}, got {_shown(value)}"
    return _join(prefix, path), message


def convert(data: Any, type_: type[T], prefix: str = "") -> T:
    """``data`` (plain tables, lists, numbers) as a ``type_``; :class:`SchemaError` if refused."""
    try:
        return msgspec.convert(data, type_)
    except msgspec.ValidationError as error:
        key, message = key_and_message(error, data, prefix)
        raise SchemaError(key, message) from None
    except RecursionError:
        raise SchemaError(prefix, "nested too deeply") from None


def to_table(section: msgspec.Struct) -> dict[str, Any]:
    """The section's values as a TOML-ready table (tuples as lists, nested sections as tables)."""
    built = msgspec.to_builtins(section)
    assert isinstance(built, dict)
    return built


@dataclass(frozen=True)
class FieldDoc:
    """One field of a section, for documentation: its name, default and description."""

    name: str
    default: Any
    description: str
    bounds: str  # "Range 1 to 10." or "One of ...", or ""


def _bounds(info: Any) -> str:
    if isinstance(info, mi.Metadata):
        info = info.type
    if isinstance(info, mi.LiteralType):
        return "One of " + ", ".join(toml_value(v) for v in info.values) + "."
    low = getattr(info, "ge", None)
    high = getattr(info, "le", None)
    if low is not None and high is not None:
        return f"Range {low} to {high}."
    return ""


def _description(info: Any) -> str:
    extra = info.extra_json_schema if isinstance(info, mi.Metadata) else None
    return str((extra or {}).get("description", ""))


def field_docs(section_type: type[msgspec.Struct]) -> list[FieldDoc]:
    """The fields of ``section_type`` in declaration order, with their documentation."""
    info = mi.type_info(section_type)
    assert isinstance(info, mi.StructType)
    docs = []
    for f in info.fields:
        default = f.default if f.default_factory is mi.NODEFAULT else f.default_factory()
        docs.append(FieldDoc(f.name, default, _description(f.type), _bounds(f.type)))
    return docs


def toml_value(value: Any) -> str:
    """``value`` written as TOML (booleans, strings, numbers, lists)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list | tuple):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return repr(value)


def check_fractions(name: str, values: Sequence[float], count: int | None = None) -> None:
    """``values`` finite, strictly increasing, strictly between 0 and 1 (and ``count`` of them)."""
    if count is not None and len(values) != count:
        raise ValueError(f"{name}: must be {count} numbers, got {len(values)}")
    if not values:
        raise ValueError(f"{name}: must not be empty")
    for i, value in enumerate(values):
        if not (math.isfinite(value) and 0.0 < value < 1.0):
            raise ValueError(f"{name}[{i}]: {value!r} is not a fraction between 0 and 1")
    for i in range(1, len(values)):
        if not values[i - 1] < values[i]:
            raise ValueError(f"{name}[{i}]: {values[i]!r} must be above {values[i - 1]!r}")


def check_unique(name: str, values: Sequence[Any], allowed: Sequence[Any] | None = None) -> None:
    """``values`` not empty, no value twice, and each in ``allowed`` when given."""
    if not values:
        raise ValueError(f"{name}: must not be empty")
    seen: set[Any] = set()
    for i, value in enumerate(values):
        if allowed is not None and value not in allowed:
            known = ", ".join(repr(a) for a in allowed)
            raise ValueError(f"{name}[{i}]: {value!r} is not one of {known}")
        if value in seen:
            raise ValueError(f"{name}[{i}]: {value!r} is named twice")
        seen.add(value)
