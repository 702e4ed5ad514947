"""``dxl monitor``: live present values of one or several motors.

``monitor --id 1,2 --items present_position,present_current --rate 10 --count 50`` prints one
line per motor per sample, paced at ``--rate`` [Hz], until ``--count`` samples or Ctrl-C. A
sample without a reply is reported on stderr and the monitor goes on.
"""

from __future__ import annotations

import argparse
import time

from firmware_py.bus import CorruptReplyError, DxlClient, NoReplyError
from firmware_py.bus.items import si_unit
from tools.dxl.session import check_model, one_baud, open_session, parse_ids, report_alerts, warn
from tools.dxl.units import format_si
from tools.errors import CliError

DEFAULT_ITEMS = "present_position,present_velocity,present_current,present_temperature"


def sample_line(client: DxlClient, dxl_id: int, names: list[str]) -> str:
    """``ID 1  present_position 0.5000 rad  present_current 0.16 A ...`` from one read."""
    model = client.model_of(dxl_id)
    values = client.read_items_raw(dxl_id, names)
    parts = []
    for name in names:
        unit, scale = si_unit(model, model.item(name))
        raw = values[name]
        parts.append(f"{name} {format_si(raw * scale, unit, scale) if scale else raw}")
    return f"ID {dxl_id:3d}  " + "  ".join(parts)


def run_monitor(args: argparse.Namespace) -> int:
    ids = parse_ids(args.id)
    names = [name.strip() for name in args.items.split(",") if name.strip()]
    if args.rate <= 0:
        raise CliError(f"--rate {args.rate}: must be positive [Hz]")
    if args.count is not None and args.count < 1:
        raise CliError(f"--count {args.count}: must be at least 1")
    period = 1.0 / args.rate
    with open_session(args, one_baud(args)) as session:
        client = session.client
        for dxl_id in ids:
            check_model(args, session, dxl_id)
            for name in names:
                client.item(dxl_id, name)  # unknown names fail before the first sample
        sample = 0
        next_at = time.monotonic()
        try:
            while args.count is None or sample < args.count:
                for dxl_id in ids:
                    try:
                        print(sample_line(client, dxl_id, names), flush=True)
                    except (NoReplyError, CorruptReplyError) as exc:
                        warn(f"warning: {exc}")
                sample += 1
                if args.count is not None and sample >= args.count:
                    break
                next_at += period
                time.sleep(max(0.0, next_at - time.monotonic()))
        except KeyboardInterrupt:
            warn(f"stopped after {sample} samples")
        report_alerts(session)
    return 0


def register(commands: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add ``monitor``."""
    monitor = commands.add_parser(
        "monitor", parents=[common], help="live present values", description=__doc__
    )
    monitor.add_argument("--id", required=True, help="motor IDs, e.g. 1 or 1,2,5-8")
    monitor.add_argument(
        "--items", default=DEFAULT_ITEMS, help=f"comma-separated items ({DEFAULT_ITEMS})"
    )
    monitor.add_argument("--rate", type=float, default=10.0, help="samples per second [Hz] (10)")
    monitor.add_argument("--count", type=int, default=None, help="stop after K samples")
    monitor.set_defaults(_run=run_monitor)
