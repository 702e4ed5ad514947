"""Fakes of the executive's stages, for the runtime tests (allocation-free unless recording)."""

from __future__ import annotations

import numpy as np

from firmware_py.runtime.clock import CycleTiming, SimClock
from firmware_py.runtime.executive import Executive, ExecutiveConfig
from firmware_py.runtime.fault_monitor import JointLimits, SafetyConfig
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import JointCommand, PlanState, RobotState
from protocol.telemetry.codes import SafetyEvent

JOINTS = 20
CHAINS = 3

# Events a fake start-up procedure posts, by cycle: boot -> check -> ready -> stand.
STAND_SCRIPT = {
    1: SafetyEvent.OPERATOR_START,
    2: SafetyEvent.CHECKS_PASSED,
    3: SafetyEvent.OPERATOR_STAND,
}


class Log:
    """Records ``(stage, cycle)`` when enabled."""

    def __init__(self, enabled: bool = True) -> None:
        self.enabled = enabled
        self.calls: list[tuple[str, int]] = []

    def __call__(self, stage: str, cycle: int) -> None:
        if self.enabled:
            self.calls.append((stage, cycle))


class FakeBus:
    """Joints at rest, every motor answering; records what was written when asked."""

    def __init__(self, log: Log, record_writes: bool = True) -> None:
        self.log = log
        self.record_writes = record_writes
        self.writes: list[tuple[int, int, np.ndarray]] = []  # (cycle, mode, goal copy)
        self.velocity_rad_s = 0.4
        self.fail_write_at: int | None = None

    def read(self, joints, chains, cycle: int) -> None:
        self.log("bus_read", cycle)
        joints.position_rad.fill(0.1)
        joints.velocity_rad_s.fill(self.velocity_rad_s)
        joints.current_a.fill(0.5)
        joints.missing.fill(0)
        chains.round_trip_ns.fill(400_000)

    def write(self, command: JointCommand, cycle: int) -> None:
        self.log("bus_write", cycle)
        if self.fail_write_at == cycle:
            raise OSError("fake transport gone")
        if self.record_writes:
            self.writes.append((cycle, int(command.mode), command.goal_current_a.copy()))


class FakeSensors:
    """Fresh IMU and F/T every cycle; posts scripted events to ``safety``."""

    def __init__(self, log: Log, safety: Safety, script: dict[int, SafetyEvent] | None = None):
        self.log = log
        self.safety = safety
        self.script = dict(STAND_SCRIPT if script is None else script)

    def drain(self, state: RobotState, cycle: int) -> None:
        self.log("sensors", cycle)
        s = state.sensors
        s.imu.last_update_cycle = cycle
        s.ft_left.last_update_cycle = cycle
        s.ft_right.last_update_cycle = cycle
        event = self.script.get(cycle)
        if event is not None:
            self.safety.post(event)


class FakeEstimator:
    def __init__(self, log: Log) -> None:
        self.log = log
        self.push_at: int | None = None

    def update(self, state: RobotState, dt_s: float) -> None:
        self.log("estimate", state.cycle)
        state.estimate.dcm_in_world_m.fill(0.01)
        if state.cycle == self.push_at:
            state.estimate.replan_requested = True
            state.estimate.push_count += 1


class FakePlanner:
    def __init__(self, log: Log) -> None:
        self.log = log

    def plan(self, state: RobotState, plan_out: PlanState) -> None:
        self.log("plan", state.cycle)
        plan_out.remaining_step_time_s = 0.5


class FakeController:
    """Constant goal currents; can raise or produce NaN at a given cycle."""

    def __init__(self, log: Log) -> None:
        self.log = log
        self.raise_at: int | None = None
        self.nan_at: int | None = None

    def compute(self, state: RobotState, command_out: JointCommand, dt_s: float) -> None:
        self.log("control", state.cycle)
        command_out.goal_current_a.fill(0.25)
        if state.cycle == self.raise_at:
            raise ZeroDivisionError("fake controller bug")
        if state.cycle == self.nan_at:
            command_out.goal_current_a[3] = np.nan


class FakeTelemetry:
    def __init__(self, log: Log) -> None:
        self.log = log
        self.published = 0

    def publish(self, state, command, timing: CycleTiming, safety, compute_ns: int) -> None:
        self.log("telemetry", timing.cycle)
        self.published += 1


class SpySafety(Safety):
    """Safety that also logs when its step runs."""

    def __init__(self, log: Log, config: SafetyConfig | None = None) -> None:
        super().__init__(JointLimits.uniform(JOINTS), config)
        self.log = log

    def step(self, robot, command, timing) -> None:
        self.log("safety", timing.cycle)
        super().step(robot, command, timing)


def make_executive(
    log: Log | None = None,
    telemetry=None,
    config: ExecutiveConfig | None = None,
    safety_config: SafetyConfig | None = None,
    record_writes: bool = True,
    script: dict[int, SafetyEvent] | None = None,
    state: RobotState | None = None,
    command: JointCommand | None = None,
) -> Executive:
    """An executive on a SimClock with every stage faked."""
    log = log if log is not None else Log(enabled=False)
    safety = SpySafety(log, safety_config)
    state = state if state is not None else RobotState.create(JOINTS, CHAINS)
    return Executive(
        clock=SimClock(),
        bus=FakeBus(log, record_writes),
        sensors=FakeSensors(log, safety, script),
        estimator=FakeEstimator(log),
        planner=FakePlanner(log),
        controller=FakeController(log),
        safety=safety,
        state=state,
        telemetry=telemetry if telemetry is not None else FakeTelemetry(log),
        config=config if config is not None else ExecutiveConfig(warmup_cycles=0),
        command=command,
    )
