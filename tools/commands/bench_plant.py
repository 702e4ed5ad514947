"""``strider bench plant``: the whole simulated robot in lockstep, simulated s per wall s."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("bench", "plant")
HELP = (
    "PyBullet plant + 20 emulated DYNAMIXEL motors on 3 chains + CAN sensor nodes in lockstep, "
    "driven by a minimal bus master: real-time factor and its split (goal >= 5x)"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument(
        "--duration", type=float, default=10.0, metavar="S", help="simulated seconds (default 10)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the simulator (default 0)")
    parser.add_argument(
        "--terrain", choices=("flat", "bricks"), default="flat", help="what the robot stands on"
    )
    parser.add_argument(
        "--baseline-steps",
        type=int,
        default=2000,
        metavar="N",
        help="physics steps of the bare-plant baseline (default 2000)",
    )


def _report(f: dict[str, object]) -> str:
    verdict = "meets" if f["meets_goal"] else "BELOW"
    return "\n".join(
        [
            f"whole robot in lockstep: {f['motors']} motors on 3 chains, IMU + 2 F/T on CAN, "
            f"{f['terrain']} terrain, seed {f['seed']}; {f['cycles']} cycles of 5 ms "
            f"({f['sim_s']:.2f} s simulated)",
            f"  real-time factor {f['realtime_factor']:.2f}x simulator alone "
            f"({verdict} the {f['goal_realtime_factor']:g}x goal), "
            f"{f['realtime_factor_with_host']:.2f}x with the bench's bus master",
            f"  split: physics {100 * f['physics_share']:.1f} %, devices "
            f"{100 * f['devices_share']:.1f} %, CAN {100 * f['can_share']:.1f} %, loop "
            f"{100 * f['other_share']:.1f} %",
            f"  per 1 ms step: physics {f['physics_us_per_step']:.0f} us, devices "
            f"{f['devices_us_per_step']:.0f} us (bus instructions "
            f"{f['bus_instructions_us_per_cycle']:.0f} us per 5 ms cycle), CAN "
            f"{f['can_us_per_step']:.0f} us",
            f"  baseline, bare plant (robot held): {f['plant_only_realtime_factor']:.2f}x; "
            f"the whole robot runs at {f['realtime_factor_ratio_to_plant_only']:.2f} of it",
            f"  fresh replies {100 * f['fresh_replies_fraction']:.1f} %, "
            f"{f['can_frames_received']} CAN frames; pelvis {f['pelvis_height_start_m']:.3f} -> "
            f"{f['pelvis_height_end_m']:.3f} m ({'fell' if f['fell'] else 'standing'})",
        ]
    )


def run(args: argparse.Namespace) -> int:
    from sim_bus.robot.stdio import c_stdout_to_stderr
    from tools.benchmarks.plant import bench_plant
    from tools.errors import CliError

    if not args.duration > 0:
        raise CliError(f"--duration {args.duration}: must be > 0 s")
    if args.baseline_steps < 100:
        raise CliError(f"--baseline-steps {args.baseline_steps}: at least 100")
    with c_stdout_to_stderr():  # PyBullet prints to fd 1: keep stdout for the JSON object
        figures = bench_plant(args.duration, args.seed, args.terrain, args.baseline_steps)
    if args.json:
        print(_report(figures), file=sys.stderr)
        print(json.dumps(figures))
    else:
        print(_report(figures))
    return 0
