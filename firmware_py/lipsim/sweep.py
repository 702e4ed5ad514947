"""The push sweep: direction x onset phase, the largest survivable push per cell and method.

For every cell (push direction, onset phase in the single support of ``step``), the largest
force held ``duration_s`` that the walker survives is found by bisection, for fixed and for
optimized timing, and compared with the oracle (:mod:`~firmware_py.lipsim.oracle`), the
physical limit of the model. Bisection assumes survival is monotone in the force (a walker
that survives F survives every smaller force); the result is the largest force seen to
survive, within ``tolerance_n``. Phases are bin centres, ``(j + 0.5) / phases``.

Each cell also records where each walker's fall is detected at the smallest force seen to fail
(:func:`fall_site`): in the pushed single support itself, or a phase or more later. The fall
criterion is sound, not complete (:mod:`~firmware_py.lipsim.fall`), so the walk may have been
doomed a little earlier than that; still, it tells a walker that loses the step being pushed
from one that gets through it and cannot recover in a later one.
"""

from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, replace

import numpy as np

from firmware_py.lip.footsteps import make_footstep_plan
from firmware_py.lip.reference import PhaseKind, make_dcm_reference
from firmware_py.lipsim.config import Push, Timing, WalkConfig
from firmware_py.lipsim.oracle import oracle_max_force, oracle_model
from firmware_py.lipsim.walker import WalkResult, simulate_walk

_SITE_KIND = {PhaseKind.SINGLE: "S", PhaseKind.DOUBLE: "D", PhaseKind.REST: "R",
              PhaseKind.TRANSFER: "T"}


@dataclass(frozen=True, slots=True)
class SweepConfig:
    """The sweep grid and search.

    Attributes:
        walk: the walk (timing is set per method; solver, seed, noise are taken from it).
        directions: number of push directions, every ``360 / directions`` deg from +x.
        phases: number of onset-phase bins over the single support of ``step``.
        step: the pushed step (1-based).
        duration_s: how long each push is held [s].
        tolerance_n: bisection tolerance [N].
        max_force_n: the largest force tried [N] (a cell surviving it reports it).
        oracle_grid: grid sizes of the oracle's timing search.
        processes: worker processes (1 = in this process).
    """

    walk: WalkConfig = field(default_factory=WalkConfig)
    directions: int = 8
    phases: int = 10
    step: int = 3
    duration_s: float = 0.1
    tolerance_n: float = 3.0
    max_force_n: float = 2000.0
    oracle_grid: tuple[int, ...] = (27, 14, 14)
    processes: int = 1


@dataclass(frozen=True, slots=True)
class SweepCell:
    """One cell: forces [N] (multiply by the duration for the impulse [N s]), and where each
    walker's fall is detected just above its limit (:func:`fall_site`; "" if it never fell)."""

    direction_deg: float
    phase: float
    fixed_max_force_n: float
    optimized_max_force_n: float
    oracle_max_force_n: float
    fixed_fall_site: str = ""
    optimized_fall_site: str = ""


@dataclass(frozen=True)
class SweepResult:
    """All cells, direction-major."""

    config: SweepConfig
    cells: tuple[SweepCell, ...]

    @property
    def directions_deg(self) -> list[float]:
        """The direction axis [deg]."""
        return [360.0 * i / self.config.directions for i in range(self.config.directions)]

    @property
    def phases(self) -> list[float]:
        """The onset-phase axis (bin centres)."""
        return [(j + 0.5) / self.config.phases for j in range(self.config.phases)]

    def impulse_grid_ns(self, method: str) -> np.ndarray:
        """``(directions, phases)`` max survivable impulse [N s] of fixed|optimized|oracle."""
        values = [getattr(c, f"{method}_max_force_n") for c in self.cells]
        grid = np.array(values).reshape(self.config.directions, self.config.phases)
        return grid * self.config.duration_s

    def fall_site_grid(self, method: str) -> list[list[str]]:
        """``(directions, phases)`` fall sites of fixed|optimized (:func:`fall_site`)."""
        sites = [getattr(c, f"{method}_fall_site") for c in self.cells]
        count = self.config.phases
        return [sites[i: i + count] for i in range(0, len(sites), count)]

    def sagittal_rows(self) -> list[int]:
        """Rows of the +x and -x directions."""
        return [i for i, d in enumerate(self.directions_deg) if d % 180.0 == 0.0]


def survival_bracket(walk: WalkConfig, direction_rad: float, step: int, phase: float,
                     duration_s: float, high_n: float, tolerance_n: float
                     ) -> tuple[float, float]:
    """``(survived_n, fell_n)``: forces [N] seen to survive and to fall, ``tolerance_n`` apart.

    ``fell_n`` is ``inf`` if even ``high_n`` survives; ``survived_n`` is ``-inf`` if even no
    push falls.
    """

    def survives(force: float) -> bool:
        push = Push(force, direction_rad, duration_s, step=step, phase=phase)
        return simulate_walk(walk, [push]).survived

    if survives(high_n):
        return high_n, math.inf
    if not survives(0.0):
        return -math.inf, 0.0
    low, high = 0.0, high_n
    while high - low > tolerance_n:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if survives(mid) else (low, mid)
    return low, high


