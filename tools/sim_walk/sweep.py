"""The push sweep through the whole stack: the largest survivable push per direction x phase.

The LIP sweep's method (:mod:`firmware_py.lipsim.sweep`) on the whole robot: for every cell
(push direction, onset phase in the single support of ``step``, bin centres
``(j + 0.5) / phases``) the largest force held ``duration_s`` that the walk survives (every
step taken, no fall) is found by bisection between 0 and ``max_force_n`` to within
``tolerance_n``, for fixed and for optimized timing. The unpushed walk of each timing is run
once, first: if it falls, every cell of that timing reports -1 (no survivable push). Cells
run in ``jobs`` worker processes; the result does not depend on how many.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

from firmware_py.lipsim.config import Push, Timing
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.run import run_sim_walk

#: The cell's limit when even the unpushed walk falls [N].
FALLS_UNPUSHED_N = -1.0


@dataclass(frozen=True)
class SimSweepConfig:
    """The grid and the search (forces [N], durations [s])."""

    walk: SimWalkConfig = field(default_factory=SimWalkConfig)
    directions: int = 4
    phases: int = 3
    step: int = 3
    duration_s: float = 0.1
    tolerance_n: float = 25.0
    #: Fixed timing survives 200-225 N forward late in the step: a lower top would cap its
    #: limit and the ratio with it.
    max_force_n: float = 400.0
    jobs: int = 2

    @property
    def directions_deg(self) -> list[float]:
        return [360.0 * i / self.directions for i in range(self.directions)]

    @property
    def phase_centres(self) -> list[float]:
        return [(j + 0.5) / self.phases for j in range(self.phases)]


@dataclass(frozen=True)
class SimSweepCell:
    """One cell: the largest force survived [N] by each timing, and the walks it took."""

    direction_deg: float
    phase: float
    fixed_max_force_n: float
    optimized_max_force_n: float
    walks: int


def survives(config: SimSweepConfig, timing: Timing, force_n: float, direction_deg: float,
             phase: float) -> bool:
    """Whether the walk of ``timing`` survives the push (every step, no fall)."""
    pushes = () if force_n <= 0.0 else (
        Push(force_n, math.radians(direction_deg), config.duration_s, step=config.step,
             phase=phase),)
    walk = dataclasses.replace(config.walk.with_timing(timing), pushes=pushes, telemetry=False)
    return run_sim_walk(walk).result.survived


def max_force(config: SimSweepConfig, timing: Timing, direction_deg: float, phase: float,
              unpushed_survives: bool) -> tuple[float, int]:
    """The largest force survived [N] (bisection), and the walks it took."""
    if not unpushed_survives:
        return FALLS_UNPUSHED_N, 0
    low, high = 0.0, config.max_force_n
    walks = 1
    if survives(config, timing, high, direction_deg, phase):
        return high, walks
    while high - low > config.tolerance_n:
        mid = 0.5 * (low + high)
        walks += 1
        low, high = (mid, high) if survives(config, timing, mid, direction_deg, phase) \
            else (low, mid)
    return low, walks


def sweep_cell(args: tuple[SimSweepConfig, float, float, dict[Timing, bool]]) -> SimSweepCell:
    """Both timings' limits of one cell (a worker's task)."""
    config, direction, phase, unpushed = args
    fixed, n_fixed = max_force(config, Timing.FIXED, direction, phase, unpushed[Timing.FIXED])
    optimized, n_optimized = max_force(config, Timing.OPTIMIZED, direction, phase,
                                       unpushed[Timing.OPTIMIZED])
    return SimSweepCell(direction, phase, fixed, optimized, n_fixed + n_optimized)


def run_sweep(config: SimSweepConfig, progress: Callable[[int], None] | None = None
              ) -> tuple[SimSweepCell, ...]:
    """Every cell, direction-major."""
    unpushed = {t: survives(config, t, 0.0, 0.0, 0.0) for t in (Timing.FIXED, Timing.OPTIMIZED)}
    tasks = [(config, d, p, unpushed) for d in config.directions_deg
             for p in config.phase_centres]
    cells = []
    if config.jobs > 1:
        with ProcessPoolExecutor(config.jobs) as pool:
            for cell in pool.map(sweep_cell, tasks):
                cells.append(cell)
                if progress is not None:
                    progress(1)
    else:
        for task in tasks:
            cells.append(sweep_cell(task))
            if progress is not None:
                progress(1)
    return tuple(cells)


def at_search_top(cell: SimSweepCell, max_force_n: float) -> bool:
    """Whether either limit of ``cell`` is the search's top: survived the largest force tried,
    so it is a lower bound (and the cell's ratio with it)."""
    return max(cell.fixed_max_force_n, cell.optimized_max_force_n) >= max_force_n


def ratio_summary(cells: tuple[SimSweepCell, ...]) -> dict[str, float | None]:
    """Mean optimized / fixed limit over the cells where fixed survives a push (and over the
    sagittal ones, +x and -x)."""
    def mean(selected: list[SimSweepCell]) -> float | None:
        ratios = [c.optimized_max_force_n / c.fixed_max_force_n for c in selected
                  if c.fixed_max_force_n > 0.0 and c.optimized_max_force_n >= 0.0]
        return sum(ratios) / len(ratios) if ratios else None

    sagittal = [c for c in cells if c.direction_deg % 180.0 == 0.0]
    return {"optimized_over_fixed_mean": mean(list(cells)),
            "optimized_over_fixed_sagittal_mean": mean(sagittal)}
