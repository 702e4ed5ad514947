"""Parsing of the family-wide parts of a table file: header, units, baud rates, error bits,
block layouts (used by :mod:`protocol.tables.loader`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from protocol.tables import _schema as s
from protocol.tables.blocks import BlockField, BlockLayout
from protocol.tables.convert import PER_MODEL_KINDS
from protocol.tables.item import ControlTable, Item, close_names
from protocol.tables.model import BaudRate

HEADER_REQUIRED = frozenset(
    {
        "name",
        "title",
        "sources",
        "table_size",
        "acceleration_unit_rpm2",
        "acceleration_at",
        "velocity_lsb_is_motor_rpm",
        "goal_current_item",
        "present_block",
    }
)


@dataclass(frozen=True)
class Header:
    """The ``[family]`` table. ``acceleration_at`` is "motor" (LSB counted at the core motor,
    divided by the gear ratio for the output) or "output"."""

    name: str
    title: str
    sources: str
    note: str
    table_size: int
    acceleration_unit_rpm2: float
    acceleration_at: str
    velocity_lsb_is_motor_rpm: bool
    goal_current_item: str
    present_block: str


def parse_header(file: str, raw: Any) -> Header:
    """The ``[family]`` table."""
    ctx = f"{file}: family"
    s.check_keys(ctx, raw, HEADER_REQUIRED, {"note"})
    size = s.get_int(ctx, raw, "table_size")
    if not 0 < size <= 0x10000:
        s.fail(ctx, f"table_size must be 1..65536, got {size}")
    return Header(
        name=s.get_str(ctx, raw, "name"),
        title=s.get_str(ctx, raw, "title"),
        sources=s.get_str(ctx, raw, "sources"),
        note=s.get_str(ctx, raw, "note", ""),
        table_size=size,
        acceleration_unit_rpm2=s.get_float(ctx, raw, "acceleration_unit_rpm2"),
        acceleration_at=s.get_choice(ctx, raw, "acceleration_at", ("motor", "output")),
        velocity_lsb_is_motor_rpm=s.get_bool(ctx, raw, "velocity_lsb_is_motor_rpm"),
        goal_current_item=s.get_str(ctx, raw, "goal_current_item"),
        present_block=s.get_str(ctx, raw, "present_block"),
    )


def parse_misc(
    file: str, data: dict[str, Any]
) -> tuple[dict[str, dict[str, Any]], tuple[BaudRate, ...], tuple[tuple[int, str], ...]]:
    """``[units]`` (scale a float, or a per-model kind), ``[[baud_rates]]``, error bit names."""
    units: dict[str, dict[str, Any]] = {}
    for name, raw in s.get_table(f"{file}: units", data["units"]).items():
        ctx = f"{file}: units.{name}"
        s.check_keys(ctx, raw, {"si", "raw", "scale"}, {"note"})
        scale = raw["scale"]
        if isinstance(scale, str):
            s.get_choice(ctx, raw, "scale", PER_MODEL_KINDS)
        else:
            scale = s.get_float(ctx, raw, "scale")
        units[name] = {
            "si": s.get_str(ctx, raw, "si"),
            "raw": s.get_str(ctx, raw, "raw"),
            "scale": scale,
            "note": s.get_str(ctx, raw, "note", ""),
        }
    return units, _baud_rates(file, data["baud_rates"]), _error_bits(file, data)


def _baud_rates(file: str, raw: Any) -> tuple[BaudRate, ...]:
    if not isinstance(raw, list) or not raw:
        s.fail(f"{file}: baud_rates", "must be a non-empty array of [[baud_rates]] tables")
    out: dict[int, BaudRate] = {}
    for i, entry in enumerate(raw):
        ctx = f"{file}: baud_rates[{i}]"
        s.check_keys(ctx, entry, {"value", "bps"}, {"note"})
        value = s.get_int(ctx, entry, "value")
        if value in out:
            s.fail(ctx, f"value {value} is listed twice")
        bps = s.get_int_or_unknown(ctx, entry, "bps")
        out[value] = BaudRate(value, bps, s.get_str(ctx, entry, "note", ""))
    return tuple(sorted(out.values(), key=lambda b: b.value))


def _error_bits(file: str, data: dict[str, Any]) -> tuple[tuple[int, str], ...]:
    ctx = f"{file}: hardware_error_bits"
    raw = data["hardware_error_bits"]
    s.check_keys(ctx, raw, frozenset(), {str(b) for b in range(8)})
    return tuple(sorted((int(bit), s.get_str(ctx, raw, bit)) for bit in raw))


def parse_blocks(file: str, raw: Any, table: ControlTable) -> dict[str, BlockLayout]:
    """Every ``[blocks.<name>]`` against ``table`` (direct, or through Indirect Data)."""
    blocks = s.get_table(f"{file}: blocks", raw)
    return {
        name: _block(f"{file}: blocks.{name}", name, spec, table) for name, spec in blocks.items()
    }


def _block(ctx: str, name: str, raw: Any, table: ControlTable) -> BlockLayout:
    s.check_keys(ctx, raw, {"address", "length", "fields"}, {"indirect_first", "note"})
    address, length = s.get_int(ctx, raw, "address"), s.get_int(ctx, raw, "length")
    names = s.get_str_list(ctx, raw, "fields")
    if not names or len(set(names)) != len(names):
        s.fail(ctx, f"fields must be a non-empty list of distinct item names, got {list(names)}")
    for n in names:
        if n not in table:
            s.fail(ctx, f"fields: {n!r} is not an item{close_names(n, table.names())}")
    items = [table.item(n) for n in names]
    note = s.get_str(ctx, raw, "note", "")
    if "indirect_first" in raw:
        return _indirect_block(ctx, name, address, length, items, table, note, raw)
    start = table.item_at(address)
    if start is None or start.address != address:
        s.fail(ctx, f"address {address} is not the start of an item")
    fields = tuple(BlockField(it.name, it.address - address, it.size, it.signed) for it in items)
    for f in fields:
        if f.offset < 0 or f.offset + f.size > length:
            s.fail(
                ctx,
                f"field {f.name} (offset {f.offset}, size {f.size}) is outside the block "
                f"({length} bytes from {address})",
            )
    ordered = tuple(sorted(fields, key=lambda f: f.offset))
    return BlockLayout(name, address, length, ordered, note=note)


def _indirect_block(
    ctx: str,
    name: str,
    address: int,
    length: int,
    items: list[Item],
    table: ControlTable,
    note: str,
    raw: dict[str, Any],
) -> BlockLayout:
    """Fields packed back to back; block byte k is mapped by Indirect Address ``first + k``."""
    first = s.get_int(ctx, raw, "indirect_first")
    targets = tuple(a for it in items for a in range(it.address, it.end))
    if length != len(targets):
        s.fail(ctx, f"length {length} must equal the fields' total size {len(targets)}")
    first_ia = f"indirect_address_{first}"
    if first_ia not in table:
        s.fail(ctx, f"indirect_first {first}: there is no item {first_ia}")
    ia0 = table.item(first_ia)
    for k, target in enumerate(targets):
        ia_name, data_name = f"indirect_address_{first + k}", f"indirect_data_{first + k}"
        if ia_name not in table or data_name not in table:
            s.fail(ctx, f"needs items {ia_name} and {data_name}")
        ia, data = table.item(ia_name), table.item(data_name)
        if data.address != address + k or ia.address != ia0.address + k * ia.size:
            s.fail(ctx, f"{ia_name}/{data_name} are not contiguous from address {address}")
        if not ia.in_range(target):
            s.fail(ctx, f"{ia_name} cannot point at {target} (range {ia.min}..{ia.max})")
    fields, offset = [], 0
    for it in items:
        fields.append(BlockField(it.name, offset, it.size, it.signed))
        offset += it.size
    return BlockLayout(name, address, length, tuple(fields), targets, first, ia0.address, note)
