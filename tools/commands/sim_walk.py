"""``strider sim walk``: the walking controller through the whole stack, in lockstep."""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # for annotations only: the top level imports the standard library alone
    from typing import TextIO

    from tools.sim_walk.config import SimWalkConfig
    from tools.sim_walk.run import WalkRun

NAME = ("sim", "walk")
HELP = (
    "walk the simulated robot through the whole stack (Protocol 2.0 buses, CAN sensors, 200 Hz "
    "runtime, estimator, planner, controller) on the paper's bricks, optionally pushed"
)

EPILOG = """\
sequence: start-up (ping, models, settings), CHECK, STAND (torque on; the pelvis hangs in the
simulator's harness while the estimator learns its gyro bias, then is let go), the operator's
WALK, the steps, rest, stop (SAFE -> OFF). Pushes act on the pelvis: WHEN in seconds counts from
the walk command (the controller settles 0.5 s in double support first); sK:P from the moment
the controller's gait schedule entered step K's single support, plus P x the nominal 0.6 s.
A fall: pelvis below 0.6 z_c, trunk tilt past 45 deg, a link other than a foot on the terrain,
or the runtime leaving WALK by itself (a safety fault such as FALL or JOINT_LIMIT).
--publish also puts every record on Zenoh (strider record / monitor on the same endpoint).
--out DIR writes walk.mcap (read it with strider plot), summary.json and the figures
top_view.png (footholds, CoM, DCM, CoP, pushes), dcm_cop_time.png, step_durations.png,
joint_currents.png, cycle_timing.png.
"""


def configure(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EPILOG
    parser.add_argument("--timing", choices=("fixed", "optimized"), default="optimized",
                        help="fixed: eq. 5 at nominal timing; optimized: eq. 7 every 100 ms "
                        "and on a detected push (default)")
    parser.add_argument("--push", action="append", metavar="SPEC", default=[],
                        help="FORCE@WHEN[:DIR][/DURATION], e.g. 100@s3:0.5:x/0.1 (repeatable)")
    parser.add_argument("--steps", type=int, default=11, help="steps in the plan (default 11)")
    parser.add_argument("--seed", type=int, default=0, help="simulator seed (default 0)")
    add_rotors_argument(parser)
    add_config_argument(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="write the recording, summary.json and the figures into DIR")
    parser.add_argument("--publish", action="store_true",
                        help="also publish the telemetry on Zenoh while walking (nothing "
                        "dropped: strider record / monitor on the same endpoint)")
    parser.add_argument("--zenoh-listen", action="append", metavar="ENDPOINT", default=None,
                        help="with --publish: listen here (default tcp/127.0.0.1:7447)")
    parser.add_argument("--zenoh-connect", action="append", metavar="ENDPOINT", default=[],
                        help="with --publish: connect here (repeatable)")
    parser.add_argument("--wait", type=float, default=10.0, metavar="S",
                        help="with --publish: wait this long for a subscriber first (default 10)")


def add_rotors_argument(parser: argparse.ArgumentParser) -> None:
    """``--rotors lumped|corrected`` (``sim walk``, ``sim table1``, ``sim sweep``)."""
    parser.add_argument("--rotors", choices=("lumped", "corrected"), default="lumped",
                        help="lumped: the plant's reflected rotor inertia in the driven links, "
                        "the controller on the matching model (default); corrected: the "
                        "lumped rotors' fake whole-body momentum cancelled, the controller on "
                        "the firmware's (real robot's) armature model")


def add_config_argument(parser: argparse.ArgumentParser) -> None:
    """``--config FILE`` (``sim walk``, ``sim table1``, ``sim sweep``, ``bench walk``)."""
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="TOML overrides of the walk's configuration: tables [walking], "
                        "[walking.swing], [sim.plant], ... as SimWalkConfig's fields "
                        "(tools/sim_walk/config_file.py); the flags set timing, pushes, seed, "
                        "steps and rotors")


def configured(config: SimWalkConfig, args: argparse.Namespace) -> SimWalkConfig:
    """``config`` on the ``--rotors`` plant, with the ``--config`` file's overrides."""
    from tools.sim_walk.config_file import with_config_file

    return with_config_file(config.with_rotors(args.rotors), args.config)


def walk_config(timing: str, pushes: list[str], steps: int, seed: int) -> SimWalkConfig:
    """The walk the flags describe (shared with ``sim table1`` and ``sim sweep``)."""
    import dataclasses

    from firmware_py.lipsim.config import Timing
    from tools.commands.lip_walk import lip_push
    from tools.errors import CliError
    from tools.push_spec import parse_pushes
    from tools.sim_walk.config import SimWalkConfig, whole_stack_walking

    if steps < 1:
        raise CliError(f"--steps: must be >= 1, got {steps}")
    specs = parse_pushes(pushes)
    for spec in specs:
        step = getattr(spec.onset, "step", None)
        if step is not None and step > steps:
            raise CliError(f"--push {spec.text!r}: step {step} is past the last step {steps}")
    walking = dataclasses.replace(whole_stack_walking(), timing=Timing(timing))
    walking = dataclasses.replace(walking, gait=dataclasses.replace(walking.gait,
                                                                    step_count=steps))
    return SimWalkConfig(walking=walking, seed=seed, pushes=tuple(lip_push(s) for s in specs))


def run(args: argparse.Namespace) -> int:
    from sim_bus.robot.stdio import c_stdout_to_stderr
    from tools.sim_walk.output import summary_json, write_outputs
    from tools.sim_walk.run import run_sim_walk

    config = configured(walk_config(args.timing, args.push, args.steps, args.seed), args)
    human = sys.stderr if args.json else sys.stdout
    with c_stdout_to_stderr():
        walk = _published_walk(config, args, human) if args.publish else run_sim_walk(config)
        paths = (write_outputs(walk, config, args.out, args.config) if args.out is not None
                 else [])
    print(walk.result.text(), file=human)
    if args.config is not None:
        print(f"  configuration: the defaults with the overrides of {args.config}", file=human)
    for path in paths:
        print(f"wrote {path}", file=human)
    if args.json:
        print(json.dumps(summary_json(walk, args.config)))
    return 0


def _published_walk(config: SimWalkConfig, args: argparse.Namespace, human: TextIO) -> WalkRun:
    """The walk with its records also on Zenoh (``--publish``)."""
    from host.zenoh_session import DEFAULT_ENDPOINT
    from protocol.telemetry.schema import TelemetrySchema
    from tools.sim_walk.live import LivePublisher
    from tools.sim_walk.run import run_sim_walk

    listen = tuple(args.zenoh_listen) if args.zenoh_listen else (DEFAULT_ENDPOINT,)
    if args.zenoh_connect and not args.zenoh_listen:
        listen = ()
    with LivePublisher(TelemetrySchema(), listen, tuple(args.zenoh_connect),
                       wait_subscriber_s=args.wait) as live:
        print(f"publishing on {live.where}"
              + ("" if live.subscriber_matched else f" (no subscriber after {args.wait:g} s)"),
              file=human, flush=True)
        walk = run_sim_walk(config, live=live)
    print(f"published {live.published} records", file=human)
    return walk
