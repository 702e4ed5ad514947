"""The paper's Table I through the whole stack: RMS CoP error, fixed vs optimized timing.

Columns: no push, the push levels (default 50 N and 100 N, held 0.1 s, forward), each pushed at
several phases of step 3's single support and with several seeds; a cell is the mean RMS CoP
error over the walks that survived, with the count of those that fell (the paper's NaN is a
cell where every walk fell). Each cell has it twice: the CoP the robot measured
(:data:`~tools.sim_walk.referee.RMS_COP_DEFINITION`), and the controller's CoP command
(:data:`~tools.sim_walk.referee.RMS_COP_COMMAND_DEFINITION`), the modification ``u_t - u_0``
the paper's optimization minimizes. The LIP's CoP is, on the multi-body robot, the centroidal
moment pivot: the measured CoP differs from it by the angular momentum rate about the CoM
(mostly the swing leg's, which the inverse dynamics asks the ankles for) and by the inner
loops' tracking (DEVELOPING.md, "Where the measured CoP error comes from").

Then the push level at which fixed timing starts to fall, by bisection: fixed timing
*survives* a force when every (phase, seed) walk of the table survives it; and both timings at
that level (the fixed walks are the bisection's own at it, the optimized ones are run there):
the paper's claim is that optimized timing survives what makes fixed timing fall. Walks run in
``jobs`` worker processes (each its own PyBullet), in a fixed order, so the table is
deterministic.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

from firmware_py.lipsim.config import Push, Timing
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.run import run_sim_walk

#: The paper's Table I [m] and its optimized / fixed ratios.
PAPER_RMS_M = {"fixed": (0.0559, 0.1106, math.nan), "optimized": (0.0427, 0.0614, 0.1028)}
PAPER_RATIO = {"no_push": 0.0427 / 0.0559, "push_50n": 0.0614 / 0.1106}

Progress = Callable[[int], None]


@dataclass(frozen=True)
class SimTableConfig:
    """What the table runs.

    Attributes:
        walk: the walk (timing, pushes and seed are set per run).
        levels_n: push levels after "no push" [N].
        phases: push onsets, phases of step ``step``'s single support.
        seeds: seeds 0 .. seeds - 1 of every cell.
        step / direction_deg / duration_s: the push.
        tolerance_n / max_force_n: the fixed-timing fall level's bisection [N].
        jobs: worker processes.
    """

    walk: SimWalkConfig = field(default_factory=SimWalkConfig)
    levels_n: tuple[float, ...] = (50.0, 100.0)
    phases: tuple[float, ...] = (0.3, 0.6)
    seeds: int = 1
    step: int = 3
    direction_deg: float = 0.0
    duration_s: float = 0.1
    tolerance_n: float = 10.0
    max_force_n: float = 200.0
    jobs: int = 2


@dataclass(frozen=True)
class WalkOutcome:
    """One walk of the table."""

    timing: str
    force_n: float
    phase: float
    seed: int
    fell: bool
    steps_taken: int
    rms_cop_error_m: float
    rms_cop_command_error_m: float
    pushed_step_s: float | None  # single support of the pushed step, if it was completed


@dataclass(frozen=True)
class TableCell:
    """Mean RMS CoP errors over the surviving walks [m] (None: all fell): the measured CoP's
    and the CoP command's; walks and falls."""

    force_n: float
    rms_cop_error_m: float | None
    rms_cop_command_error_m: float | None
    walks: int
    fell: int
    pushed_step_s: float | None


@dataclass(frozen=True)
class SimTable1:
    """Rows ``fixed`` and ``optimized``, columns ``forces_n``; the fixed fall level."""

    config: SimTableConfig
    forces_n: tuple[float, ...]
    rows: dict[str, tuple[TableCell, ...]]
    fixed_max_survived_n: float
    fixed_fall_force_n: float
    walks: tuple[WalkOutcome, ...]
    #: ``fixed`` and ``optimized`` at ``fixed_fall_force_n`` (empty when it is not finite).
    at_fixed_fall: dict[str, TableCell] = field(default_factory=dict)

    @property
    def optimized_survives_fixed_fall(self) -> bool | None:
        """Whether every optimized walk survived fixed timing's fall level (None: no level)."""
        optimized = self.at_fixed_fall.get("optimized")
        return None if optimized is None else optimized.fell == 0

    def falls_at(self, timing: str, force_n: float) -> tuple[tuple[int, float], ...]:
        """``(seed, phase)`` of each ``timing`` walk pushed with ``force_n`` [N] that fell."""
        return tuple(sorted({(w.seed, w.phase) for w in self.walks
                             if w.timing == timing and w.force_n == force_n and w.fell}))

    def ratio(self, column: int, kind: str = "measured") -> float:
        """optimized / fixed RMS CoP error of a column (NaN if either has no survivor);
        ``kind`` ``measured`` (the measured CoP's) or ``command`` (the CoP command's)."""
        a, b = (cell_rms(self.rows[t][column], kind) for t in ("fixed", "optimized"))
        return math.nan if a is None or b is None else b / a


