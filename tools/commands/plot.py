"""``strider plot``: PNG figures of a recorded experiment."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("plot",)
HELP = "PNG figures of a recording: top view, DCM/CoP, step durations, currents, timing"


def configure(parser: argparse.ArgumentParser) -> None:
    from tools.commands.record import positive

    parser.add_argument("file", metavar="FILE.mcap", help="a recording made by strider record")
    parser.add_argument("--out", required=True, metavar="DIR", help="folder for the PNG files")
    parser.add_argument("--nominal-single-support", type=positive, default=None, metavar="S",
                        help="nominal single support [s] (default: the file's, else 0.6)")
    parser.add_argument("--nominal-double-support", type=positive, default=None, metavar="S",
                        help="nominal double support [s] (default: the file's, else 0.15)")
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")


def run(args: argparse.Namespace) -> int:
    from host.plots import make_plots, nominal_gait
    from host.recording import load_recording

    recording = load_recording(args.file)
    if recording.unfinished is not None:
        print(f"warning: {recording.unfinished}", file=sys.stderr)
    gait = nominal_gait(recording, args.nominal_single_support, args.nominal_double_support)
    paths = make_plots(recording, args.out, gait)
    human = sys.stderr if args.json else sys.stdout
    print(f"{len(recording.raw)} records of {recording.channel.key} from {args.file}; nominal "
          f"{gait.single_support_s:g} s single + {gait.double_support_s:g} s double support",
          file=human)
    for path in paths:
        print(f"wrote {path}", file=human)
    if args.json:
        print(json.dumps({"records": len(recording.raw), "figures": [str(p) for p in paths],
                          "nominal_single_support_s": gait.single_support_s,
                          "nominal_double_support_s": gait.double_support_s}))
    return 0
