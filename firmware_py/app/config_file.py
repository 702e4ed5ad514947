"""Overrides of the application's configuration from a TOML file, and from flags.

The file has one table per :class:`~firmware_py.app.config.AppConfig` section, each key one
field of that section's dataclass, with the field's type::

    [bus]
    read_block = "indirect"
    reply_margin_s = 0.002

    [safety]
    motor_silent_cycles = 3

    [telemetry]
    listen = ["tcp/127.0.0.1:7450"]

An unknown table or key, a value of the wrong type and a value the section refuses are all
:class:`~firmware_py.app.config.AppConfigError` naming the file and the key. Fields that may be
``None`` take a value of their other type (leave the key out to keep the default).
"""

from __future__ import annotations

import dataclasses
import tomllib
import types
import typing
from pathlib import Path
from typing import Any

from firmware_py.app.config import AppConfig, AppConfigError
from firmware_py.errors import FirmwareError


def _type_name(hint: object) -> str:
    return getattr(hint, "__name__", None) or str(hint).replace("typing.", "")


def _convert(value: Any, hint: Any, where: str) -> Any:
    """``value`` (from TOML) as the field type ``hint``; AppConfigError naming ``where``."""
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        options = [h for h in typing.get_args(hint) if h is not type(None)]
        errors = []
        for option in options:
            try:
                return _convert(value, option, where)
            except AppConfigError as exc:
                errors.append(str(exc))
        raise AppConfigError(errors[0] if len(errors) == 1 else f"{where}: {value!r} fits no type")
    if origin is typing.Literal:
        allowed = typing.get_args(hint)
        if value not in allowed:
            raise AppConfigError(f"{where}: {value!r} is not one of {list(allowed)}")
        return value
    if origin is tuple:
        if not isinstance(value, list):
            raise AppConfigError(f"{where}: expected a list, got {value!r}")
        item = typing.get_args(hint)[0]
        return tuple(_convert(v, item, f"{where}[{i}]") for i, v in enumerate(value))
    if hint is bool:
        if not isinstance(value, bool):
            raise AppConfigError(f"{where}: expected true or false, got {value!r}")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise AppConfigError(f"{where}: expected an integer, got {value!r}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise AppConfigError(f"{where}: expected a number, got {value!r}")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise AppConfigError(f"{where}: expected a string, got {value!r}")
        return value
    raise AppConfigError(f"{where}: fields of type {_type_name(hint)} cannot be set from a file")


def override(section: Any, table: dict[str, Any], where: str) -> Any:
    """A copy of the dataclass ``section`` with the keys of ``table`` replaced."""
    hints = typing.get_type_hints(type(section))
    names = {f.name for f in dataclasses.fields(section)}
    changes: dict[str, Any] = {}
    for key, value in table.items():
        path = f"{where}.{key}" if where else key
        if key not in names:
            known = ", ".join(sorted(names))
            raise AppConfigError(f"{path}: unknown key (known: {known})")
        current = getattr(section, key)
        if dataclasses.is_dataclass(current) and not isinstance(current, type):
            if not isinstance(value, dict):
                raise AppConfigError(f"{path}: expected a table")
            changes[key] = override(current, value, path)
        else:
            changes[key] = _convert(value, hints[key], path)
    try:
        return dataclasses.replace(section, **changes)
    except FirmwareError as exc:
        text = str(exc)
        raise AppConfigError(text if text.startswith(f"{where}.") else f"[{where}] {text}") from exc


def load_config(path: str | Path, base: AppConfig | None = None) -> AppConfig:
    """``base`` (default :class:`AppConfig`) with the overrides of the TOML file ``path``."""
    file_path = Path(path)
    try:
        text = file_path.read_text(encoding="utf-8")
    except OSError as exc:
        raise AppConfigError(f"{file_path}: cannot read: {exc.strerror}") from exc
    return parse_config(text, str(file_path), base)


def parse_config(text: str, source: str, base: AppConfig | None = None) -> AppConfig:
    """Like :func:`load_config` from TOML ``text``; ``source`` names it in errors."""
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise AppConfigError(f"{source}: not valid TOML: {exc}") from exc
    try:
        return override(base if base is not None else AppConfig(), table, "")
    except AppConfigError as exc:
        raise AppConfigError(f"{source}: {exc}") from exc


def with_overrides(config: AppConfig, **sections: dict[str, Any]) -> AppConfig:
    """``config`` with ``section={field: value}`` replaced (what command-line flags set)."""
    table = {name: values for name, values in sections.items() if values}
    return override(config, table, "") if table else config
