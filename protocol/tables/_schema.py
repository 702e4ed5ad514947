"""Key and type checks for the control-table TOML files (used by :mod:`protocol.tables.loader`).

Every failure raises :class:`protocol.errors.ConfigError` whose message starts with the
context ``"<file>: <where>"`` (e.g. ``"pro_r.toml: model H54-200-S500-R: item goal_torque"``)
and then says which key is wrong and why.
"""

from __future__ import annotations

from collections.abc import Set as AbstractSet
from typing import Any, NoReturn

from protocol.errors import ConfigError

UNKNOWN = "unknown"


def fail(ctx: str, message: str) -> NoReturn:
    """Raise ConfigError ``"<ctx>: <message>"``."""
    raise ConfigError(f"{ctx}: {message}")


def check_keys(
    ctx: str, table: Any, required: AbstractSet[str], optional: AbstractSet[str] = frozenset()
) -> None:
    """``table`` must be a TOML table with every ``required`` key and no key outside both sets."""
    if not isinstance(table, dict):
        fail(ctx, f"must be a table, got {type(table).__name__}")
    missing = sorted(required - table.keys())
    if missing:
        fail(ctx, f"missing key {missing[0]!r}" + (f" (and {missing[1:]})" if missing[1:] else ""))
    unknown = sorted(table.keys() - required - optional)
    if unknown:
        fail(ctx, f"unknown key {unknown[0]!r} (allowed: {', '.join(sorted(required | optional))})")


def get_table(ctx: str, value: Any) -> dict[str, Any]:
    """``value`` itself, which must be a TOML table (a dict)."""
    if not isinstance(value, dict):
        fail(ctx, f"must be a table, got {type(value).__name__}")
    return value


def get_int(ctx: str, table: dict[str, Any], key: str, default: int | None = None) -> int:
    """An integer value (TOML booleans are rejected)."""
    value = table.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int):
        fail(ctx, f"{key} must be an integer, got {value!r}")
    return value


def get_int_or_unknown(ctx: str, table: dict[str, Any], key: str) -> int | None:
    """An integer, or ``None`` for the string ``"unknown"``."""
    if table.get(key) == UNKNOWN:
        return None
    return get_int(ctx, table, key)


def get_float(ctx: str, table: dict[str, Any], key: str) -> float:
    """A positive number (int or float)."""
    value = table.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float) or value <= 0:
        fail(ctx, f"{key} must be a positive number, got {value!r}")
    return float(value)


def get_float_or_unknown(ctx: str, table: dict[str, Any], key: str) -> float | None:
    """A positive number, or ``None`` for the string ``"unknown"``."""
    if table.get(key) == UNKNOWN:
        return None
    return get_float(ctx, table, key)


def get_str(ctx: str, table: dict[str, Any], key: str, default: str | None = None) -> str:
    """A string value."""
    value = table.get(key, default)
    if not isinstance(value, str):
        fail(ctx, f"{key} must be a string, got {value!r}")
    return value


def get_bool(ctx: str, table: dict[str, Any], key: str) -> bool:
    """A boolean value."""
    value = table.get(key)
    if not isinstance(value, bool):
        fail(ctx, f"{key} must be true or false, got {value!r}")
    return value


def get_choice(ctx: str, table: dict[str, Any], key: str, choices: tuple[str, ...]) -> str:
    """A string out of ``choices``."""
    value = table.get(key)
    if value not in choices:
        fail(ctx, f"{key} must be one of {', '.join(choices)}, got {value!r}")
    return str(value)


def get_str_list(
    ctx: str, table: dict[str, Any], key: str, allowed: set[str] | None = None
) -> tuple[str, ...]:
    """A list of strings (default empty), each in ``allowed`` if given."""
    value = table.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        fail(ctx, f"{key} must be a list of strings, got {value!r}")
    if allowed is not None:
        for v in value:
            if v not in allowed:
                fail(ctx, f"{key}: {v!r} is not one of {', '.join(sorted(allowed))}")
    return tuple(value)


def get_int_list(ctx: str, table: dict[str, Any], key: str) -> tuple[int, ...] | None:
    """A non-empty list of integers, or ``None`` if the key is absent."""
    if key not in table:
        return None
    value = table[key]
    if (
        not isinstance(value, list)
        or not value
        or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    ):
        fail(ctx, f"{key} must be a non-empty list of integers, got {value!r}")
    return tuple(value)


def type_bounds(size: int, signed: bool) -> tuple[int, int]:
    """Smallest and largest raw value a ``size``-byte item can hold."""
    bits = 8 * size
    return (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)
