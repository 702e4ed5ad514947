"""Parsing and checking of ``[items]``, ``[ranges]`` and per-model item overrides.

Structure (keys, types) is checked where an entry is parsed; meaning (size, address inside the
table, range, initial value, references) is checked on each model's merged items, so a message
names the model as well: ``"pro_r.toml: model H54-200-S500-R: item goal_torque: size must be
1, 2 or 4, got 3"``.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from protocol.tables import _schema as s
from protocol.tables.item import Item

ITEM_REQUIRED = frozenset(
    {"address", "size", "access", "area", "initial", "min", "max", "signed", "unit"}
)
ITEM_OPTIONAL = frozenset(
    {"values", "limit_min", "limit_max", "assumed_initial", "assumption", "uncertain", "note"}
)
RANGE_REQUIRED = ITEM_REQUIRED | {"count"}
RANGE_OPTIONAL = frozenset({"initial_step", "uncertain", "note"})
OVERRIDE_KEYS = ITEM_OPTIONAL | {"initial", "min", "max"}
#: What ``uncertain = [...]`` may name: an item field, or "presence" (item may not exist).
UNCERTAIN_FIELDS = ITEM_REQUIRED | {"values", "presence", "count"}
#: ``initial = "model_number"`` makes an item start with the model's own number.
FROM_MODEL_NUMBER = "model_number"


def parse_item(ctx: str, name: str, raw: dict[str, Any], *, count: bool = False) -> Item:
    """One item (or, with ``count``, the first item of a range) from its TOML table."""
    if count:
        s.check_keys(ctx, raw, RANGE_REQUIRED, RANGE_OPTIONAL)
    else:
        s.check_keys(ctx, raw, ITEM_REQUIRED, ITEM_OPTIONAL)
    if raw["initial"] == FROM_MODEL_NUMBER and name == FROM_MODEL_NUMBER:
        initial = None  # filled in per model
    else:
        initial = s.get_int_or_unknown(ctx, raw, "initial")
    assumed = raw.get("assumed_initial")
    return Item(
        name=name,
        address=s.get_int(ctx, raw, "address"),
        size=s.get_int(ctx, raw, "size"),
        access=s.get_choice(ctx, raw, "access", ("R", "RW")),
        area=s.get_choice(ctx, raw, "area", ("EEPROM", "RAM")),
        initial=initial,
        min=s.get_int(ctx, raw, "min"),
        max=s.get_int(ctx, raw, "max"),
        signed=s.get_bool(ctx, raw, "signed"),
        unit=s.get_str(ctx, raw, "unit"),
        values=s.get_int_list(ctx, raw, "values"),
        limit_min=s.get_str(ctx, raw, "limit_min") if "limit_min" in raw else None,
        limit_max=s.get_str(ctx, raw, "limit_max") if "limit_max" in raw else None,
        assumed_initial=None if assumed is None else s.get_int(ctx, raw, "assumed_initial"),
        assumption=s.get_str(ctx, raw, "assumption", ""),
        uncertain=s.get_str_list(ctx, raw, "uncertain", set(UNCERTAIN_FIELDS)),
        note=s.get_str(ctx, raw, "note", ""),
    )


def expand_range(ctx: str, prefix: str, raw: dict[str, Any]) -> list[Item]:
    """``prefix_1 .. prefix_<count>`` at consecutive addresses (stride = size).

    ``initial`` is the first item's initial value; item n gets ``initial + (n-1)*initial_step``
    (Indirect Address n starts at 633 + n on PRO-R).
    """
    first = parse_item(ctx, f"{prefix}_1", raw, count=True)
    count = s.get_int(ctx, raw, "count")
    step = s.get_int(ctx, raw, "initial_step", 0)
    if count < 1:
        s.fail(ctx, f"count must be at least 1, got {count}")
    return [
        replace(
            first,
            name=f"{prefix}_{n}",
            address=first.address + (n - 1) * first.size,
            initial=None if first.initial is None else first.initial + (n - 1) * step,
        )
        for n in range(1, count + 1)
    ]


def apply_override(ctx: str, base: Item, raw: Any) -> Item:
    """``base`` with a model's overrides (initial, range, assumption, note...) applied.

    A known ``initial`` drops an inherited assumption; ``note`` is appended to the family's.
    """
    s.check_keys(ctx, raw, frozenset(), OVERRIDE_KEYS)
    changes: dict[str, Any] = {}
    if "initial" in raw:
        changes["initial"] = s.get_int_or_unknown(ctx, raw, "initial")
        if changes["initial"] is not None and "assumed_initial" not in raw:
            changes.update(assumed_initial=None, assumption="")
    for key in ("min", "max", "assumed_initial"):
        if key in raw:
            changes[key] = s.get_int(ctx, raw, key)
    for key in ("limit_min", "limit_max", "assumption"):
        if key in raw:
            changes[key] = s.get_str(ctx, raw, key)
    if "values" in raw:
        changes["values"] = s.get_int_list(ctx, raw, "values")
    if "uncertain" in raw:
        changes["uncertain"] = s.get_str_list(ctx, raw, "uncertain", set(UNCERTAIN_FIELDS))
    if "note" in raw:
        changes["note"] = "; ".join(filter(None, (base.note, s.get_str(ctx, raw, "note"))))
    return replace(base, **changes)


def check_item(ctx: str, it: Item, table_size: int, units: Mapping[str, object]) -> None:
    """Meaning of one merged item: size, address, range, initial, unit, assumption."""
    if it.size not in (1, 2, 4):
        s.fail(ctx, f"size must be 1, 2 or 4, got {it.size}")
    if it.address < 0 or it.end > table_size:
        s.fail(
            ctx,
            f"address {it.address} + size {it.size} is outside the table "
            f"(addresses 0..{table_size - 1})",
        )
    if it.unit not in units:
        s.fail(ctx, f"unit {it.unit!r} is not declared in [units] ({', '.join(sorted(units))})")
    lo, hi = s.type_bounds(it.size, it.signed)
    kind = f"{'signed' if it.signed else 'unsigned'} {it.size}-byte item"
    for key in ("min", "max"):
        if not lo <= getattr(it, key) <= hi:
            s.fail(ctx, f"{key} {getattr(it, key)} does not fit an {kind} ({lo}..{hi})")
    if it.min > it.max:
        s.fail(ctx, f"min {it.min} is greater than max {it.max}")
    for v in it.values or ():
        if not it.min <= v <= it.max:
            s.fail(ctx, f"values: {v} outside range {it.min}..{it.max}")
    for key in ("initial", "assumed_initial"):
        v = getattr(it, key)
        if v is not None and not it.in_range(v):
            allowed = list(it.values) if it.values else f"{it.min}..{it.max}"
            s.fail(ctx, f"{key} {v} outside range {allowed}")
    if it.assumed_initial is not None and it.initial is not None:
        s.fail(ctx, "assumed_initial given although initial is known")
    if it.assumed_initial is not None and not it.assumption:
        s.fail(ctx, "assumed_initial needs an 'assumption' saying where it comes from")


def check_table(ctx: str, items: list[Item]) -> None:
    """No two items overlap; every ``limit_min``/``limit_max`` names an item of the table."""
    names = {it.name for it in items}
    ordered = sorted(items, key=lambda it: it.address)
    for prev, it in itertools.pairwise(ordered):
        if it.address < prev.end:
            s.fail(
                ctx,
                f"item {it.name} (address {it.address}, size {it.size}) overlaps item "
                f"{prev.name} (addresses {prev.address}..{prev.end - 1})",
            )
    for it in items:
        for key in ("limit_min", "limit_max"):
            ref = getattr(it, key)
            if ref is not None and ref.lstrip("-") not in names:
                s.fail(ctx, f"item {it.name}: {key} names unknown item {ref.lstrip('-')!r}")