def cell_rms(cell: TableCell, kind: str) -> float | None:
    """A cell's mean RMS error [m] of ``kind`` (``measured`` or ``command``)."""
    if kind == "measured":
        return cell.rms_cop_error_m
    if kind == "command":
        return cell.rms_cop_command_error_m
    raise ValueError(f"kind: 'measured' or 'command', got {kind!r}")


def walk_task(args: tuple[SimWalkConfig, str, float, float, int, SimTableConfig]
              ) -> WalkOutcome:
    """One walk (a worker's task): ``timing``, push ``force`` at ``phase``, ``seed``."""
    base, timing, force, phase, seed, table = args
    pushes: tuple[Push, ...] = ()
    if force > 0.0:
        pushes = (Push(force, math.radians(table.direction_deg), table.duration_s,
                       step=table.step, phase=phase),)
    config = dataclasses.replace(base.with_timing(Timing(timing)), pushes=pushes, seed=seed,
                                 telemetry=False)
    r = run_sim_walk(config).result
    durations = r.step_durations_s
    pushed = durations[table.step - 1] if len(durations) >= table.step else None
    return WalkOutcome(timing, force, phase, seed, not r.survived, r.steps_taken,
                       r.rms_cop_error_m, r.rms_cop_command_error_m, pushed)


class Runner:
    """Runs batches of walks in a process pool (or in this process with one job)."""

    def __init__(self, config: SimTableConfig, progress: Progress | None = None) -> None:
        self.config = config
        self.progress = progress
        self.pool = ProcessPoolExecutor(config.jobs) if config.jobs > 1 else None

    def batch(self, timing: str, forces: Iterable[float]) -> list[WalkOutcome]:
        """Every (force, phase, seed) walk of ``timing`` [N], in order."""
        c = self.config
        tasks = [(c.walk, timing, f, p, s, c) for f in forces
                 for p in (c.phases if f > 0.0 else (0.0,)) for s in range(c.seeds)]
        out = []
        results = self.pool.map(walk_task, tasks) if self.pool else map(walk_task, tasks)
        for outcome in results:
            out.append(outcome)
            if self.progress is not None:
                self.progress(1)
        return out

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown()


def cell(force_n: float, walks: Sequence[WalkOutcome]) -> TableCell:
    """The table's cell of the walks of one timing at one force."""
    alive = [w for w in walks if not w.fell]
    rms = sum(w.rms_cop_error_m for w in alive) / len(alive) if alive else None
    command = sum(w.rms_cop_command_error_m for w in alive) / len(alive) if alive else None
    pushed = [w.pushed_step_s for w in alive if w.pushed_step_s is not None]
    return TableCell(force_n, rms, command, len(walks), len(walks) - len(alive),
                     sum(pushed) / len(pushed) if pushed and force_n > 0 else None)


def fixed_bracket(runner: Runner) -> tuple[float, float, list[WalkOutcome]]:
    """``(survived_n, fell_n)`` of fixed timing by bisection (every walk must survive)."""
    c, seen = runner.config, []

    def survives(force: float) -> bool:
        walks = runner.batch("fixed", [force])
        seen.extend(walks)
        return not any(w.fell for w in walks)

    if not survives(0.0):
        return -math.inf, 0.0, seen
    low, high = 0.0, c.max_force_n
    if survives(high):
        return high, math.inf, seen
    while high - low > c.tolerance_n:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if survives(mid) else (low, mid)
    return low, high, seen


def at_fixed_fall(runner: Runner, fall_n: float, fixed_walks: Sequence[WalkOutcome]
                  ) -> tuple[dict[str, TableCell], list[WalkOutcome]]:
    """Both timings' cells at fixed timing's fall level ``fall_n`` [N] (the fixed walks
    given, the optimized ones run), and the optimized walks."""
    if not math.isfinite(fall_n) or fall_n <= 0.0:
        return {}, []
    fixed = [w for w in fixed_walks if w.timing == "fixed" and w.force_n == fall_n]
    optimized = runner.batch("optimized", [fall_n])
    return {"fixed": cell(fall_n, fixed), "optimized": cell(fall_n, optimized)}, optimized


def walks_needed(config: SimTableConfig) -> int:
    """Walks of the table's columns and of optimized timing at the fixed fall level (the
    bisection adds a batch per step)."""
    per_force = len(config.phases) * config.seeds
    return 2 * (config.seeds + len(config.levels_n) * per_force) + per_force


def make_table1(config: SimTableConfig, progress: Progress | None = None,
                runner: Runner | None = None) -> SimTable1:
    """Run the table (see the module docstring); ``runner`` replaces the process pool."""
    runner = runner if runner is not None else Runner(config, progress)
    try:
        forces = (0.0, *config.levels_n)
        rows, walks = {}, []
        for timing in ("fixed", "optimized"):
            batch = runner.batch(timing, forces)
            walks += batch
            rows[timing] = tuple(cell(f, [w for w in batch if w.force_n == f]) for f in forces)
        survived, fall, seen = fixed_bracket(runner)
        at_fall, more = at_fixed_fall(runner, fall, seen)
    finally:
        runner.close()
    return SimTable1(config, forces, rows, survived, fall, tuple(walks + seen + more), at_fall)
