"""The whole 200 Hz cycle in lockstep, behind ``strider bench cycle``.

The application runs on the simulated robot (:class:`tools.run_sim.LockstepRun`) with the
standing stages, telemetry records on (the Zenoh publisher off: no network in a benchmark).

* Compute time per cycle, I/O excluded: the wall time from the end of one simulator advance to
  the start of the next (the cycle: bus codec, CAN drain, estimation, control, safety,
  telemetry hand-off) minus the time spent inside the chains' in-process transports (there the
  emulator executes the requests: the wire's and the motors' time, not the firmware's).
  Median, p99 and max over the standing cycles, and the same for a baseline measured in the
  same run: the runtime with an idle estimator and a plain joint PD (the robot on its
  harness), i.e. the runtime's own share; ``ratio_to_baseline`` is what estimation and the
  whole-body controller add.
* The same standing cycles split by stage (``stages``: median and mean per stage, I/O
  excluded the same way; :mod:`tools.benchmarks.cycle_stages`).
* Allocation: after warm-up (the executive freezes and disables the collector),
  ``sys.getallocatedblocks()`` at cycles S, S + N and S + 10 N of the whole loop, and, with
  ``tracemalloc``, the blocks still alive that were allocated outside the simulator (no
  ``sim_bus`` frame in their traceback): the firmware's growth over N and 10 N cycles, which
  must not scale with N. Collections inside the loop are counted (``gc.callbacks``).
"""

from __future__ import annotations

import gc
import sys
import time
import tracemalloc
from collections.abc import Callable

import numpy as np

from firmware_py.app import AppConfig, RunConfig, StageFactory, Stages, TelemetryConfig
from firmware_py.app.stages import standing_stages
from firmware_py.app.standing_plan import StandingPlanner
from firmware_py.runtime.state import JointCommand, RobotState
from protocol import tables
from protocol.robot import RobotDescription
from protocol.telemetry.codes import RuntimeState
from protocol.transport import Transport
from sim_bus.robot import RobotSim, RobotSimConfig
from tools.benchmarks.cycle_stages import StageTimer, format_split
from tools.run_sim import LockstepRun

GOAL_MEDIAN_US = 500.0
#: Cycles before the first sample: warm-up (50), CHECK and READY, the first standing cycles.
START_CYCLE = 200
TRACE_FRAMES = 12
#: Blocks the firmware's growth over 10 N may exceed its growth over N by and still count as
#: zero (caches and free lists settling; a leak of one block per cycle adds 9 N).
ZERO_GROWTH_TOLERANCE_BLOCKS = 16


class TimedTransport:
    """A Transport that adds the wall time spent in each call to ``spent_ns``."""

    def __init__(self, inner: Transport) -> None:
        self.inner = inner
        self.spent_ns = 0

    def write(self, data: bytes | bytearray | memoryview) -> None:
        t0 = time.perf_counter_ns()
        self.inner.write(data)
        self.spent_ns += time.perf_counter_ns() - t0

    def read_into(self, buffer: bytearray | memoryview, min_size: int, timeout_s: float) -> int:
        t0 = time.perf_counter_ns()
        n = self.inner.read_into(buffer, min_size, timeout_s)
        self.spent_ns += time.perf_counter_ns() - t0
        return n

    def flush_input(self) -> None:
        t0 = time.perf_counter_ns()
        self.inner.flush_input()
        self.spent_ns += time.perf_counter_ns() - t0

    def close(self) -> None:
        self.inner.close()


class IdleEstimator:
    """The baseline's estimator: estimates nothing."""

    def update(self, state: RobotState, dt_s: float) -> None:
        """Leave ``state.estimate`` as it is."""


class PostureHold:
    """The baseline's controller: a joint PD to the standing posture, nothing else."""

    def __init__(self, description: RobotDescription) -> None:
        joints = description.actuated_joints
        self.reference_rad = np.array(description.standing_positions())
        kt = np.array([tables.model(j.motor.model.name).torque_constant() for j in joints])
        effort = np.array([j.limits.effort_nm for j in joints])
        # Stiff enough to hold the limbs up on the harness: full effort at 0.1 rad.
        self.kp_a_per_rad = effort / kt / 0.1
        self.kd_a_per_rad_s = 0.05 * self.kp_a_per_rad
        self._scratch = np.zeros(len(joints))

    def compute(self, state: RobotState, command_out: JointCommand, dt_s: float) -> None:
        """``kp (q_ref - q) - kd qdot`` [A]."""
        goal, joints = command_out.goal_current_a, state.joints
        np.subtract(self.reference_rad, joints.position_rad, out=goal)
        np.multiply(goal, self.kp_a_per_rad, out=goal)
        np.multiply(joints.velocity_rad_s, self.kd_a_per_rad_s, out=self._scratch)
        np.subtract(goal, self._scratch, out=goal)


