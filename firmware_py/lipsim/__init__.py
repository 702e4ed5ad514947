"""The LIP walking simulation, its fall criterion, the oracle, the push sweep and Table I.

Offline tools of the controller's design (numpy/scipy allowed): ``simulate_walk(config,
pushes) -> WalkResult``; ``run_sweep(SweepConfig) -> SweepResult``; ``make_table1``.
"""

from firmware_py.lipsim.config import Push, SolverName, Timing, WalkConfig
from firmware_py.lipsim.walker import WalkResult, simulate_walk

__all__ = ["Push", "SolverName", "Timing", "WalkConfig", "WalkResult", "simulate_walk"]
