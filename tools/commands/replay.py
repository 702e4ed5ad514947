"""``strider replay``: publish a recording again, as the robot would."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("replay",)
HELP = "publish a recording's raw telemetry again on Zenoh, paced by its time stamps"


def configure(parser: argparse.ArgumentParser) -> None:
    from tools.commands.monitor import add_endpoint_flags
    from tools.commands.record import positive

    parser.add_argument("file", metavar="FILE.mcap", help="a recording made by strider record")
    add_endpoint_flags(parser, default_side="listen")
    parser.add_argument("--speed", type=positive, default=1.0, metavar="X",
                        help="X times real time (default 1)")
    parser.add_argument("--wait", type=float, default=10.0, metavar="S",
                        help="wait up to S seconds for a subscriber before starting (default 10)")
    parser.add_argument("--count", type=int, default=None, metavar="N",
                        help="stop after N records")
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from host.replay import ReplayOptions, replay
    from tools.commands.monitor import endpoints
    from tools.errors import CliError

    if args.count is not None and args.count < 1:
        raise CliError(f"--count must be >= 1, got {args.count}")
    if not args.wait >= 0:
        raise CliError(f"--wait must be >= 0 s, got {args.wait}")
    human = sys.stderr if args.json else sys.stdout
    connect, listen = endpoints(args, default_side="listen")
    options = ReplayOptions(Path(args.file), speed=args.speed, listen=listen, connect=connect,
                            robot=args.robot, wait_subscriber_s=args.wait,
                            max_records=args.count)
    report = replay(options, notify=lambda text: print(text, file=human))
    if not report.subscriber_matched:
        print(f"no subscriber within {args.wait:g} s: replayed anyway", file=human)
    print(f"replayed {report.records_published} records ({report.recording_s:.1f} s of "
          f"telemetry) on {report.key} in {report.elapsed_s:.1f} s", file=human)
    if args.json:
        print(json.dumps(report.as_dict()))
    return 0
