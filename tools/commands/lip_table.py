"""``strider lip table1``: the paper's Table I in the LIP, fixed vs optimized step timing."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # for annotations only: the top level imports the standard library alone
    from firmware_py.lipsim.table import Table1

NAME = ("lip", "table1")
HELP = "Table-I-style RMS CoP error, fixed vs optimized timing, by push level (LIP)"


def configure(parser: argparse.ArgumentParser) -> None:
    from tools.commands.lip_walk import add_double_support

    parser.add_argument("--step", type=int, default=3, help="pushed step (default 3)")
    parser.add_argument("--phase", type=float, default=0.7,
                        help="push onset, phase of that step's single support (default 0.7)")
    parser.add_argument("--direction", type=float, default=0.0, metavar="DEG",
                        help="push direction [deg] from +x (default 0, forward)")
    parser.add_argument("--duration", type=float, default=0.1, help="push duration [s]")
    parser.add_argument("--tolerance", type=float, default=1.0,
                        help="bisection tolerance of the fixed-timing fall level [N]")
    parser.add_argument("--seed", type=int, default=0, help="seed of the DCM noise")
    parser.add_argument("--dcm-noise", type=float, default=0.0, metavar="M",
                        help="std of white noise on the measured DCM per axis [m] (default 0)")
    parser.add_argument("--no-push-detection", action="store_true",
                        help="optimized walker re-solves only every 100 ms")
    add_double_support(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")


def run(args: argparse.Namespace) -> int:
    from firmware_py.lipsim.table import TableConfig, make_table1
    from tools.commands.lip_walk import RMS_DEFINITION, walk_config
    from tools.errors import CliError

    if not 0.0 <= args.phase <= 1.0:
        raise CliError(f"--phase: must be in [0, 1], got {args.phase}")
    if args.duration <= 0.0 or args.tolerance <= 0.0:
        raise CliError("--duration and --tolerance: must be > 0")
    if not 1 <= args.step <= 11:
        raise CliError(f"--step: must be in 1..11, got {args.step}")
    config = TableConfig(walk=walk_config(args), step=args.step, phase=args.phase,
                         direction_deg=args.direction, duration_s=args.duration,
                         tolerance_n=args.tolerance)
    table = make_table1(config)
    human = sys.stderr if args.json else sys.stdout
    print(render(table), file=human)
    print(f"RMS CoP error: {RMS_DEFINITION}", file=human)
    if args.json:
        print(json.dumps(to_json(table)))
    return 0


def column_keys(table: Table1) -> list[str]:
    """``no_push``, ``push_50n``, ..., ``at_fixed_fall``."""
    keys = ["no_push"] + [f"push_{f:g}n" for f in table.config.levels_n]
    if len(table.forces_n) > len(keys):
        keys.append("at_fixed_fall")
    return keys


def render(table: Table1) -> str:
    """The human table."""
    c = table.config
    heads = ["no push"] + [f"{f:g} N" for f in c.levels_n]
    if len(table.forces_n) > len(heads):
        heads.append(f"{table.fixed_fall_force_n:.1f} N (fixed falls)")
    lines = [
        f"Table I (LIP model): RMS CoP error [m]; push {c.direction_deg:g} deg held "
        f"{c.duration_s:g} s from phase {c.phase:g} of step {c.step}'s single support",
        f"{'':<22}" + "".join(f"{h:>{_width(h)}}" for h in heads),
    ]
    for name, cells in table.rows:
        text = ["fell" if cell.fell else f"{cell.rms_cop_error_m:.4f}" for cell in cells]
        lines.append(f"{name:<22}" + "".join(f"{t:>{_width(h)}}"
                                             for t, h in zip(text, heads, strict=True)))
    lines.append("single support of the pushed step [s]:")
    for name, cells in table.rows:
        text = ["-" if cell.step_duration_s is None else f"{cell.step_duration_s:.3f}"
                for cell in cells]
        lines.append(f"{name:<22}" + "".join(f"{t:>{_width(h)}}"
                                             for t, h in zip(text, heads, strict=True)))
    lines.append(f"fixed timing survives {table.fixed_max_survived_n:.1f} N and falls at "
                 f"{table.fixed_fall_force_n:.1f} N (bisection, {c.tolerance_n:g} N)")
    for name, force in table.optimized_max_survived_n.items():
        ratio = force / table.fixed_max_survived_n if table.fixed_max_survived_n > 0 else math.nan
        lines.append(f"{name} survives up to {force:.1f} N ({ratio:.2f} x fixed)")
    return "\n".join(lines)


def to_json(table: Table1) -> dict[str, object]:
    """Flat JSON: ``<row>_<column>_rms_cop_error_m`` (null if fell) and ``..._fell``."""
    c = table.config
    out: dict[str, object] = {
        "push_step": c.step, "push_phase": c.phase, "push_direction_deg": c.direction_deg,
        "push_duration_s": c.duration_s, "bisection_tolerance_n": c.tolerance_n,
        "fixed_max_survived_force_n": table.fixed_max_survived_n,
        "fixed_fall_force_n": table.fixed_fall_force_n,
    }
    keys = column_keys(table)
    for key, force in zip(keys, table.forces_n, strict=True):
        out[f"{key}_force_n"] = force
    for name, cells in table.rows:
        row = name.replace("optimized (", "optimized_").rstrip(")")
        for key, cell in zip(keys, cells, strict=True):
            out[f"{row}_{key}_rms_cop_error_m"] = cell.rms_cop_error_m
            out[f"{row}_{key}_fell"] = cell.fell
    for name, force in table.optimized_max_survived_n.items():
        row = name.replace("optimized (", "optimized_").rstrip(")")
        out[f"{row}_max_survived_force_n"] = force
    return out


def _width(head: str) -> int:
    return max(len(head) + 3, 11)
