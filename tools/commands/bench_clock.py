"""``strider bench clock``: pace the WallClock at 200 Hz and print its period error."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("bench", "clock")
HELP = "run the wall clock at 200 Hz for a few seconds: period error p50/p99/max, overruns"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument(
        "--duration", type=float, default=3.0, metavar="S", help="seconds to run (default 3)"
    )
    parser.add_argument("--period-ms", type=float, default=5.0, help="period in ms (default 5)")
    parser.add_argument(
        "--spin-us",
        type=float,
        default=300.0,
        help="spin tail before each deadline in us (default 300)",
    )
    parser.add_argument(
        "--fifo-priority",
        type=int,
        default=None,
        metavar="P",
        help="ask for SCHED_FIFO priority P (needs privilege)",
    )
    parser.add_argument(
        "--cpu",
        type=int,
        action="append",
        default=None,
        metavar="N",
        help="pin to CPU N (repeatable)",
    )
    parser.add_argument("--mlock", action="store_true", help="mlockall the process")


def run(args: argparse.Namespace) -> int:
    from firmware_py.runtime.clock_bench import bench_clock
    from firmware_py.runtime.realtime import RealtimeConfig, configure_realtime
    from firmware_py.runtime.wall_clock import WallClock
    from tools.errors import CliError

    period_ns = round(args.period_ms * 1e6)
    spin_ns = round(args.spin_us * 1e3)
    if period_ns <= 0 or not 0 <= spin_ns < period_ns:
        raise CliError("--period-ms must be > 0 and --spin-us in [0, period)")
    cycles = int(args.duration * 1e9 / period_ns)
    if cycles < 2:
        raise CliError(f"--duration {args.duration} s is shorter than two periods")
    cpus = tuple(args.cpu) if args.cpu else None
    report = configure_realtime(RealtimeConfig(args.fifo_priority, cpus, args.mlock))
    human = sys.stderr if args.json else sys.stdout
    print(report.message, file=human)
    result = bench_clock(WallClock(period_ns, spin_ns), cycles)
    if args.json:
        out = result.as_dict()
        out["spin_us"] = spin_ns / 1e3
        out["realtime"] = report.message
        print(json.dumps(out))
    else:
        print(
            f"wall clock {result.period_ms:g} ms x {result.cycles} cycles, "
            f"spin {spin_ns / 1e3:g} us\n"
            f"  period error  p50 {result.period_error_p50_us:8.1f} us  "
            f"p99 {result.period_error_p99_us:8.1f} us  max {result.period_error_max_us:8.1f} us\n"
            f"  lateness      p50 {result.lateness_p50_us:8.1f} us  "
            f"p99 {result.lateness_p99_us:8.1f} us  max {result.lateness_max_us:8.1f} us\n"
            f"  overruns {result.overruns}, skipped cycles {result.skipped_cycles}",
            file=human,
        )
    return 0
