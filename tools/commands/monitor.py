"""``strider monitor``: watch a robot's telemetry live in the terminal (and in plots)."""

from __future__ import annotations

import argparse
import sys

NAME = ("monitor",)
HELP = "live terminal dashboard of a robot's telemetry over Zenoh (loopback by default)"


def add_endpoint_flags(parser: argparse.ArgumentParser, default_side: str = "connect") -> None:
    """``--connect``, ``--listen`` and ``--robot``, shared by monitor, record and replay."""
    parser.add_argument("--connect", action="append", default=[], metavar="tcp/HOST:PORT",
                        help="Zenoh endpoint to connect to (repeatable; default "
                        + ("tcp/127.0.0.1:7447)" if default_side == "connect" else "none)"))
    parser.add_argument("--listen", action="append", default=[], metavar="tcp/HOST:PORT",
                        help="Zenoh endpoint to listen on (repeatable; default "
                        + ("tcp/127.0.0.1:7447)" if default_side == "listen" else "none)"))
    parser.add_argument("--robot", default=None, metavar="NAME",
                        help="robot name in the key strider/NAME/telemetry (default strider)")


def endpoints(args: argparse.Namespace, default_side: str = "connect"):
    """``(connect, listen)`` tuples; the default endpoint on ``default_side`` if none given."""
    from host.zenoh_session import DEFAULT_ENDPOINT

    connect, listen = tuple(args.connect), tuple(args.listen)
    if not connect and not listen:
        if default_side == "connect":
            connect = (DEFAULT_ENDPOINT,)
        else:
            listen = (DEFAULT_ENDPOINT,)
    return connect, listen


def configure(parser: argparse.ArgumentParser) -> None:
    add_endpoint_flags(parser)
    parser.add_argument("--once", action="store_true",
                        help="print one dashboard as plain text and exit (waits up to "
                        "--duration, default 10 s)")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="stop after S seconds (default: until Ctrl-C)")
    parser.add_argument("--plot", action="store_true",
                        help="also show live plots: DCM/CoP against time and a top view")
    parser.add_argument("--width", type=int, default=120, help="--once text width (default 120)")


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from host.monitor import MonitorOptions, monitor_live, monitor_once
    from tools.errors import CliError

    if args.duration is not None and not args.duration > 0:
        raise CliError(f"--duration must be > 0 s, got {args.duration}")
    if args.once and args.plot:
        raise CliError("--once and --plot do not go together")
    connect, listen = endpoints(args)
    options = MonitorOptions(robot=args.robot or "strider", connect=connect, listen=listen,
                             once=args.once, duration_s=args.duration, plot=args.plot,
                             width=args.width)
    if args.once:
        return monitor_once(options, sys.stdout, lambda text: print(text, file=sys.stderr))
    return monitor_live(options, Console())