def fall_site(result: WalkResult, step: int) -> str:
    """The phase in which a walk's fall was detected, relative to the pushed ``step`` (1-based).

    ``S0`` is the pushed single support, ``D0`` the double support after it, ``S1`` the next
    single support and so on (``R`` at rest); "" if the walk survived, "?" if it stopped
    short of the plan without a detected fall.
    """
    if result.survived:
        return ""
    if not result.fell:
        return "?"
    phase = result.reference.phases[int(result.phase_index[-1])]
    return f"{_SITE_KIND[phase.kind]}{phase.step - step}"


def max_survivable_force(walk: WalkConfig, direction_rad: float, step: int, phase: float,
                         duration_s: float, high_n: float, tolerance_n: float) -> float:
    """The largest force [N] in ``[0, high_n]`` the walk is seen to survive (0 if none)."""
    low, _ = survival_bracket(walk, direction_rad, step, phase, duration_s, high_n, tolerance_n)
    return max(low, 0.0)


def sweep_cell(config: SweepConfig, direction_deg: float, phase: float) -> SweepCell:
    """Fixed, optimized and oracle limits of one cell."""
    walk, gait = config.walk, config.walk.gait
    reference = make_dcm_reference(make_footstep_plan(gait), gait, walk.lip.omega)
    model = oracle_model(reference, walk.lip, config.step, phase * gait.single_support_s)
    direction = math.radians(direction_deg)
    oracle = oracle_max_force(model, gait, config.duration_s, direction, config.oracle_grid)
    # The walkers cannot beat the physical limit; the oracle is a lower bound of it, so
    # bracket a little above it (a walker still surviving there reports the bracket).
    high = min(config.max_force_n, 1.25 * oracle.max_force_n + 4.0 * config.tolerance_n)
    limits: dict[Timing, float] = {}
    sites: dict[Timing, str] = {}
    for timing in (Timing.FIXED, Timing.OPTIMIZED):
        timed = replace(walk, timing=timing)
        survived, fell = survival_bracket(timed, direction, config.step, phase,
                                          config.duration_s, high, config.tolerance_n)
        limits[timing] = max(survived, 0.0)
        sites[timing] = "" if math.isinf(fell) else fall_site(simulate_walk(timed, [Push(
            fell, direction, config.duration_s, step=config.step, phase=phase)]), config.step)
    return SweepCell(direction_deg, phase, limits[Timing.FIXED], limits[Timing.OPTIMIZED],
                     oracle.max_force_n, sites[Timing.FIXED], sites[Timing.OPTIMIZED])


def _cell_task(args: tuple[SweepConfig, float, float]) -> SweepCell:
    return sweep_cell(*args)


def run_sweep(config: SweepConfig) -> SweepResult:
    """Every cell of the grid (in ``config.processes`` processes); deterministic."""
    probe = SweepResult(config, ())
    tasks = [(config, d, p) for d in probe.directions_deg for p in probe.phases]
    if config.processes <= 1:
        cells = [_cell_task(t) for t in tasks]
    else:
        with ProcessPoolExecutor(max_workers=config.processes) as pool:
            cells = list(pool.map(_cell_task, tasks))
    return SweepResult(config, tuple(cells))


@dataclass(frozen=True, slots=True)
class SweepSummary:
    """Ratios of the sweep (cells where the denominator is 0 are left out)."""

    optimized_over_fixed_sagittal_mean: float
    optimized_over_fixed_sagittal_min: float
    optimized_over_fixed_mean: float
    optimized_over_oracle_mean: float
    fixed_over_oracle_mean: float
    optimized_over_oracle_sagittal_mean: float


def summarize(result: SweepResult) -> SweepSummary:
    """The ratios the benchmark reports (means over cells of per-cell ratios)."""
    fixed, opt, oracle = (result.impulse_grid_ns(m) for m in ("fixed", "optimized", "oracle"))
    rows = result.sagittal_rows()
    return SweepSummary(
        optimized_over_fixed_sagittal_mean=_mean_ratio(opt[rows], fixed[rows]),
        optimized_over_fixed_sagittal_min=_min_ratio(opt[rows], fixed[rows]),
        optimized_over_fixed_mean=_mean_ratio(opt, fixed),
        optimized_over_oracle_mean=_mean_ratio(opt, oracle),
        fixed_over_oracle_mean=_mean_ratio(fixed, oracle),
        optimized_over_oracle_sagittal_mean=_mean_ratio(opt[rows], oracle[rows]),
    )


def ratio_grid(numerator: np.ndarray, denominator: np.ndarray) -> np.ndarray:
    """Per-cell ratio, NaN where the denominator is 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(denominator > 0.0, numerator / np.where(denominator > 0, denominator, 1),
                        np.nan)


def _mean_ratio(numerator: np.ndarray, denominator: np.ndarray) -> float:
    ratios = ratio_grid(numerator, denominator)
    return float(np.nanmean(ratios)) if np.isfinite(ratios).any() else math.nan


def _min_ratio(numerator: np.ndarray, denominator: np.ndarray) -> float:
    ratios = ratio_grid(numerator, denominator)
    return float(np.nanmin(ratios)) if np.isfinite(ratios).any() else math.nan
