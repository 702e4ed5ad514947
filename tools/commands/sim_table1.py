"""``strider sim table1``: the paper's Table I through the whole stack, fixed vs optimized."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import TYPE_CHECKING

from tools.commands.sim_walk import add_config_argument, add_rotors_argument, configured

if TYPE_CHECKING:  # for annotations only: the top level imports the standard library alone
    from tools.sim_walk.table1 import SimTable1

NAME = ("sim", "table1")
HELP = (
    "the paper's Table I through the whole stack: RMS CoP error with no push, 50 N and 100 N "
    "held 0.1 s, fixed vs optimized timing, and the push at which fixed timing falls"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seeds", type=int, default=1, help="seeds per cell (default 1)")
    parser.add_argument("--phases", type=float, nargs="+", default=[0.3, 0.6], metavar="P",
                        help="push onsets, phases of step 3's single support (default 0.3 0.6)")
    parser.add_argument("--levels", type=float, nargs="+", default=[50.0, 100.0], metavar="N",
                        help="push levels [N] (default 50 100)")
    parser.add_argument("--tolerance", type=float, default=10.0, metavar="N",
                        help="bisection tolerance of the fixed-timing fall level (default 10 N)")
    parser.add_argument("--max-force", type=float, default=200.0, metavar="N",
                        help="upper end of that bisection (default 200 N)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    add_rotors_argument(parser)
    add_config_argument(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")


def run(args: argparse.Namespace) -> int:
    from rich.progress import Progress

    from sim_bus.robot.stdio import c_stdout_to_stderr
    from tools.errors import CliError
    from tools.sim_walk.config import SimWalkConfig
    from tools.sim_walk.table1 import SimTableConfig, make_table1, walks_needed

    if args.seeds < 1 or args.jobs < 1:
        raise CliError("--seeds and --jobs: must be >= 1")
    if not all(0.0 <= p <= 1.0 for p in args.phases):
        raise CliError(f"--phases: each must be in [0, 1], got {args.phases}")
    if args.tolerance <= 0.0 or args.max_force <= 0.0 or any(f <= 0 for f in args.levels):
        raise CliError("--tolerance, --max-force and --levels: must be > 0")
    config = SimTableConfig(walk=configured(SimWalkConfig(), args),
                            levels_n=tuple(args.levels), phases=tuple(args.phases),
                            seeds=args.seeds, tolerance_n=args.tolerance,
                            max_force_n=args.max_force, jobs=args.jobs)
    bisection = math.ceil(math.log2(config.max_force_n / config.tolerance_n)) + 2
    total = walks_needed(config) + bisection * len(config.phases) * config.seeds
    with c_stdout_to_stderr(), Progress(transient=True, console=_stderr_console()) as progress:
        task = progress.add_task("walks (whole stack)", total=total)
        table = make_table1(config, lambda n: progress.advance(task, n))
    human = sys.stderr if args.json else sys.stdout
    print(render(table), file=human)
    if args.json:
        print(json.dumps({**to_json(table), "config_file": args.config}))
    return 0


def _stderr_console():
    from rich.console import Console

    return Console(stderr=True)


def _heads(table: SimTable1) -> list[str]:
    return ["no push"] + [f"{f:g} N" for f in table.config.levels_n]


def _text(cell, kind: str = "measured") -> str:
    from tools.sim_walk.table1 import cell_rms

    rms = cell_rms(cell, kind)
    if rms is None:
        return f"fell {cell.fell}/{cell.walks}"
    return f"{rms:.4f}" + (f" ({cell.fell}/{cell.walks} fell)" if cell.fell else "")


def _ratio_line(table: SimTable1, kind: str, width: int) -> str:
    ratios = [table.ratio(k, kind) for k in range(len(table.forces_n))]
    return f"{'opt/fixed':<11}" + "".join(
        f"{('-' if math.isnan(r) else f'{r:.2f}'):>{width}}" for r in ratios)


def render(table: SimTable1) -> str:
    """The human table, the ratios next to the paper's, the fall level."""
    from tools.sim_walk.referee import RMS_COP_COMMAND_DEFINITION, RMS_COP_DEFINITION
    from tools.sim_walk.table1 import PAPER_RATIO, PAPER_RMS_M

    c = table.config
    heads = _heads(table)
    width = 24
    lines = [
        f"Table I, whole stack (buses, CAN sensors, runtime, estimator): RMS CoP error [m]; "
        f"push {c.direction_deg:g} deg held {c.duration_s:g} s at phases "
        f"{', '.join(f'{p:g}' for p in c.phases)} of step {c.step}'s single support, "
        f"{c.seeds} seed(s) per cell; mean over the walks that survived",
        f"{'':<11}" + "".join(f"{h:>{width}}" for h in heads),
    ]
    for name, cells in table.rows.items():
        lines.append(f"{name:<11}" + "".join(f"{_text(x):>{width}}" for x in cells))
    paper = [PAPER_RMS_M[n] for n in ("fixed", "optimized")]
    lines.append(f"{'paper f/o':<11}" + "".join(
        f"{f'{a:.4f} / {b:.4f}':>{width}}" for a, b in zip(paper[0], paper[1], strict=False)))
    paper_ratios = (f"{'paper o/f':<11}{PAPER_RATIO['no_push']:>{width}.2f}"
                    f"{PAPER_RATIO['push_50n']:>{width}.2f}{'(fixed: NaN)':>{width}}")
    lines += [_ratio_line(table, "measured", width), paper_ratios,
              "the CoP command's modification u_t - u_0, the same walks [m] (the LIP's CoP, "
              "which the paper's optimization minimizes; the measured CoP also carries the "
              "legs' angular momentum and the inner loops' tracking):"]
    for name, cells in table.rows.items():
        lines.append(f"{name:<11}" + "".join(f"{_text(x, 'command'):>{width}}" for x in cells))
    lines += [_ratio_line(table, "command", width), paper_ratios]
    lines.append("single support of the pushed step [s] (mean of survivors):")
    for name, cells in table.rows.items():
        lines.append(f"{name:<11}" + "".join(
            f"{('-' if x.pushed_step_s is None else f'{x.pushed_step_s:.3f}'):>{width}}"
            for x in cells))
    if math.isinf(table.fixed_max_survived_n):
        lines.append("fixed timing falls even without a push (no fall level to bisect)")
    elif math.isinf(table.fixed_fall_force_n):
        lines.append(f"fixed timing survives every push up to {c.max_force_n:g} N")
    else:
        lines.append(f"fixed timing survives {table.fixed_max_survived_n:.0f} N and falls at "
                     f"{table.fixed_fall_force_n:.0f} N (bisection, {c.tolerance_n:g} N)")
        lines.append(_at_fixed_fall(table))
    lines.append(f"RMS CoP error: {RMS_COP_DEFINITION}")
    lines.append(f"CoP command's: {RMS_COP_COMMAND_DEFINITION}")
    return "\n".join(lines)


