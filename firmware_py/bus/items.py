"""Control-table items by name for the bus client: lookup, read plans, checks before a write.

Pure helpers over :mod:`protocol.tables` (no I/O): the client reads what they ask for (the
limit items that bound a goal, the operating mode) and calls them. Errors are
:mod:`firmware_py.bus.errors` and name the motor ID and item.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from firmware_py.bus.errors import ItemAccessError, UnknownItemError, ValueRangeError
from protocol.errors import ConfigError
from protocol.tables import Item, Model, UnknownNameError

#: Longest single Read used to fetch several items at once [bytes].
MAX_SPAN_BYTES = 128
#: Operating Mode values in which the position limits do not apply (extended position, see the
#: ``goal_position`` note in the tables).
EXTENDED_POSITION_MODES = (4,)


def find_item(model: Model, name: str, dxl_id: int) -> Item:
    """The item ``name`` of ``model``; :class:`UnknownItemError` with close names otherwise."""
    try:
        return model.item(name)
    except UnknownNameError as exc:
        raise UnknownItemError(f"ID {dxl_id}: {exc}") from None


def si_unit(model: Model, item: Item) -> tuple[str, float | None]:
    """``(SI unit name, SI per raw LSB)``; ``("", None)`` for unitless or unknown-scale items."""
    unit = model.unit_of(item)
    if not unit.si:
        return "", None
    try:
        return unit.si, model.si_scale(item)
    except ConfigError:
        return unit.si, None


def read_plan(model: Model, items: Sequence[Item]) -> list[tuple[int, int, list[Item]]]:
    """``(address, length, items)`` Reads covering ``items``: neighbours share one Read.

    Items are merged while the span stays inside defined bytes (a Read across an undefined
    gap such as PRO-R 619-620 may be refused with Access Error) and at most
    :data:`MAX_SPAN_BYTES` long.
    """
    plan: list[tuple[int, int, list[Item]]] = []
    for it in sorted(set(items), key=lambda i: i.address):
        if plan:
            address, length, group = plan[-1]
            end = max(address + length, it.end)
            if end - address <= MAX_SPAN_BYTES and model.table.is_defined(address, end - address):
                plan[-1] = (address, end - address, [*group, it])
                continue
        plan.append((it.address, it.size, [it]))
    return plan


def check_writable(model: Model, item: Item, dxl_id: int) -> None:
    """:class:`ItemAccessError` for a read-only item (a motor would answer Access Error)."""
    if not item.writable:
        raise ItemAccessError(f"ID {dxl_id}: {item.name} is read-only ({model.name})")


def limit_items(item: Item) -> tuple[tuple[str, bool] | None, tuple[str, bool] | None]:
    """The items bounding writes of ``item`` at run time, as ``(name, negated)``, low and high."""

    def parse(spec: str | None) -> tuple[str, bool] | None:
        if spec is None:
            return None
        return (spec[1:], True) if spec.startswith("-") else (spec, False)

    return parse(item.limit_min), parse(item.limit_max)


def check_value(
    model: Model,
    item: Item,
    raw: int,
    dxl_id: int,
    limits: Mapping[str, int] | None = None,
) -> None:
    """Raise :class:`ValueRangeError` unless ``raw`` may be written to ``item``.

    Checks the listed values, the static range and, given ``limits`` (raw values of the limit
    items read from the motor), the run-time bounds (e.g. goal position within the position
    limits, goal torque within +-torque limit).
    """
    unit, scale = si_unit(model, item)
    if item.values is not None and raw not in item.values:
        raise ValueRangeError(dxl_id, item.name, raw, item.min, item.max, values=item.values)
    low, high, names = item.min, item.max, []
    for bound, is_low in zip(limit_items(item), (True, False), strict=True):
        if bound is None or limits is None or bound[0] not in limits:
            continue
        value = -limits[bound[0]] if bound[1] else limits[bound[0]]
        names.append(("-" if bound[1] else "") + bound[0])
        low, high = (max(low, value), high) if is_low else (low, min(high, value))
    if not low <= raw <= high:
        raise ValueRangeError(
            dxl_id, item.name, raw, low, high, si_unit=unit, si_per_raw=scale, limits=tuple(names)
        )
