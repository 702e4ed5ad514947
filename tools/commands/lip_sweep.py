"""``strider lip sweep``: the largest survivable push per direction x phase, three methods."""

from __future__ import annotations

import argparse
import json
import os
import sys

NAME = ("lip", "sweep")
HELP = "push sweep (direction x onset phase): max survivable impulse, fixed/optimized/oracle"

SAGITTAL_GOAL = 1.5  # optimized / fixed in the sagittal cells
ORACLE_GOAL = 0.8  # optimized / oracle on average


def configure(parser: argparse.ArgumentParser) -> None:
    from tools.commands.lip_walk import add_double_support

    parser.add_argument("--directions", type=int, default=8,
                        help="push directions, every 360/N deg from +x (default 8)")
    parser.add_argument("--phases", type=int, default=10,
                        help="onset-phase bins over the single support (default 10)")
    parser.add_argument("--step", type=int, default=3, help="pushed step (default 3)")
    parser.add_argument("--duration", type=float, default=0.1, help="push duration [s]")
    parser.add_argument("--tolerance", type=float, default=3.0, help="bisection tolerance [N]")
    parser.add_argument("--solver", choices=("analytic", "exact"), default="analytic",
                        help="eq. 7 solver of the optimized walker (default: analytic)")
    parser.add_argument("--no-push-detection", action="store_true",
                        help="optimized walker re-solves only every 100 ms")
    parser.add_argument("--seed", type=int, default=0, help="seed of the DCM noise")
    parser.add_argument("--dcm-noise", type=float, default=0.0, metavar="M",
                        help="std of white noise on the measured DCM per axis [m] (default 0)")
    parser.add_argument("--processes", type=int, default=min(2, os.cpu_count() or 1),
                        help="worker processes (default: 2, or fewer cores)")
    add_double_support(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument("--plot", metavar="PNG", default=None, help="write the heat maps")


def run(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from firmware_py.lipsim.sweep import SweepConfig, ratio_grid, run_sweep, summarize
    from tools.commands.lip_walk import walk_config
    from tools.errors import CliError

    if args.directions < 1 or args.phases < 1 or args.processes < 1:
        raise CliError("--directions, --phases and --processes: must be >= 1")
    if args.duration <= 0.0 or args.tolerance <= 0.0:
        raise CliError("--duration and --tolerance: must be > 0")
    if not 1 <= args.step <= 11:
        raise CliError(f"--step: must be in 1..11, got {args.step}")
    config = SweepConfig(walk=walk_config(args), directions=args.directions,
                         phases=args.phases, step=args.step, duration_s=args.duration,
                         tolerance_n=args.tolerance, processes=args.processes)
    result = run_sweep(config)
    summary = summarize(result)
    human = sys.stderr if args.json else sys.stdout
    grids = {m: result.impulse_grid_ns(m) for m in ("fixed", "optimized", "oracle")}
    head = "dir [deg] \\ phase " + "".join(f"{p:>7.2f}" for p in result.phases)
    for title, grid, fmt in (
        ("fixed timing: max survivable impulse [N s]", grids["fixed"], "{:>7.1f}"),
        ("optimized timing: max survivable impulse [N s]", grids["optimized"], "{:>7.1f}"),
        ("oracle (physical limit of the model) [N s]", grids["oracle"], "{:>7.1f}"),
        ("optimized / fixed", ratio_grid(grids["optimized"], grids["fixed"]), "{:>7.2f}"),
        ("optimized / oracle", ratio_grid(grids["optimized"], grids["oracle"]), "{:>7.2f}"),
    ):
        print(title, file=human)
        print(head, file=human)
        for direction, row in zip(result.directions_deg, grid, strict=True):
            print(f"{direction:>17g} " + "".join(fmt.format(v) for v in row), file=human)
    sites = {m: result.fall_site_grid(m) for m in ("fixed", "optimized")}
    for method in ("fixed", "optimized"):
        print(f"{method} timing: where its fall is detected just above its limit (S0 the pushed "
              "single support, D0 the double support after it, S1 the next one, ...)",
              file=human)
        print(head, file=human)
        for direction, row in zip(result.directions_deg, sites[method], strict=True):
            print(f"{direction:>17g} " + "".join(f"{v or '-':>7}" for v in row), file=human)
    sag, orc = summary.optimized_over_fixed_sagittal_mean, summary.optimized_over_oracle_mean
    print(f"optimized / fixed, sagittal cells: mean {sag:.2f} (min "
          f"{summary.optimized_over_fixed_sagittal_min:.2f}); goal >= {SAGITTAL_GOAL}: "
          f"{'met' if sag >= SAGITTAL_GOAL else 'NOT met'}", file=human)
    print(f"optimized / oracle, all cells: mean {orc:.2f}; goal >= {ORACLE_GOAL}: "
          f"{'met' if orc >= ORACLE_GOAL else 'NOT met'} (fixed / oracle "
          f"{summary.fixed_over_oracle_mean:.2f})", file=human)
    if args.json:
        out: dict[str, object] = {
            "directions_deg": result.directions_deg, "phases": result.phases,
            "push_step": config.step, "push_duration_s": config.duration_s,
            "bisection_tolerance_n": config.tolerance_n, "solver": str(config.walk.solver),
            "fixed_max_impulse_ns": grids["fixed"].tolist(),
            "optimized_max_impulse_ns": grids["optimized"].tolist(),
            "oracle_max_impulse_ns": grids["oracle"].tolist(),
            "fixed_fall_site": sites["fixed"], "optimized_fall_site": sites["optimized"],
            "optimized_over_fixed_sagittal_goal": SAGITTAL_GOAL,
            "optimized_over_oracle_goal": ORACLE_GOAL,
            "optimized_over_fixed_sagittal_goal_met": bool(sag >= SAGITTAL_GOAL),
            "optimized_over_oracle_goal_met": bool(orc >= ORACLE_GOAL),
        }
        out.update(asdict(summary))
        print(json.dumps(out))
    if args.plot is not None:
        from tools.plots.lip_sweep import plot_lip_sweep

        try:
            plot_lip_sweep(result, args.plot)
        except OSError as exc:
            raise CliError(f"--plot {args.plot}: cannot write: {exc.strerror}") from None
        print(f"wrote {args.plot}", file=human)
    return 0
