"""``strider bench record``: does ``strider record`` keep up with 200 Hz telemetry?"""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("bench", "record")
HELP = ("publish 200 Hz synthetic telemetry through the runtime's publisher and record it: "
        "records lost (goal 0), file size per minute, recorder throughput")


def configure(parser: argparse.ArgumentParser) -> None:
    from tools.commands.record import positive

    parser.add_argument("--minutes", type=positive, default=0.2, metavar="M",
                        help="minutes of 200 Hz telemetry (default 0.2 = 2400 records)")
    parser.add_argument("--fast", action="store_true",
                        help="publish as fast as the recorder keeps up instead of at 200 Hz "
                        "(--minutes 10 --fast: 120 000 records)")
    parser.add_argument("--window", type=int, default=256, metavar="N",
                        help="--fast: at most N records published ahead of the recorder")
    parser.add_argument("--keep", default=None, metavar="FILE.mcap",
                        help="keep the recording here (default: a temporary file, deleted)")
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tools.benchmarks.record import bench_record
    from tools.errors import CliError

    if args.window < 1:
        raise CliError(f"--window must be >= 1, got {args.window}")
    human = sys.stderr if args.json else sys.stdout
    mode = "as fast as the recorder keeps up" if args.fast else "paced at 200 Hz"
    print(f"bench record: {args.minutes:g} min of 200 Hz telemetry, {mode} ...", file=human)
    result = bench_record(args.minutes, args.fast, Path(args.keep) if args.keep else None,
                          args.window)
    print(f"published {result.records_published} records of {result.record_size_bytes} B, "
          f"recorded {result.records_written}, lost {result.records_lost} "
          f"(dropped {result.dropped}, cycles missing {result.missing_cycles}, "
          f"publisher errors {result.publisher_errors}, ring dropped {result.ring_dropped})\n"
          f"file {result.file_size_bytes / 1e6:.2f} MB for {result.telemetry_minutes:.2f} min: "
          f"{result.file_mb_per_minute:.2f} MB per minute of 200 Hz telemetry\n"
          f"recorder {result.recorder_records_per_s:.0f} records/s in {result.elapsed_s:.1f} s "
          f"({result.realtime_factor:.2f} x 200 Hz)", file=human)
    if args.json:
        print(json.dumps(result.as_dict()))
    return 0 if result.records_lost == 0 else 1
