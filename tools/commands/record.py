"""``strider record``: record a robot's telemetry into an MCAP file."""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import threading

NAME = ("record",)
HELP = "record every telemetry record into an MCAP file (JSON + raw channels, ZSTD)"


def positive(text: str) -> float:
    """An argparse type: a finite number > 0."""
    value = float(text)
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


def configure(parser: argparse.ArgumentParser) -> None:
    from tools.commands.monitor import add_endpoint_flags

    parser.add_argument("file", metavar="FILE.mcap", help="the recording to write")
    add_endpoint_flags(parser)
    parser.add_argument("--duration", type=positive, default=None, metavar="S",
                        help="stop S seconds after the first record")
    parser.add_argument("--count", type=int, default=None, metavar="N",
                        help="stop after N records")
    parser.add_argument("--idle", type=positive, default=None, metavar="S",
                        help="stop when no record came for S seconds (after the first)")
    parser.add_argument("--wait", type=positive, default=None, metavar="S",
                        help="give up if no record came within S seconds (default: wait)")
    parser.add_argument("--nominal-single-support", type=positive, default=None, metavar="S",
                        help="nominal single support [s] stored in the file (for strider plot)")
    parser.add_argument("--nominal-double-support", type=positive, default=None, metavar="S",
                        help="nominal double support [s] stored in the file (for strider plot)")
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")


def nominal(args: argparse.Namespace):  # -> host.steps.NominalGait | None
    """The nominal gait the flags give (None if neither flag is given)."""
    from host.steps import NominalGait

    single, double = args.nominal_single_support, args.nominal_double_support
    if single is None and double is None:
        return None
    default = NominalGait()
    return NominalGait(single or default.single_support_s, double or default.double_support_s)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from host.recorder import RecordOptions, record
    from tools.commands.monitor import endpoints
    from tools.errors import CliError

    if args.count is not None and args.count < 1:
        raise CliError(f"--count must be >= 1, got {args.count}")
    human = sys.stderr if args.json else sys.stdout
    connect, listen = endpoints(args)
    options = RecordOptions(Path(args.file), robot=args.robot or "strider", connect=connect,
                            listen=listen, max_records=args.count, duration_s=args.duration,
                            idle_s=args.idle, wait_s=args.wait, gait=nominal(args))
    print(f"recording to {args.file} (Ctrl-C to stop)", file=human)
    stop = threading.Event()
    # Ctrl-C ends a recording normally: the file is finished and the figures reported.
    # (Signal handlers can only be set from the main thread; elsewhere bounds stop it.)
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, lambda signum, frame: stop.set()) if main else None
    try:
        report = record(options, stop=stop, notify=lambda text: print(text, file=human))
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    print(f"wrote {report.records_written} records to {report.path}: "
          f"{report.file_size_bytes / 1e6:.2f} MB, "
          f"{report.bytes_per_minute / 1e6:.2f} MB per minute of telemetry "
          f"({report.telemetry_s:.1f} s, {report.time_base} time)\n"
          f"dropped {report.dropped}, cycles missing {report.missing_cycles}, "
          f"refused {report.refused}, publisher restarts {report.restarts}; "
          f"stopped by {report.stopped_by}", file=human)
    if args.json:
        print(json.dumps(report.as_dict()))
    return 0 if report.records_written > 0 else 1
