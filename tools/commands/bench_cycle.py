"""``strider bench cycle``: compute time and allocation of the whole 200 Hz cycle, in lockstep."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("bench", "cycle")
HELP = (
    "the whole 200 Hz cycle on the simulated robot (standing controller): compute time per "
    "cycle without I/O (median/p99 vs a baseline), firmware allocation growth over N and 10 N"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument(
        "--cycles", type=int, default=2000, metavar="N", help="timed standing cycles (2000)"
    )
    parser.add_argument(
        "--allocation-cycles",
        type=int,
        default=100,
        metavar="N",
        help="allocation growth over N and 10 N cycles, under tracemalloc (default 100)",
    )


def run(args: argparse.Namespace) -> int:
    from tools.commands.run import c_stdout_to_stderr
    from tools.errors import CliError

    if args.cycles < 10 or args.allocation_cycles < 10:
        raise CliError("--cycles and --allocation-cycles must be at least 10")
    human = sys.stderr if args.json else sys.stdout
    with c_stdout_to_stderr():
        from tools.benchmarks.cycle import bench_cycle, format_report

        figures = bench_cycle(
            args.cycles,
            args.allocation_cycles,
            progress=lambda line: print(line, file=sys.stderr),
        )
    print(format_report(figures), file=human)
    if args.json:
        print(json.dumps(figures))
    return 0