def idle_stages(description: RobotDescription, config: AppConfig) -> Stages:
    """No estimation, a joint PD: the runtime's own work (bus, sensors, safety, telemetry)."""
    return Stages(IdleEstimator(), StandingPlanner(), PostureHold(description))


class TimedRun(LockstepRun):
    """A lockstep run measuring each cycle's compute time (see the module docstring)."""

    def __init__(self, cycles: int, stages: StageFactory, sim_config: RobotSimConfig) -> None:
        config = AppConfig(
            run=RunConfig(duration_s=(START_CYCLE + cycles) * 0.005),
            telemetry=TelemetryConfig(enabled=False),
        )
        sim = RobotSim(config=sim_config, seed=0)
        self.timed = {name: TimedTransport(t) for name, t in sim.transports.items()}
        original = sim.transports
        sim.transports = self.timed  # the application takes its transports from here
        super().__init__(config, sim=sim, stages=stages)
        sim.transports = original
        self.compute_ns = np.zeros(START_CYCLE + cycles + 64, dtype=np.int64)
        self.stages = StageTimer(len(self.compute_ns), list(self.timed.values()))
        self.cycle = 0
        self._exit_ns = 0
        self._spent_at_exit = 0

    def _spent(self) -> int:
        return sum(t.spent_ns for t in self.timed.values())

    def _advance(self, dt_ns: int) -> None:
        entry = time.perf_counter_ns()
        if self.cycle and self.cycle <= len(self.compute_ns):
            busy = entry - self._exit_ns - (self._spent() - self._spent_at_exit)
            self.compute_ns[self.cycle - 1] = busy
        self.sim.advance(dt_ns)
        self.cycle += 1
        if not self.stages.installed and self.app.executive is not None:
            self.stages.install(self.app.executive)
        self.stages.cycle = self.cycle - 1  # the cycle that runs now (compute_ns's index)
        self._spent_at_exit = self._spent()
        self._exit_ns = time.perf_counter_ns()


def measure_compute(
    cycles: int, stages: StageFactory, sim_config: RobotSimConfig
) -> tuple[np.ndarray, str, dict[str, dict[str, float]]]:
    """Per-cycle compute times [ns] of ``cycles`` standing cycles, the final state and the
    split by stage (:class:`~tools.benchmarks.cycle_stages.StageTimer`)."""
    with TimedRun(cycles, stages, sim_config) as run:
        summary = run.run()
        window = (START_CYCLE, START_CYCLE + cycles)
        return (run.compute_ns[window[0] : window[1]].copy(), summary.final_state,
                run.stages.split_us(*window))


class AllocationRun(LockstepRun):
    """Samples the allocated blocks at three cycles (see the module docstring)."""

    def __init__(self, n: int, stages: StageFactory) -> None:
        self.marks = {START_CYCLE: 0, START_CYCLE + n: 1, START_CYCLE + 10 * n: 2}
        config = AppConfig(
            run=RunConfig(duration_s=(START_CYCLE + 10 * n + 5) * 0.005),
            telemetry=TelemetryConfig(enabled=False),
        )
        super().__init__(config, stages=stages)
        self.blocks = [0, 0, 0]
        self.snapshot_blocks = 0
        self.snapshots: list[tracemalloc.Snapshot | None] = [None, None, None]
        self.cycle = 0
        self.collections = 0
        self.states: list[int] = []

    def _advance(self, dt_ns: int) -> None:
        index = self.marks.get(self.cycle)
        if index is not None:
            before = sys.getallocatedblocks()
            self.blocks[index] = before - self.snapshot_blocks  # the snapshots kept are not
            self.snapshots[index] = tracemalloc.take_snapshot()  # the loop's growth
            self.snapshot_blocks += sys.getallocatedblocks() - before
            if index == 0:
                self.states.append(int(self.app.safety.state))  # type: ignore[union-attr]
        self.sim.advance(dt_ns)
        self.cycle += 1

    def on_gc(self, phase: str, info: dict[str, int]) -> None:
        if phase == "start" and START_CYCLE <= self.cycle <= max(self.marks):
            self.collections += 1


def _firmware_blocks(snapshot: tracemalloc.Snapshot) -> int:
    """Live blocks allocated with no simulator frame in their traceback (nor tracemalloc's)."""
    kept = snapshot.filter_traces(
        (
            tracemalloc.Filter(False, "*/sim_bus/*", all_frames=True),
            tracemalloc.Filter(False, tracemalloc.__file__),
            tracemalloc.Filter(False, __file__),
        )
    )
    return sum(stat.count for stat in kept.statistics("filename"))


