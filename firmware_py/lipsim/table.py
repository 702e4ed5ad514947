"""A Table-I-style comparison in the LIP: RMS CoP error, fixed vs optimized, by push level.

Columns: no push, the given levels (default 50 N and 100 N), and the level at which fixed
timing starts to fall, found by bisection (the smallest force seen to make it fall, within
``tolerance_n`` of the largest it survives). All pushes are held ``duration_s`` and start at
``phase`` of the single support of ``step``, in ``direction_deg``. A fallen walk has no RMS
CoP error (the table shows "fell"), following the paper's NaN.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from firmware_py.lipsim.config import Push, SolverName, Timing, WalkConfig
from firmware_py.lipsim.sweep import survival_bracket
from firmware_py.lipsim.walker import simulate_walk


@dataclass(frozen=True, slots=True)
class TableConfig:
    """What the table compares.

    Attributes:
        walk: the walk (timing and solver set per row).
        step / phase / direction_deg / duration_s: the push (phase of nominal single support).
        levels_n: the fixed push levels [N] after "no push".
        tolerance_n: bisection tolerance of the fixed-timing fall level [N].
        max_force_n: upper end of the bisection [N].
        solvers: the optimized rows, one per solver.
    """

    walk: WalkConfig = field(default_factory=WalkConfig)
    step: int = 3
    phase: float = 0.7
    direction_deg: float = 0.0
    duration_s: float = 0.1
    levels_n: tuple[float, ...] = (50.0, 100.0)
    tolerance_n: float = 1.0
    max_force_n: float = 2000.0
    solvers: tuple[SolverName, ...] = (SolverName.ANALYTIC, SolverName.EXACT)


@dataclass(frozen=True, slots=True)
class TableCell:
    """One walk of the table."""

    force_n: float
    fell: bool
    steps_taken: int
    rms_cop_error_m: float | None
    step_duration_s: float | None  # single support of the pushed step, if it was completed


@dataclass(frozen=True)
class Table1:
    """Rows ``(name, cells)``; columns ``forces_n``; plus the limits found by bisection."""

    config: TableConfig
    forces_n: tuple[float, ...]
    rows: tuple[tuple[str, tuple[TableCell, ...]], ...]
    fixed_max_survived_n: float
    fixed_fall_force_n: float
    optimized_max_survived_n: dict[str, float]


def table_cell(walk: WalkConfig, config: TableConfig, force_n: float) -> TableCell:
    """Walk once with the table's push of ``force_n`` [N] (no push for 0)."""
    pushes: Sequence[Push] = ()
    if force_n > 0.0:
        pushes = (Push(force_n, math.radians(config.direction_deg), config.duration_s,
                       step=config.step, phase=config.phase),)
    result = simulate_walk(walk, pushes)
    durations = result.step_durations_s
    pushed = durations[config.step - 1] if len(durations) >= config.step else None
    rms = None if not result.survived else result.rms_cop_error_m
    return TableCell(force_n, not result.survived, result.steps_taken, rms, pushed)


def make_table1(config: TableConfig) -> Table1:
    """Run every walk of the table (see the module docstring)."""
    direction = math.radians(config.direction_deg)

    def bracket(walk: WalkConfig) -> tuple[float, float]:
        return survival_bracket(walk, direction, config.step, config.phase, config.duration_s,
                                config.max_force_n, config.tolerance_n)

    fixed_walk = replace(config.walk, timing=Timing.FIXED)
    survived, fall = bracket(fixed_walk)
    forces = (0.0, *config.levels_n) + ((fall,) if math.isfinite(fall) else ())
    walks = [("fixed", fixed_walk)] + [
        (f"optimized ({s})", replace(config.walk, timing=Timing.OPTIMIZED, solver=s))
        for s in config.solvers
    ]
    rows = tuple((name, tuple(table_cell(w, config, f) for f in forces)) for name, w in walks)
    optimized = {name: bracket(w)[0] for name, w in walks[1:]}
    return Table1(config, forces, rows, survived, fall, optimized)
