"""``dxl read``, ``dxl write`` and ``dxl dump``: control-table items by name, in SI units.

``read --id 1 present_position`` prints ``present_position = 0.5000 rad (39945 raw)``
(``--raw``: the raw value only). ``write --id 1 goal_position 30deg`` takes ``0.5rad``,
``30deg``, ``1.2A``, ``500raw`` or a bare (raw) number and checks the table's range and the
motor's limits before sending. ``dump`` prints the whole table, skipping the indirect
address/data blocks unless ``--all``.
"""

from __future__ import annotations

import argparse
import re

from firmware_py.bus import DxlClient, ValueRangeError
from firmware_py.bus.items import read_plan, si_unit
from protocol.tables import Item, Model
from tools.dxl.session import check_model, motor_id, one_baud, open_session, report_alerts
from tools.dxl.units import format_si, format_value, raw_of, to_si
from tools.errors import CliError

#: What a negative value looks like on the command line: ``-3``, ``-0.25rad``, ``-.5deg``.
NEGATIVE_VALUE = re.compile(r"^-\.?\d")


def _line(model: Model, item: Item, raw: int, raw_only: bool) -> str:
    unit, scale = si_unit(model, item)
    return f"{item.name} = {format_value(raw, unit, scale, raw_only=raw_only)}"


def run_read(args: argparse.Namespace) -> int:
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        client = session.client
        model = client.model_of(args.id)
        items = [client.item(args.id, name) for name in args.items]
        values = client.read_items_raw(args.id, args.items)
        for it in items:
            print(_line(model, it, values[it.name], args.raw))
        report_alerts(session)
    return 0


def range_message(exc: ValueRangeError, text: str) -> str:
    """``goal_position: 3.5rad is outside -3.1416..3.1416 rad (raw ..., set by ...)``."""
    if exc.values is not None:
        return f"{exc.item}: {text} is not one of {', '.join(str(v) for v in exc.values)}"
    by = f", set by {'/'.join(exc.limits)}" if exc.limits else ""
    if exc.si_per_raw is None or not exc.si_unit:
        return f"{exc.item}: {text} is outside {exc.low}..{exc.high}{by}"
    low = format_si(exc.low * exc.si_per_raw, "", exc.si_per_raw)
    high = format_si(exc.high * exc.si_per_raw, exc.si_unit, exc.si_per_raw)
    return f"{exc.item}: {text} is outside {low}..{high} (raw {exc.low}..{exc.high}{by})"


def write_value(client: DxlClient, dxl_id: int, name: str, text: str) -> int:
    """Parse ``text`` for item ``name``, range-check and write it; returns the raw value."""
    unit, scale = si_unit(client.model_of(dxl_id), client.item(dxl_id, name))
    value = to_si(name, text, unit)
    if value is not None and scale is None:
        raise CliError(f"{name}: the scale of {unit} is unknown for this model; give a raw value")
    raw = raw_of(name, text) if value is None else client.to_raw(dxl_id, name, value)
    try:
        client.write_item_raw(dxl_id, name, raw)
    except ValueRangeError as exc:
        raise CliError(f"ID {dxl_id}: {range_message(exc, text)}") from None
    return raw


def run_write(args: argparse.Namespace) -> int:
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        client = session.client
        raw = write_value(client, args.id, args.item, args.value)
        model = client.model_of(args.id)
        print(f"ID {args.id}: wrote {_line(model, model.item(args.item), raw, False)}")
        report_alerts(session)
    return 0


def dump_items(model: Model, everything: bool) -> list[Item]:
    """The items ``dump`` shows: all, or all but the indirect address/data blocks."""
    return [it for it in model.table if everything or not it.name.startswith("indirect_")]


def run_dump(args: argparse.Namespace) -> int:
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        client = session.client
        reply = client.ping(args.id)
        model = client.model_of(args.id)
        print(
            f"ID {args.id}: {model.name} (model {model.number}), firmware {reply.firmware_version}"
        )
        print(f"{'addr':>4} {'size':>4}  {'item':<26} {'value':<30} access")
        for address, length, group in read_plan(model, dump_items(model, args.all)):
            data = client.read(args.id, address, length, group[0] if len(group) == 1 else None)
            for it in group:
                raw = it.decode(data, it.address - address)
                unit, scale = si_unit(model, it)
                shown = format_value(raw, unit, scale)
                where = f"{it.address:4d} {it.size:4d}"
                print(f"{where}  {it.name:<26} {shown:<30} {it.access:<2} {it.area}")
        report_alerts(session)
    return 0


def register(commands: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add ``read``, ``write`` and ``dump``."""
    read = commands.add_parser(
        "read", parents=[common], help="read items by name (SI units)", description=__doc__
    )
    read.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    read.add_argument("items", nargs="+", metavar="ITEM", help="item names, e.g. present_position")
    read.add_argument("--raw", action="store_true", help="print raw register values only")
    read.set_defaults(_run=run_read)
    write = commands.add_parser(
        "write", parents=[common], help="write one item (units: rad, deg, A, ..., raw)"
    )
    write.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    write.add_argument("item", metavar="ITEM", help="item name, e.g. goal_position")
    write.add_argument("value", metavar="VALUE", help="e.g. 0.5rad, 30deg, 1.2A, 500raw, 500")
    # argparse takes "-0.25rad" for an option (only bare negative numbers are exempt); a value
    # with a unit is a value too.
    write._negative_number_matcher = NEGATIVE_VALUE
    write.set_defaults(_run=run_write)
    dump = commands.add_parser("dump", parents=[common], help="print the whole control table")
    dump.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    dump.add_argument("--all", action="store_true", help="include the indirect blocks")
    dump.set_defaults(_run=run_dump)
