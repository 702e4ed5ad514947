"""``strider bench protocol``: time one 200 Hz bus cycle of the DYNAMIXEL codec hot path."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("bench", "protocol")
HELP = "DYNAMIXEL codec: encode/decode one 20-motor bus cycle; median/p99 us, allocation growth"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument(
        "--cycles",
        type=int,
        default=10_000,
        metavar="N",
        help="timed cycles of the hot path (default 10000; the baseline runs N/10)",
    )


def run(args: argparse.Namespace) -> int:
    from tools.benchmarks.protocol import format_report, run_benchmark
    from tools.errors import CliError

    if args.cycles < 1:
        raise CliError(f"--cycles must be >= 1, got {args.cycles}")
    result = run_benchmark(cycles=args.cycles)
    human = sys.stderr if args.json else sys.stdout
    print(format_report(result), file=human)
    if args.json:
        print(json.dumps(result))
    return 0