def measure_allocation(n: int, stages: StageFactory) -> dict[str, object]:
    """Growth of the whole loop's and the firmware's allocated blocks over N and 10 N cycles."""
    tracemalloc.start(TRACE_FRAMES)
    run = AllocationRun(n, stages)
    gc.callbacks.append(run.on_gc)
    try:
        with run:
            summary = run.run()
    finally:
        gc.callbacks.remove(run.on_gc)
        snapshots = run.snapshots
        tracemalloc.stop()
    firmware = [_firmware_blocks(s) if s is not None else 0 for s in snapshots]
    return {
        "allocation_cycles": n,
        "allocated_blocks_growth_n_cycles": run.blocks[1] - run.blocks[0],
        "allocated_blocks_growth_10n_cycles": run.blocks[2] - run.blocks[0],
        "firmware_blocks_growth_n_cycles": firmware[1] - firmware[0],
        "firmware_blocks_growth_10n_cycles": firmware[2] - firmware[0],
        "gc_collections_in_loop": run.collections,
        "allocation_run_state_at_first_sample": RuntimeState(run.states[0]).name
        if run.states
        else "none",
        "allocation_run_final_state": summary.final_state,
    }


def _us(values: np.ndarray) -> tuple[float, float, float]:
    p50, p99 = np.percentile(values, (50.0, 99.0))
    return float(p50) / 1e3, float(p99) / 1e3, float(values.max()) / 1e3


def bench_cycle(
    cycles: int = 2000,
    allocation_cycles: int = 100,
    stages: StageFactory = standing_stages,
    progress: Callable[[str], None] | None = None,
) -> dict[str, object]:
    """Every figure of the benchmark (see the module docstring), keys with their unit."""
    say = progress or (lambda text: None)
    say(f"compute: {cycles} standing cycles with the standing stages")
    full, final, split = measure_compute(cycles, stages, RobotSimConfig())
    say(f"baseline: {cycles} cycles with an idle estimator and a joint PD (robot held)")
    base, _, _ = measure_compute(cycles, idle_stages, RobotSimConfig(hold_base="always"))
    say(f"allocation: {allocation_cycles} and {10 * allocation_cycles} cycles under tracemalloc")
    allocation = measure_allocation(allocation_cycles, stages)
    median, p99, peak = _us(full)
    base_median, base_p99, _ = _us(base)
    figures: dict[str, object] = {
        "cycles": cycles,
        "compute_median_us": median,
        "compute_p99_us": p99,
        "compute_max_us": peak,
        "baseline_median_us": base_median,
        "baseline_p99_us": base_p99,
        "ratio_to_baseline": median / base_median if base_median > 0 else 0.0,
        "goal_median_us": GOAL_MEDIAN_US,
        "meets_goal": median <= GOAL_MEDIAN_US,
        "final_state": final,
        "stages": split,
    }
    figures.update(allocation)
    scaling = int(allocation["firmware_blocks_growth_10n_cycles"]) - int(  # type: ignore[call-overload]
        allocation["firmware_blocks_growth_n_cycles"]  # type: ignore[call-overload]
    )
    # A leak of one block per cycle would add 9 N between the two windows.
    figures["firmware_growth_scaling_blocks"] = scaling
    figures["firmware_growth_blocks_per_cycle"] = scaling / (9 * allocation_cycles)
    figures["zero_growth"] = scaling <= ZERO_GROWTH_TOLERANCE_BLOCKS
    return figures


def format_report(f: dict[str, object]) -> str:
    """The human report of :func:`bench_cycle`'s figures."""
    verdict = "meets" if f["meets_goal"] else "MISSES"
    growth = "zero growth" if f["zero_growth"] else "GROWS"
    n = f["allocation_cycles"]
    return "\n".join(
        [
            f"whole 200 Hz cycle in lockstep, standing, {f['cycles']} cycles (I/O excluded):",
            f"  compute median {f['compute_median_us']:.0f} us, p99 {f['compute_p99_us']:.0f} us, "
            f"max {f['compute_max_us']:.0f} us ({verdict} the {f['goal_median_us']:.0f} us goal)",
            format_split(f["stages"]),  # type: ignore[arg-type]
            f"  baseline (no estimation, joint PD only): median {f['baseline_median_us']:.0f} us, "
            f"p99 {f['baseline_p99_us']:.0f} us; ratio {f['ratio_to_baseline']:.2f}x",
            f"  firmware blocks growth: {f['firmware_blocks_growth_n_cycles']} over {n} cycles, "
            f"{f['firmware_blocks_growth_10n_cycles']} over {10 * int(n)} ({growth}: "  # type: ignore[call-overload]
            f"{f['firmware_growth_blocks_per_cycle']:.3f} blocks per cycle; "
            f"{f['gc_collections_in_loop']} collections in the loop)",
            f"  whole loop incl. simulator: {f['allocated_blocks_growth_n_cycles']} / "
            f"{f['allocated_blocks_growth_10n_cycles']} blocks (under tracemalloc)",
        ]
    )
