"""The whole stack walking in lockstep, behind ``strider bench walk``.

One ``strider sim walk`` (no push, telemetry capture off) measured from the outside:

* real-time factor: simulated seconds per wall second for the whole lockstep run (start-up,
  standing, walking: the emulated chains, the plant, the sensor nodes and the runtime all in
  this process), and over the walking cycles only; goal >= 3x;
* the controller's compute time per cycle: the wall time of ``WalkingController.compute``
  in every walking cycle (the glue times it around the stage), median and p99; goals 1 ms and
  2 ms; the planner's per call; the wall time of the runtime's part of a cycle (everything
  between two simulator advances, the emulated motors answering inside the transports
  included) and of the simulator's part;
* allocation growth, in a second run under ``tracemalloc`` (which would distort the timing):
  ``sys.getallocatedblocks()`` at walking cycles S, S + N and S + 10 N (the executive has
  frozen and disabled the collector after its warm-up), and the live blocks allocated in the
  runtime's own cycle (no frame of the simulator's advance or of the glue in their
  traceback: the firmware's stages, bus master, sensor reader, safety, telemetry): a steady
  loop grows by the same few blocks over N and 10 N cycles, a leak of one block per cycle by
  9 N more. The gait schedule appends a few numbers per step by design (touchdown times).
"""

from __future__ import annotations

import sys
import time
import tracemalloc
from dataclasses import replace

from firmware_py.lipsim.config import Timing
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.config_file import with_config_file
from tools.sim_walk.glue import WalkGlue
from tools.sim_walk.run import run_sim_walk

GOAL_REALTIME_FACTOR = 3.0
GOAL_MEDIAN_US = 1000.0
GOAL_P99_US = 2000.0
#: Walking cycles before the first allocation sample (the walk's first plan and swing).
ALLOCATION_START_CYCLES = 40
TRACE_FRAMES = 16
#: Growth over 10 N beyond that over N still counted as none (caches settling) [blocks].
ZERO_GROWTH_TOLERANCE_BLOCKS = 16


class WalkProbe:
    """The glue's per-cycle hook: wall time at the walk's start, allocated blocks at walking
    cycles S, S + N and S + 10 N."""

    def __init__(self, n: int) -> None:
        self.marks = (ALLOCATION_START_CYCLES, ALLOCATION_START_CYCLES + n,
                      ALLOCATION_START_CYCLES + 10 * n)
        self.first: tuple[int, float] | None = None  # (cycle, wall [s]) of the first walk cycle
        self.last: tuple[int, float] = (0, 0.0)
        self.blocks: dict[int, int] = {}
        self.firmware: dict[int, int] = {}
        self.trace = False

    def __call__(self, glue: WalkGlue, cycle: int) -> None:
        if glue.walk_start_s is None:
            return
        now = time.perf_counter()
        if self.first is None:
            self.first = (cycle, now)
        self.last = (cycle, now)
        k = cycle - self.first[0]
        if k in self.marks:
            self.blocks[k] = sys.getallocatedblocks()
            if self.trace:
                self.firmware[k] = runtime_blocks(tracemalloc.take_snapshot())

    def growth(self, firmware: bool = False) -> tuple[int | None, int | None]:
        """Blocks gained over N and over 10 N cycles (None if the walk ended first)."""
        samples = self.firmware if firmware else self.blocks
        s0, s1, s10 = (samples.get(m) for m in self.marks)
        return (None if s0 is None or s1 is None else s1 - s0,
                None if s0 is None or s10 is None else s10 - s0)

    def walking_realtime_factor(self, period_s: float) -> float:
        """Simulated over wall time across the walking cycles."""
        if self.first is None or self.last[1] <= self.first[1]:
            return 0.0
        return (self.last[0] - self.first[0]) * period_s / (self.last[1] - self.first[1])


def runtime_blocks(snapshot: tracemalloc.Snapshot) -> int:
    """Live blocks allocated in the runtime's cycle: none of the simulator's advance (the
    glue's frames, under which the plant, the motors' loops and the sensor nodes run), of
    the emulated chains, of tracemalloc or of this module in their traceback."""
    kept = snapshot.filter_traces((
        tracemalloc.Filter(False, "*/tools/sim_walk/glue.py", all_frames=True),
        tracemalloc.Filter(False, "*/sim_bus/*", all_frames=True),
        tracemalloc.Filter(False, tracemalloc.__file__),
        tracemalloc.Filter(False, __file__),
    ))
    return sum(stat.count for stat in kept.statistics("filename"))


def measure_allocation(config: SimWalkConfig, n: int) -> WalkProbe:
    """The walk again, under tracemalloc, until walking cycle S + 10 N."""
    probe = WalkProbe(n)
    probe.trace = True
    w = config.walking
    start_s = config.harness_s + config.stand_s + 0.2
    stop = start_s + (probe.marks[-1] + 5) * w.control_period_s
    tracemalloc.start(TRACE_FRAMES)
    try:
        run_sim_walk(replace(config, stop_after_s=stop), on_cycle=probe)
    finally:
        tracemalloc.stop()
    return probe


