"""``strider bench walk``: the whole stack walking in lockstep: speed, compute, allocation."""

from __future__ import annotations

import argparse
import json
import sys

from tools.commands.sim_walk import add_config_argument, add_rotors_argument

NAME = ("bench", "walk")
HELP = (
    "the whole stack walking in lockstep: simulated seconds per wall second (goal >= 3x), the "
    "walking controller's compute per cycle (goals median 1 ms, p99 2 ms), allocation growth"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="stop after S simulated seconds (default: the whole walk)")
    parser.add_argument("--timing", choices=("fixed", "optimized"), default="optimized",
                        help="timing mode of the walk (default optimized)")
    parser.add_argument("--allocation-cycles", type=int, default=20, metavar="N",
                        help="allocation growth over N and 10 N walking cycles (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="simulator seed (default 0)")
    add_rotors_argument(parser)
    add_config_argument(parser)


def run(args: argparse.Namespace) -> int:
    from sim_bus.robot.stdio import c_stdout_to_stderr
    from tools.benchmarks.walk import bench_walk, format_report
    from tools.errors import CliError

    if args.duration is not None and not args.duration > 0.0:
        raise CliError(f"--duration {args.duration}: must be > 0 s")
    if args.allocation_cycles < 1:
        raise CliError("--allocation-cycles: must be >= 1")
    with c_stdout_to_stderr():
        figures = bench_walk(args.duration, args.allocation_cycles, args.timing, args.seed,
                             args.rotors, args.config)
    print(format_report(figures), file=sys.stderr if args.json else sys.stdout)
    if args.json:
        print(json.dumps(figures))
    return 0
