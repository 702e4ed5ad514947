"""``dxl scan`` and ``dxl ping``: who is on the chain.

``scan`` pings every ID of ``--ids`` (default 0-252) at each ``--baud`` rate in turn with a
short timeout and prints one line per motor; exit status 1 when none answered. ``--broadcast``
uses one broadcast ping per rate instead (faster; every motor answers in turn).
"""

from __future__ import annotations

import argparse

from firmware_py.bus import PingReply
from tools.dxl.session import (
    SCAN_MARGIN_S,
    check_model,
    motor_id,
    one_baud,
    open_session,
    parse_bauds,
    parse_ids,
    report_alerts,
    warn,
)


def describe(reply: PingReply, baud_bps: int | None = None) -> str:
    """``ID   1  H54-200-S500-R  model 54024  firmware 26  1000000 bps``."""
    at = f"  {baud_bps} bps" if baud_bps is not None else ""
    return (
        f"ID {reply.dxl_id:3d}  {reply.model_name:<16}  model {reply.model_number:5d}  "
        f"firmware {reply.firmware_version}{at}"
    )


def run_scan(args: argparse.Namespace) -> int:
    bauds = parse_bauds(args.baud)
    ids = parse_ids(args.ids)
    found = 0
    with open_session(args, bauds[0], floor_margin_s=SCAN_MARGIN_S) as session:
        for baud in bauds:
            session.set_baud(baud)
            what = "broadcast ping" if args.broadcast else f"IDs {args.ids}"
            warn(f"scanning {what} at {baud} bps")
            if args.broadcast:
                replies = [r for r in session.client.broadcast_ping() if r.dxl_id in ids]
            else:
                result = session.client.scan(ids)
                replies = result.found
                for error in result.errors:
                    warn(f"warning: {error}")
            for reply in replies:
                print(describe(reply, baud), flush=True)
            found += len(replies)
        report_alerts(session)
    warn(f"{found} motor{'s' if found != 1 else ''} found")
    return 0 if found else 1


def run_ping(args: argparse.Namespace) -> int:
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        print(describe(session.client.ping(args.id)))
        report_alerts(session)
    return 0


def register(commands: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add ``scan`` and ``ping``."""
    scan = commands.add_parser(
        "scan",
        parents=[common],
        help="ping every ID (or --ids) at one or several --baud rates",
        description=__doc__,
    )
    scan.add_argument("--ids", default="0-252", help="IDs to ping, e.g. 1-20 or 1,3,7 (0-252)")
    scan.add_argument(
        "--broadcast", action="store_true", help="one broadcast ping per rate instead of one per ID"
    )
    scan.set_defaults(_run=run_scan)
    ping = commands.add_parser("ping", parents=[common], help="ping one motor: model and firmware")
    ping.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    ping.set_defaults(_run=run_ping)
