"""Typed access to one TOML table that names the file and the key in every error.

A :class:`TableReader` wraps a parsed TOML table, knows its dotted path (``joints.right_knee``)
and the file it came from, and raises :class:`protocol.errors.ConfigError` such as
``strider.toml: joints.right_knee.limits.lower_rad: must be < upper_rad``.
"""

from __future__ import annotations

import math
from typing import Any

from protocol.errors import ConfigError
from protocol.robot.schema import Vector3


class TableReader:
    """One TOML table; every getter consumes a key so that leftovers can be reported."""

    def __init__(self, table: dict[str, Any], source: str, path: str = "") -> None:
        self.table = table
        self.source = source
        self.path = path
        self._used: set[str] = set()

    def key_path(self, key: str) -> str:
        """The dotted path of ``key`` in this table (the table's own path for "")."""
        if not key:
            return self.path
        return f"{self.path}.{key}" if self.path else key

    def error(self, key: str, message: str) -> ConfigError:
        """A ConfigError naming the file and ``key``."""
        return ConfigError(f"{self.source}: {self.key_path(key)}: {message}")

    def raw(self, key: str, default: Any = None, *, required: bool = True) -> Any:
        """The value of ``key``; missing keys are errors unless ``required`` is False."""
        self._used.add(key)
        if key not in self.table:
            if required:
                raise self.error(key, "missing")
            return default
        return self.table[key]

    def table_at(self, key: str) -> TableReader:
        """A reader of the (required) sub-table ``key``."""
        value = self.raw(key)
        if not isinstance(value, dict):
            raise self.error(key, "must be a table")
        return TableReader(value, self.source, self.key_path(key))

    def optional_table_at(self, key: str) -> TableReader | None:
        """A reader of the sub-table ``key``, or None when it is absent."""
        return self.table_at(key) if key in self.table else None

    def items(self) -> list[tuple[str, TableReader]]:
        """Every (key, sub-table) of a table of tables, in file order."""
        return [(key, self.table_at(key)) for key in self.table]

    def string(self, key: str, default: str | None = None) -> str:
        value = self.raw(key, default, required=default is None)
        if not isinstance(value, str) or not value:
            raise self.error(key, "must be a non-empty string")
        return value

    def boolean(self, key: str, default: bool) -> bool:
        value = self.raw(key, default, required=False)
        if not isinstance(value, bool):
            raise self.error(key, "must be true or false")
        return value

    def integer(self, key: str) -> int:
        value = self.raw(key)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, "must be an integer")
        return value

    def number(
        self,
        key: str,
        default: float | None = None,
        *,
        positive: bool = False,
        non_negative: bool = False,
    ) -> float:
        """A finite float; ``positive``/``non_negative`` add the sign check."""
        value = self.raw(key, default, required=default is None)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(key, "must be a number")
        value = float(value)
        if not math.isfinite(value):
            raise self.error(key, "must be finite")
        if positive and value <= 0.0:
            raise self.error(key, "must be > 0")
        if non_negative and value < 0.0:
            raise self.error(key, "must be >= 0")
        return value

    def vector3(self, key: str, default: Vector3 | None = None) -> Vector3:
        """A list of three finite numbers."""
        value = self.raw(key, default, required=default is None)
        if not isinstance(value, list | tuple) or len(value) != 3:
            raise self.error(key, "must be a list of 3 numbers")
        out = []
        for item in value:
            if isinstance(item, bool) or not isinstance(item, int | float):
                raise self.error(key, "must be a list of 3 numbers")
            if not math.isfinite(float(item)):
                raise self.error(key, "must be finite")
            out.append(float(item))
        return (out[0], out[1], out[2])

    def string_list(self, key: str) -> tuple[str, ...]:
        value = self.raw(key)
        if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
            raise self.error(key, "must be a list of non-empty strings")
        return tuple(value)

    def finish(self) -> None:
        """Reject keys nobody asked for (typos must not pass silently)."""
        for key in self.table:
            if key not in self._used:
                raise self.error(key, "unknown key")
