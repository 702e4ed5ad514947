"""Load and validate one model-family TOML file into a :class:`~protocol.tables.Family`.

``load_family(path)`` is the only entry point; the bundled files go through it too (see
:mod:`protocol.tables.registry`). Everything is validated once, here: unknown and missing keys,
types, item sizes, addresses outside the table, overlapping items, initial values outside their
range, references between items, block layouts, duplicate model numbers. A failure raises
:class:`protocol.errors.ConfigError` naming the file, the model and the key.

File layout (see ``data/pro_r.toml`` for a commented example)::

    [family]              name, title, sources, table_size, acceleration_unit_rpm2,
                          acceleration_at, velocity_lsb_is_motor_rpm, goal_current_item,
                          present_block, note?
    [units.<name>]        si, raw, scale (SI per LSB, or a per-model kind), note?
    [items.<name>]        address, size, access, area, initial, min, max, signed, unit, ...
    [ranges.<prefix>]     the item keys plus count, initial_step -> <prefix>_1 .. _<count>
    [[baud_rates]]        value, bps ("unknown" allowed), note?
    [hardware_error_bits] "<bit>" = "<name>"
    [blocks.<name>]       address, length, fields, indirect_first?, note?
    [models.<NAME>]       number, resolution, gear_ratio, velocity_unit_rpm, current_unit_ma,
                          torque_constant_nm_per_a, assumed?, assumption?, uncertain?, note?,
                          speed_torque? (:mod:`protocol.tables.speed_torque`),
                          items.<item> = { overrides }
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import replace
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any

from protocol.tables import _items, convert
from protocol.tables import _schema as s
from protocol.tables._family import Header, parse_blocks, parse_header, parse_misc
from protocol.tables.item import ControlTable, Item, close_names
from protocol.tables.model import BaudRate, Family, Model, Unit
from protocol.tables.speed_torque import parse_speed_torque

TOP_REQUIRED = frozenset(
    {"family", "units", "items", "baud_rates", "hardware_error_bits", "blocks", "models"}
)
MODEL_REQUIRED = frozenset(
    {
        "number",
        "resolution",
        "gear_ratio",
        "velocity_unit_rpm",
        "current_unit_ma",
        "torque_constant_nm_per_a",
    }
)
MODEL_OPTIONAL = frozenset(
    {"assumed", "assumption", "uncertain", "note", "items", "speed_torque"}
)
#: Model constants that may be "unknown" and then carry a documented stand-in in [assumed].
ASSUMABLE = ("gear_ratio", "velocity_unit_rpm", "torque_constant_nm_per_a")


def load_family(path: str | os.PathLike[str] | Traversable) -> Family:
    """Parse and validate one family file (a path, or an ``importlib.resources`` file)."""
    source: Path | Traversable = Path(path) if isinstance(path, str | os.PathLike) else path
    file = source.name
    try:
        data = tomllib.loads(source.read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        s.fail(file, f"cannot be read as TOML: {exc}")
    s.check_keys(file, data, TOP_REQUIRED, {"ranges"})
    header = parse_header(file, data["family"])
    units, baud_rates, error_bits = parse_misc(file, data)
    base = _base_items(file, data)
    models_raw = data["models"]
    if not isinstance(models_raw, dict) or not models_raw:
        s.fail(f"{file}: models", "must hold at least one [models.<NAME>] table")
    models = [
        _model(file, header, name, raw, base, units, baud_rates, error_bits, data["blocks"])
        for name, raw in models_raw.items()
    ]
    _check_unique(file, models)
    return Family(header.name, header.title, file, header.sources, header.note, tuple(models))


def _base_items(file: str, data: dict[str, Any]) -> dict[str, Item]:
    """The family's items: ``[items]`` plus every item generated from ``[ranges]``."""
    items: dict[str, Item] = {}
    for name, raw in s.get_table(f"{file}: items", data["items"]).items():
        items[name] = _items.parse_item(f"{file}: items.{name}", name, raw)
    for prefix, raw in s.get_table(f"{file}: ranges", data.get("ranges", {})).items():
        ctx = f"{file}: ranges.{prefix}"
        for it in _items.expand_range(ctx, prefix, raw):
            if it.name in items:
                s.fail(ctx, f"generated item {it.name} is already declared in [items]")
            items[it.name] = it
    return items


