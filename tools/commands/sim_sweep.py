"""``strider sim sweep``: the largest survivable push per direction x phase, whole stack."""

from __future__ import annotations

import argparse
import json
import sys

from tools.commands.sim_walk import add_config_argument, add_rotors_argument, configured

NAME = ("sim", "sweep")
HELP = (
    "the push sweep through the whole stack: largest survivable push (bisection) per "
    "direction x onset phase of step 3, fixed vs optimized timing (coarse by default)"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--directions", type=int, default=4, help="push directions (default 4)")
    parser.add_argument("--phases", type=int, default=3, help="onset-phase bins (default 3)")
    parser.add_argument("--tolerance", type=float, default=25.0, metavar="N",
                        help="bisection tolerance (default 25 N)")
    parser.add_argument("--max-force", type=float, default=400.0, metavar="N",
                        help="largest force tried (default 400 N); a limit there is marked +")
    parser.add_argument("--duration", type=float, default=0.1, metavar="S",
                        help="push duration (default 0.1 s)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    add_rotors_argument(parser)
    add_config_argument(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")


def limit_text(force_n: float, max_force_n: float) -> str:
    """A cell's limit [N] as printed: ``+`` when it is the search's top (a lower bound)."""
    return f"{force_n:.0f}+" if force_n >= max_force_n else f"{force_n:.0f}"


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.progress import Progress

    from sim_bus.robot.stdio import c_stdout_to_stderr
    from tools.errors import CliError
    from tools.sim_walk.config import SimWalkConfig
    from tools.sim_walk.sweep import SimSweepConfig, at_search_top, ratio_summary, run_sweep

    if args.directions < 1 or args.phases < 1 or args.jobs < 1:
        raise CliError("--directions, --phases and --jobs: must be >= 1")
    if args.tolerance <= 0.0 or args.max_force <= 0.0 or args.duration <= 0.0:
        raise CliError("--tolerance, --max-force and --duration: must be > 0")
    config = SimSweepConfig(walk=configured(SimWalkConfig(), args),
                            directions=args.directions, phases=args.phases,
                            tolerance_n=args.tolerance, max_force_n=args.max_force,
                            duration_s=args.duration, jobs=args.jobs)
    total = args.directions * args.phases
    with c_stdout_to_stderr(), Progress(transient=True,
                                        console=Console(stderr=True)) as progress:
        task = progress.add_task("sweep cells (whole stack)", total=total)
        cells = run_sweep(config, lambda n: progress.advance(task, n))
    summary = ratio_summary(cells)
    human = sys.stderr if args.json else sys.stdout
    print(f"push sweep, whole stack: largest push survived [N] held {config.duration_s:g} s "
          f"(impulse = force x duration) from phase P of step {config.step}'s single support; "
          f"bisection to {config.tolerance_n:g} N up to {config.max_force_n:g} N; -1: falls "
          "without a push", file=human)
    print(f"{'direction':>10} {'phase':>6} {'fixed':>8} {'optimized':>10} {'walks':>6}",
          file=human)
    top = config.max_force_n
    for c in cells:
        print(f"{c.direction_deg:>9.0f}° {c.phase:>6.2f} {limit_text(c.fixed_max_force_n, top):>8} "
              f"{limit_text(c.optimized_max_force_n, top):>10} {c.walks:>6}", file=human)
    capped = sum(at_search_top(c, top) for c in cells)
    if capped:
        print(f"+: survived the largest force tried ({capped} cells; raise --max-force)",
              file=human)
    for key, value in summary.items():
        print(f"{key}: {'-' if value is None else f'{value:.2f}'}", file=human)
    if args.json:
        out: dict[str, object] = {"directions": config.directions, "phases": config.phases,
                                  "push_step": config.step, "push_duration_s": config.duration_s,
                                  "bisection_tolerance_n": config.tolerance_n,
                                  "max_force_n": config.max_force_n,
                                  "rotors": config.walk.rotors, "config_file": args.config}
        for c in cells:
            key = f"d{c.direction_deg:g}_p{c.phase:g}"
            out[f"{key}_fixed_max_force_n"] = c.fixed_max_force_n
            out[f"{key}_optimized_max_force_n"] = c.optimized_max_force_n
            out[f"{key}_fixed_max_impulse_ns"] = max(c.fixed_max_force_n, 0.0) * config.duration_s
            out[f"{key}_optimized_max_impulse_ns"] = (max(c.optimized_max_force_n, 0.0)
                                                      * config.duration_s)
        out.update(summary)
        out["cells_at_search_top"] = capped
        out["walks"] = sum(c.walks for c in cells)
        print(json.dumps(out))
    return 0
