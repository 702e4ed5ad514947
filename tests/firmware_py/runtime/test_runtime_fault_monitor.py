"""The fault monitor's fault-free short path against the straightforward per-joint checks."""

from __future__ import annotations

import numpy as np

from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.fault_monitor import FaultMonitor, JointLimits, SafetyConfig
from firmware_py.runtime.state import JointCommand, RobotState
from protocol.telemetry.codes import SafetyEvent

N = 20


class StraightforwardMonitor(FaultMonitor):
    """The checks as numpy expressions over every joint, the silence counted every cycle."""

    def check(self, robot: RobotState, command: JointCommand, timing: CycleTiming) -> SafetyEvent:
        self._count_overrun(timing.overran)
        self._count_silence(robot.joints.missing)
        j, limits = robot.joints, self.limits
        fine = bool(
            np.all(
                np.isfinite(command.goal_current_a)
                & (j.error_flags == 0)
                & (self._silent < self.config.motor_silent_cycles)
                & (j.position_rad >= limits.lower_rad)
                & (j.position_rad <= limits.upper_rad)
                & (np.abs(j.current_a) <= limits.current_a)
            )
        )
        if (
            fine
            and self._upright(robot.sensors.imu.quaternion_wxyz)
            and not self._stale(robot)
            and self._overrun_sum < self.config.overrun_storm_count
        ):
            return SafetyEvent.NONE
        return self._classify(robot, command)


def _disturb(rng: np.random.Generator, robot: RobotState, command: JointCommand) -> None:
    j = robot.joints
    j.position_rad[:] = rng.uniform(-2.1, 2.1, N)
    j.current_a[:] = rng.uniform(-10.5, 10.5, N)
    command.goal_current_a[:] = rng.normal(0.0, 3.0, N)
    j.missing[:] = rng.random(N) < 0.08
    j.error_flags[:] = np.where(rng.random(N) < 0.02, 1 << int(rng.integers(0, 6)), 0)
    if rng.random() < 0.1:
        command.goal_current_a[int(rng.integers(0, N))] = rng.choice([np.nan, np.inf, 1e308])
    if rng.random() < 0.05:
        j.position_rad[int(rng.integers(0, N))] = np.nan
    if rng.random() < 0.05:
        j.current_a[int(rng.integers(0, N))] = np.nan


def test_every_cycle_gives_the_straightforward_event() -> None:
    rng = np.random.default_rng(17)
    limits = JointLimits.uniform(N, position_rad=2.0, current_a=10.0)
    fast, reference = (
        FaultMonitor(SafetyConfig(), limits),
        StraightforwardMonitor(SafetyConfig(), limits),
    )
    robot, command, timing = RobotState.create(N, 3), JointCommand.create(N), CycleTiming()
    for sensor in (robot.sensors.imu, robot.sensors.ft_left, robot.sensors.ft_right):
        sensor.last_update_cycle = 0
    events = set()
    for k in range(3000):
        quiet = k % 5 != 0  # runs of fault-free cycles, where the short path answers
        if quiet:
            robot.joints.missing[:] = 0
            robot.joints.error_flags[:] = 0
            command.goal_current_a[:] = rng.normal(0.0, 3.0, N)
            robot.joints.position_rad[:] = rng.uniform(-1.9, 1.9, N)
            robot.joints.current_a[:] = rng.uniform(-9.0, 9.0, N)
        else:
            _disturb(rng, robot, command)
        expected = reference.check(robot, command, timing)
        assert fast.check(robot, command, timing) == expected, k
        assert (fast.faulty_index, fast.faulty_bit) == (
            reference.faulty_index,
            reference.faulty_bit,
        )
        assert fast._silent.tolist() == reference._silent.tolist()
        events.add(expected)
    assert {
        SafetyEvent.NONE,
        SafetyEvent.NON_FINITE_COMMAND,
        SafetyEvent.HARDWARE_ALERT,
        SafetyEvent.JOINT_LIMIT,
        SafetyEvent.CURRENT_LIMIT,
    } <= events