def _model(
    file: str,
    header: Header,
    name: str,
    raw: Any,
    base: dict[str, Item],
    units: dict[str, dict[str, Any]],
    baud_rates: tuple[BaudRate, ...],
    error_bits: tuple[tuple[int, str], ...],
    blocks_raw: Any,
) -> Model:
    """One model: constants, merged and checked items, units, blocks."""
    ctx = f"{file}: model {name}"
    s.check_keys(ctx, raw, MODEL_REQUIRED, MODEL_OPTIONAL)
    number = s.get_int(ctx, raw, "number")
    if not 0 <= number <= 0xFFFF:
        s.fail(ctx, f"number must fit 2 bytes (0..65535), got {number}")
    resolution = s.get_int(ctx, raw, "resolution")
    if resolution <= 0:
        s.fail(ctx, f"resolution must be positive, got {resolution}")
    known = {key: s.get_float_or_unknown(ctx, raw, key) for key in ASSUMABLE}
    gear, vel = known["gear_ratio"], known["velocity_unit_rpm"]
    current_unit_ma = s.get_float(ctx, raw, "current_unit_ma")
    # PRO-R: one velocity LSB is 1 rpm of the core motor, so unit * gear ratio must be 1.
    if (
        header.velocity_lsb_is_motor_rpm
        and gear is not None
        and vel is not None
        and abs(gear * vel - 1.0) > 1e-4
    ):
        s.fail(ctx, f"gear_ratio {gear} * velocity_unit_rpm {vel} must be 1 (motor rpm LSB)")
    table = ControlTable.build(
        _model_items(ctx, raw, base, number, header, units), header.table_size
    )
    blocks = parse_blocks(file, blocks_raw, table)
    goal_name = header.goal_current_item
    goal = table.item(goal_name) if goal_name in table else None
    if goal is None or not goal.writable or goal.unit != "current":
        s.fail(ctx, f"goal_current_item {header.goal_current_item!r} must be an RW current item")
    if header.present_block not in blocks:
        s.fail(ctx, f"present_block {header.present_block!r} is not declared in [blocks]")
    resolved = _resolve_units(header, units, resolution, gear, vel, current_unit_ma)
    return Model(
        name=name,
        number=number,
        family=header.name,
        file=file,
        resolution=resolution,
        gear_ratio=gear,
        velocity_unit_rpm=vel,
        current_unit_ma=current_unit_ma,
        torque_constant_nm_per_a=known["torque_constant_nm_per_a"],
        goal_current_name=header.goal_current_item,
        present_block_name=header.present_block,
        assumed=_assumed(ctx, raw, known),
        assumption=s.get_str(ctx, raw, "assumption", ""),
        uncertain=s.get_str_list(ctx, raw, "uncertain", set(MODEL_REQUIRED)),
        note=s.get_str(ctx, raw, "note", ""),
        speed_torque=(parse_speed_torque(ctx, raw["speed_torque"])
                      if "speed_torque" in raw else None),
        table=table,
        units=resolved,
        blocks=blocks,
        baud_rates=baud_rates,
        hardware_error_bits=error_bits,
    )


def _resolve_units(
    header: Header,
    units: dict[str, dict[str, Any]],
    resolution: int,
    gear: float | None,
    vel: float | None,
    current_unit_ma: float,
) -> dict[str, Unit]:
    """Each declared unit with its SI scale for this model (``None``: constant unknown)."""
    accel: float | None = header.acceleration_unit_rpm2 * convert.RPM2_TO_RAD_S2
    if header.acceleration_at == "motor":  # counted at the core motor: divide for the output
        accel = None if gear is None else accel / gear
    scales = {
        kind: convert.unit_scale(
            kind,
            resolution=resolution,
            velocity_unit_rpm=vel,
            current_unit_ma=current_unit_ma,
            acceleration_unit_rad_s2=accel,
        )
        for kind in convert.PER_MODEL_KINDS
    }
    out = {}
    for name, d in units.items():
        scale = scales[d["scale"]] if isinstance(d["scale"], str) else d["scale"]
        out[name] = Unit(name, d["si"], scale, d["raw"], d["note"])
    return out


def _assumed(
    ctx: str, raw: dict[str, Any], known: dict[str, float | None]
) -> tuple[tuple[str, float], ...]:
    """Model-level stand-ins: only for constants that are ``"unknown"``, with a reason."""
    table = raw.get("assumed", {})
    s.check_keys(f"{ctx}: assumed", table, frozenset(), set(ASSUMABLE))
    for key in table:
        if known[key] is not None:
            s.fail(f"{ctx}: assumed", f"{key} is known ({known[key]}); drop the assumption")
    if table and not raw.get("assumption"):
        s.fail(ctx, "assumed values need an 'assumption' saying where they come from")
    return tuple((k, s.get_float(f"{ctx}: assumed", table, k)) for k in sorted(table))


def _model_items(
    ctx: str,
    raw: dict[str, Any],
    base: dict[str, Item],
    number: int,
    header: Header,
    units: dict[str, Any],
) -> list[Item]:
    """The family items with this model's overrides, each checked."""
    items = dict(base)
    if _items.FROM_MODEL_NUMBER in items:
        items[_items.FROM_MODEL_NUMBER] = replace(items[_items.FROM_MODEL_NUMBER], initial=number)
    for name, over in s.get_table(f"{ctx}: items", raw.get("items", {})).items():
        if name not in base:
            hint = close_names(name, list(base))
            s.fail(f"{ctx}: items", f"{name!r} is not an item of the family table{hint}")
        items[name] = _items.apply_override(f"{ctx}: item {name}", base[name], over)
    for it in items.values():
        _items.check_item(f"{ctx}: item {it.name}", it, header.table_size, units)
    _items.check_table(ctx, list(items.values()))
    return list(items.values())


def _check_unique(file: str, models: list[Model]) -> None:
    """Model names (case-insensitive) and model numbers are unique within the file."""
    seen_names: dict[str, str] = {}
    seen_numbers: dict[int, str] = {}
    for m in models:
        if m.name.lower() in seen_names:
            s.fail(f"{file}: model {m.name}", f"name repeats model {seen_names[m.name.lower()]}")
        if m.number in seen_numbers:
            s.fail(
                f"{file}: model {m.name}",
                f"number {m.number} is already used by model {seen_numbers[m.number]}",
            )
        seen_names[m.name.lower()] = m.name
        seen_numbers[m.number] = m.name
