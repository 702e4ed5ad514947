"""``strider lip walk``: walk the LIP on the fixed footholds, optionally pushed."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # for annotations only: the top level imports the standard library alone
    from firmware_py.lipsim.config import Push, WalkConfig
    from tools.push_spec import PushSpec

NAME = ("lip", "walk")
HELP = "walk the linear inverted pendulum on the fixed footholds, optionally pushed"

RMS_DEFINITION = (
    "delta_u_RMS = sqrt(mean(du_x^2 + du_y^2)), du = CoP command - the plan's nominal CoP "
    "(stance centre in single support, blended reference in double support), every 5 ms "
    "cycle from the start to rest (or to the fall)"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--timing", choices=("fixed", "optimized"), default="optimized",
                        help="fixed: eq. 5 at nominal timing; optimized: eq. 7 every 100 ms "
                        "and on a detected push (default)")
    parser.add_argument("--solver", choices=("analytic", "exact"), default="analytic",
                        help="eq. 7 solver of the optimized walker (default: analytic)")
    parser.add_argument("--push", action="append", metavar="SPEC", default=[],
                        help="FORCE@WHEN[:DIR][/DURATION], e.g. 100@s3:0.5:x/0.1 (repeatable)")
    parser.add_argument("--steps", type=int, default=11, help="steps in the plan (default 11)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the DCM noise")
    parser.add_argument("--dcm-noise", type=float, default=0.0, metavar="M",
                        help="std of white noise on the measured DCM per axis [m] (default 0)")
    parser.add_argument("--no-push-detection", action="store_true",
                        help="optimized walker re-solves only every 100 ms")
    add_double_support(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument("--plot", metavar="PNG", default=None,
                        help="write a top view like the paper's Fig. 6")


def add_double_support(parser: argparse.ArgumentParser) -> None:
    """The ``--double-support`` flag (shared with ``lip table1`` and ``lip sweep``)."""
    parser.add_argument("--double-support", type=float, default=0.15, metavar="S",
                        help="double-support duration [s] (default 0.15, robot.md; 0 = "
                        "instantaneous support switch)")


def walk_config(args: argparse.Namespace) -> WalkConfig:
    """The :class:`WalkConfig` the flags describe (shared with ``lip table1``/``lip sweep``)."""
    from firmware_py.lip.params import GaitParams
    from firmware_py.lipsim.config import SolverName, Timing, WalkConfig
    from tools.errors import CliError

    if getattr(args, "steps", 11) < 1:
        raise CliError(f"--steps: must be >= 1, got {args.steps}")
    if not (math.isfinite(args.dcm_noise) and args.dcm_noise >= 0.0):
        raise CliError(f"--dcm-noise: must be >= 0, got {args.dcm_noise}")
    if not 0.0 <= args.double_support <= 1.0:
        raise CliError(f"--double-support: must be in [0, 1] s, got {args.double_support}")
    return WalkConfig(
        gait=GaitParams(step_count=getattr(args, "steps", 11),
                        double_support_s=args.double_support),
        timing=Timing(getattr(args, "timing", "optimized")),
        solver=SolverName(getattr(args, "solver", "analytic")),
        dcm_noise_m=args.dcm_noise,
        seed=args.seed,
        push_detection_m=math.inf if args.no_push_detection else 1e-3,
    )


def lip_push(spec: PushSpec) -> Push:
    """The simulator's push for a parsed ``--push``."""
    from firmware_py.lipsim.config import Push
    from tools.push_spec import StepPhaseOnset

    if isinstance(spec.onset, StepPhaseOnset):
        return Push(spec.force_n, spec.direction_rad, spec.duration_s,
                    step=spec.onset.step, phase=spec.onset.phase)
    return Push(spec.force_n, spec.direction_rad, spec.duration_s,
                start_time_s=spec.onset.time_s)


def run(args: argparse.Namespace) -> int:
    from firmware_py.lipsim.walker import simulate_walk
    from tools.errors import CliError
    from tools.push_spec import format_push, parse_pushes

    specs = parse_pushes(args.push)
    for spec in specs:
        step = getattr(spec.onset, "step", None)
        if step is not None and step > args.steps:
            raise CliError(f"--push {spec.text!r}: step {step} is past the last step {args.steps}")
    config = walk_config(args)
    result = simulate_walk(config, [lip_push(s) for s in specs])
    human = sys.stderr if args.json else sys.stdout
    durations = " ".join(f"{d:.3f}" for d in result.step_durations_s)
    print(f"LIP walk: {config.timing} timing"
          + (f" ({config.solver} solver)" if config.timing == "optimized" else "")
          + f", {result.plan.step_count} steps planned, seed {config.seed}", file=human)
    print(f"steps taken: {result.steps_taken}   fell: {'yes' if result.fell else 'no'}"
          + (f" (at t = {result.fall_time_s:.3f} s)" if result.fell else ""), file=human)
    print(f"RMS CoP error: {result.rms_cop_error_m:.4f} m (CoP command vs the plan's nominal "
          "CoP, sqrt(mean(du_x^2 + du_y^2)) over the 5 ms cycles)", file=human)
    print(f"single-support durations [s]: {durations}", file=human)
    for applied in result.pushes:
        when = ("never reached" if applied.start_time_s is None
                else f"from t = {applied.start_time_s:.3f} s")
        print(f"push {format_push_text(applied.push)}: {when}", file=human)
    if args.json:
        print(json.dumps({
            "timing": str(config.timing),
            "solver": str(config.solver),
            "seed": config.seed,
            "steps_planned": result.plan.step_count,
            "steps_taken": result.steps_taken,
            "fell": result.fell,
            "fall_time_s": result.fall_time_s,
            "rms_cop_error_m": result.rms_cop_error_m,
            "rms_cop_error_definition": RMS_DEFINITION,
            "step_durations_s": list(result.step_durations_s),
            "touchdown_times_s": list(result.touchdown_times_s),
            "pushes": [format_push(s) for s in specs],
            "push_onset_times_s": [a.start_time_s for a in result.pushes],
            "push_impulses_ns": [s.impulse_ns for s in specs],
        }))
    if args.plot is not None:
        from tools.plots.lip_walk import plot_lip_walk

        try:
            plot_lip_walk(result, args.plot)
        except OSError as exc:
            raise CliError(f"--plot {args.plot}: cannot write: {exc.strerror}") from None
        print(f"wrote {args.plot}", file=human)
    return 0


def format_push_text(push: Push) -> str:
    """``F N at D deg for T s (onset)`` of a simulator push."""
    onset = (f"s{push.step}:{push.phase:g}" if push.step is not None
             else f"t={push.start_time_s:g} s")
    return (f"{push.force_n:g} N at {math.degrees(push.direction_rad):g} deg for "
            f"{push.duration_s:g} s ({push.impulse_ns:g} N s), onset {onset}")
