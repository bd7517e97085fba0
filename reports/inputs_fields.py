"""Typed look-ups in a JSON document, each wrong type a one-line error.

The parsers of ``inputs_*.py`` read every field through these, so that an
input whose shape is wrong stops the report with ``siftqual: error: FILE:
KEY: expected ...`` (exit 2) instead of a traceback in some section.
"""

from __future__ import annotations

from typing import Any

from siftqual.ground.errors import SiftqualError

JSON = dict[str, Any]


def bad(where: str, expected: str, value: Any) -> SiftqualError:
    """The one-line error of a field of the wrong type."""
    shown = type(value).__name__ if not isinstance(value, str | int | float) else repr(value)
    return SiftqualError(f"{where}: expected {expected}, found {shown[:40]}")


def mapping(value: Any, where: str) -> JSON:
    """``value`` as a JSON object."""
    if not isinstance(value, dict):
        raise bad(where, "a JSON object", value)
    return value


def obj(d: JSON, key: str, where: str) -> JSON:
    """``d[key]`` as an object; absent or null is an empty one."""
    v = d.get(key)
    return {} if v is None else mapping(v, f"{where}: {key}")


def objects(d: JSON, key: str, where: str) -> list[JSON]:
    """``d[key]`` as a list of objects; absent or null is an empty list."""
    v = d.get(key)
    if v is None:
        return []
    if not isinstance(v, list):
        raise bad(f"{where}: {key}", "a list", v)
    return [mapping(x, f"{where}: {key}[{i}]") for i, x in enumerate(v)]


def strings(d: JSON, key: str, where: str) -> list[str]:
    """``d[key]`` as a list of strings (numbers are written as text)."""
    v = d.get(key)
    if v is None:
        return []
    if not isinstance(v, list | tuple) or not all(isinstance(x, str | int | float) for x in v):
        raise bad(f"{where}: {key}", "a list of strings", v)
    return [str(x) for x in v]


def text(d: JSON, key: str, where: str, default: str | None = None) -> str | None:
    """``d[key]`` as a string (a number is written as text)."""
    v = d.get(key)
    if v is None:
        return default
    if isinstance(v, bool) or not isinstance(v, str | int | float):
        raise bad(f"{where}: {key}", "a string", v)
    return str(v)


def number(d: JSON, key: str, where: str, default: float | None = None) -> float | None:
    """``d[key]`` as a float."""
    v = d.get(key)
    if v is None:
        return default
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise bad(f"{where}: {key}", "a number", v)
    return float(v)


def integer(d: JSON, key: str, where: str, default: int = 0) -> int:
    """``d[key]`` as an int."""
    v = d.get(key)
    if v is None:
        return default
    if isinstance(v, bool) or not isinstance(v, int):
        raise bad(f"{where}: {key}", "an integer", v)
    return v


def flag(d: JSON, key: str, where: str) -> bool | None:
    """``d[key]`` as a boolean (None when absent)."""
    v = d.get(key)
    if v is None:
        return None
    if not isinstance(v, bool):
        raise bad(f"{where}: {key}", "true or false", v)
    return v


def counts(d: JSON, key: str, where: str) -> dict[str, int]:
    """``d[key]`` as an object of integer counts."""
    raw = obj(d, key, where)
    return {str(k): integer(raw, k, f"{where}: {key}") for k in raw}