def _at_fixed_fall(table: SimTable1) -> str:
    """The line on both timings at fixed timing's fall level."""
    cells = table.at_fixed_fall
    verdict = "survives it" if table.optimized_survives_fixed_fall else "does NOT survive it"
    force = table.fixed_fall_force_n
    fell = "; ".join(f"{timing} fell on " + ", ".join(f"seed {s} phase {p:g}" for s, p in walks)
                     for timing in ("fixed", "optimized")
                     if (walks := table.falls_at(timing, force)))
    return (f"at {force:.0f} N: fixed {_text(cells['fixed'])}, optimized "
            f"{_text(cells['optimized'])}: optimized timing {verdict}"
            + (f" ({fell})" if fell else ""))


def to_json(table: SimTable1) -> dict[str, object]:
    """Flat JSON: ``<row>_<column>_rms_cop_error_m`` and ``..._rms_cop_command_error_m`` (null
    if all fell), ``..._fell``; ``optimized_over_fixed_<column>`` and ``..._command``."""
    from tools.sim_walk.table1 import PAPER_RATIO

    c = table.config
    keys = ["no_push"] + [f"push_{f:g}n" for f in c.levels_n]
    out: dict[str, object] = {
        "push_step": c.step, "push_phases": ",".join(f"{p:g}" for p in c.phases),
        "seeds": c.seeds, "push_direction_deg": c.direction_deg,
        "push_duration_s": c.duration_s, "bisection_tolerance_n": c.tolerance_n,
        "fixed_max_survived_force_n": _finite(table.fixed_max_survived_n),
        "fixed_fall_force_n": _finite(table.fixed_fall_force_n),
        "walks": len(table.walks), "rotors": c.walk.rotors,
    }
    for name, cells in table.rows.items():
        for key, x in zip(keys, cells, strict=True):
            out[f"{name}_{key}_rms_cop_error_m"] = x.rms_cop_error_m
            out[f"{name}_{key}_rms_cop_command_error_m"] = x.rms_cop_command_error_m
            out[f"{name}_{key}_fell"] = x.fell
            out[f"{name}_{key}_walks"] = x.walks
            out[f"{name}_{key}_pushed_step_s"] = x.pushed_step_s
    for k, key in enumerate(keys):
        for kind, suffix in (("measured", ""), ("command", "_command")):
            ratio = table.ratio(k, kind)
            out[f"optimized_over_fixed_{key}{suffix}"] = None if math.isnan(ratio) else ratio
    for name, x in table.at_fixed_fall.items():
        out[f"{name}_at_fixed_fall_rms_cop_error_m"] = x.rms_cop_error_m
        out[f"{name}_at_fixed_fall_fell"] = x.fell
        out[f"{name}_at_fixed_fall_walks"] = x.walks
        out[f"{name}_at_fixed_fall_fell_seed_phase"] = [
            [seed, phase] for seed, phase in table.falls_at(name, table.fixed_fall_force_n)]
    out["optimized_survives_fixed_fall_force"] = table.optimized_survives_fixed_fall
    out["paper_optimized_over_fixed_no_push"] = PAPER_RATIO["no_push"]
    out["paper_optimized_over_fixed_push_50n"] = PAPER_RATIO["push_50n"]
    return out


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None