def bench_walk(duration_s: float | None, allocation_cycles: int, timing: str = "optimized",
               seed: int = 0, rotors: str = "lumped",
               config_file: str | None = None) -> dict[str, object]:
    """Run the benchmark walk; the figures (JSON-ready, keys with units). ``rotors``: the
    plant ``--rotors`` names (``lumped`` or ``corrected``); ``config_file``: TOML overrides
    (:mod:`tools.sim_walk.config_file`)."""
    config = SimWalkConfig(seed=seed, telemetry=False, stop_after_s=duration_s)
    config = with_config_file(config.with_timing(Timing(timing)).with_rotors(rotors), config_file)
    probe = WalkProbe(allocation_cycles)
    wall = time.perf_counter()
    walk = run_sim_walk(config, on_cycle=probe)
    wall = time.perf_counter() - wall
    r = walk.result
    allocation = measure_allocation(config, allocation_cycles)
    growth_n, growth_10n = allocation.growth()
    firmware_n, firmware_10n = allocation.growth(firmware=True)
    realtime = r.sim_time_s / wall if wall > 0 else 0.0
    return {
        "timing": timing,
        "seed": seed,
        "rotors": config.rotors,
        "config_file": config_file,
        "sim_time_s": r.sim_time_s,
        "wall_time_s": wall,
        "realtime_factor": realtime,
        "walking_realtime_factor": probe.walking_realtime_factor(0.005),
        "goal_realtime_factor": GOAL_REALTIME_FACTOR,
        "realtime_goal_met": realtime >= GOAL_REALTIME_FACTOR,
        "controller_median_us": r.controller_median_us,
        "controller_p99_us": r.controller_p99_us,
        "goal_controller_median_us": GOAL_MEDIAN_US,
        "goal_controller_p99_us": GOAL_P99_US,
        "controller_goal_met": (r.controller_median_us <= GOAL_MEDIAN_US
                                and r.controller_p99_us <= GOAL_P99_US),
        "planner_median_us": r.planner_median_us,
        "planner_p99_us": r.planner_p99_us,
        "runtime_cycle_median_us": r.runtime_cycle_median_us,
        "runtime_cycle_p99_us": r.runtime_cycle_p99_us,
        "simulator_cycle_median_us": r.simulator_cycle_median_us,
        "allocation_cycles": allocation_cycles,
        "allocated_blocks_growth_n": growth_n,
        "allocated_blocks_growth_10n": growth_10n,
        "runtime_blocks_growth_n": firmware_n,
        "runtime_blocks_growth_10n": firmware_10n,
        "zero_growth": (firmware_n is not None and firmware_10n is not None
                        and firmware_10n - firmware_n <= ZERO_GROWTH_TOLERANCE_BLOCKS),
        "steps_taken": r.steps_taken,
        "fell": r.fell,
        "cycles": r.cycles,
    }


def format_report(f: dict[str, object]) -> str:
    """The human report."""
    def goal(ok: object) -> str:
        return "goal met" if ok else "goal NOT met"

    g = (f["allocated_blocks_growth_n"], f["allocated_blocks_growth_10n"])
    h = (f["runtime_blocks_growth_n"], f["runtime_blocks_growth_10n"])
    growth = ("the walk ended before 10 N walking cycles" if g[1] is None or h[1] is None
              else f"runtime's cycle {h[0]} blocks over N = {f['allocation_cycles']} cycles, "
              f"{h[1]} over 10 N ({'zero growth' if f['zero_growth'] else 'GROWS'}); whole "
              f"process incl. the simulator {g[0]} / {g[1]}")
    return "\n".join([
        f"strider bench walk ({f['timing']} timing, seed {f['seed']}, {f['rotors']} rotors; "
        f"the whole stack in "
        f"lockstep in one process): {f['steps_taken']} steps, "
        f"{'fell' if f['fell'] else 'no fall'}",
        f"  real-time factor: {f['realtime_factor']:.2f}x ({f['sim_time_s']:.2f} s simulated "
        f"in {f['wall_time_s']:.2f} s), walking only {f['walking_realtime_factor']:.2f}x; goal "
        f">= {GOAL_REALTIME_FACTOR:g}x: {goal(f['realtime_goal_met'])}",
        f"  controller compute per cycle: median {f['controller_median_us']:.0f} us, p99 "
        f"{f['controller_p99_us']:.0f} us (goals {GOAL_MEDIAN_US:.0f} / {GOAL_P99_US:.0f} us): "
        f"{goal(f['controller_goal_met'])}; planner median {f['planner_median_us']:.0f} us, "
        f"p99 {f['planner_p99_us']:.0f} us",
        f"  cycle wall time: runtime part median {f['runtime_cycle_median_us']:.0f} us, p99 "
        f"{f['runtime_cycle_p99_us']:.0f} us (the emulated motors answering inside the "
        f"transports included); simulator part median {f['simulator_cycle_median_us']:.0f} us",
        f"  allocation growth while walking: {growth}",
    ])
