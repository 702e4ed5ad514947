"""``strider dev walk``: the whole-body walking controller on the PyBullet plant, no buses.

The direct development harness (``tools.harness.direct``): joint torques straight to the plant,
state from its ground truth and F/T readings. Prints the steps taken, the fall, the landing
errors, the step durations, the RMS CoP error and the controller's compute time.
"""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("dev", "walk")
HELP = "walk the whole-body controller on the plant through the direct harness (no bus)"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--timing", choices=("fixed", "optimized"), default="optimized",
                        help="fixed: eq. 5 at nominal timing; optimized: eq. 7 (default)")
    parser.add_argument("--solver", choices=("analytic", "exact"), default="analytic",
                        help="eq. 7 solver of the optimized planner (default: analytic)")
    parser.add_argument("--push", action="append", metavar="SPEC", default=[],
                        help="FORCE@WHEN[:DIR][/DURATION] on the pelvis, e.g. 100@s3:0.5:x")
    parser.add_argument("--steps", type=int, default=11, help="steps in the plan (default 11)")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the spawn perturbation (default 0)")
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument("--plot", metavar="PNG", default=None, help="write a plot of the walk")


def run(args: argparse.Namespace) -> int:
    from firmware_py.lip.params import GaitParams
    from firmware_py.lipsim.config import SolverName, Timing
    from firmware_py.walking.config import WalkingConfig
    from tools.commands.lip_walk import lip_push
    from tools.errors import CliError
    from tools.harness.direct import HarnessConfig, pushes_for, run_walk
    from tools.harness.record import RMS_COP_DEFINITION
    from tools.push_spec import format_push, parse_pushes

    if args.steps < 1:
        raise CliError(f"--steps: must be >= 1, got {args.steps}")
    specs = parse_pushes(args.push)
    for spec in specs:
        step = getattr(spec.onset, "step", None)
        if step is not None and step > args.steps:
            raise CliError(f"--push {spec.text!r}: step {step} is past the last step {args.steps}")
    walking = WalkingConfig(gait=GaitParams(step_count=args.steps), timing=Timing(args.timing),
                            solver=SolverName(args.solver))
    pushes = pushes_for([lip_push(s) for s in specs])
    config = HarnessConfig(walking=walking, seed=args.seed, pushes=pushes)
    summary, record = run_walk(config)
    human = sys.stderr if args.json else sys.stdout
    print(f"whole-body walk (direct harness): {summary.timing} timing, "
          f"{summary.steps_planned} steps planned, seed {summary.seed}", file=human)
    fell = f"yes, {summary.fall_reason} at t = {summary.fall_time_s:.3f} s" if summary.fell \
        else "no"
    print(f"steps taken: {summary.steps_taken}   fell: {fell}", file=human)
    landing = " ".join(f"{e * 100:.1f}" for e in summary.landing_errors_m)
    print(f"landing error per step [cm]: {landing}", file=human)
    print("single-support durations [s]: "
          + " ".join(f"{d:.3f}" for d in summary.step_durations_s), file=human)
    print(f"RMS CoP error: {summary.rms_cop_error_m:.4f} m (measured CoP vs the plan's nominal "
          f"CoP; commanded vs nominal {summary.rms_cop_command_error_m:.4f} m)", file=human)
    for spec, onset in zip(specs, summary.push_onsets_s, strict=True):
        when = "never reached" if onset is None else f"from t = {onset:.3f} s"
        print(f"push {format_push(spec)}: {when}", file=human)
    print(f"controller compute per cycle: median {summary.controller_median_us:.0f} us, "
          f"p99 {summary.controller_p99_us:.0f} us; planner median "
          f"{summary.planner_median_us:.0f} us; {summary.plant_steps_per_s:.0f} plant steps/s "
          f"for the whole loop ({summary.physics_steps_per_s:.0f}/s for the physics alone; "
          f"{summary.sim_time_s:.2f} s simulated in {summary.wall_time_s:.1f} s)", file=human)
    if args.json:
        print(json.dumps({
            "timing": summary.timing,
            "solver": args.solver,
            "seed": summary.seed,
            "steps_planned": summary.steps_planned,
            "steps_taken": summary.steps_taken,
            "fell": summary.fell,
            "fall_reason": summary.fall_reason,
            "fall_time_s": summary.fall_time_s,
            "landing_errors_m": list(summary.landing_errors_m),
            "max_landing_error_m": summary.max_landing_error_m,
            "step_durations_s": list(summary.step_durations_s),
            "touchdown_times_s": list(summary.touchdown_times_s),
            "rms_cop_error_m": summary.rms_cop_error_m,
            "rms_cop_error_definition": RMS_COP_DEFINITION,
            "rms_cop_command_error_m": summary.rms_cop_command_error_m,
            "early_touchdowns": summary.early_touchdowns,
            "late_touchdowns": summary.late_touchdowns,
            "pushes": [format_push(s) for s in specs],
            "push_onset_times_s": list(summary.push_onsets_s),
            "push_impulses_ns": [s.impulse_ns for s in specs],
            "push_detections": summary.push_detections,
            "solves": summary.solves,
            "controller_median_us": summary.controller_median_us,
            "controller_p99_us": summary.controller_p99_us,
            "planner_median_us": summary.planner_median_us,
            "planner_p99_us": summary.planner_p99_us,
            "plant_steps_per_s": summary.plant_steps_per_s,
            "physics_steps_per_s": summary.physics_steps_per_s,
            "sim_time_s": summary.sim_time_s,
            "wall_time_s": summary.wall_time_s,
        }))
    if args.plot is not None:
        from tools.harness.plot import plot_dev_walk

        try:
            plot_dev_walk(summary, record, walking.gait, pushes, args.plot)
        except OSError as exc:
            raise CliError(f"--plot {args.plot}: cannot write: {exc.strerror}") from None
        print(f"wrote {args.plot}", file=human)
    return 0
