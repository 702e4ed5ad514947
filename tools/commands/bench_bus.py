"""``strider bench bus``: emulated DYNAMIXEL bus, simulated wire time per cycle and speed."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("bench", "bus")
HELP = (
    "emulated DYNAMIXEL bus: simulated wire time per 200 Hz cycle (1, 3, 4.5 Mbps; return "
    "delay 0 and 250) and in-process emulator throughput"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument(
        "--cycles",
        type=int,
        default=2000,
        metavar="N",
        help="timed robot bus cycles for the throughput figures (default 2000)",
    )


def run(args: argparse.Namespace) -> int:
    from tools.benchmarks.bus import format_report, run_benchmark
    from tools.errors import CliError

    if args.cycles < 1:
        raise CliError(f"--cycles must be >= 1, got {args.cycles}")
    figures = run_benchmark(cycles=args.cycles)
    human = sys.stderr if args.json else sys.stdout
    print(format_report(figures), file=human)
    if args.json:
        print(json.dumps(figures))
    return 0
