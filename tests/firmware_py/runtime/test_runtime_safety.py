"""Safety: the fault monitor's events, the safe sequence, command shaping, never raising."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.fault_monitor import JointLimits, SafetyConfig, SafetyConfigError
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import JointCommand, RobotState
from protocol.telemetry.codes import NO_BIT, NO_MOTOR, CommandMode, RuntimeState, SafetyEvent

N = 20


def healthy(cycle: int = 100) -> RobotState:
    robot = RobotState.create(N, 3)
    robot.cycle = cycle
    for sensor in (robot.sensors.imu, robot.sensors.ft_left, robot.sensors.ft_right):
        sensor.last_update_cycle = cycle
    robot.joints.velocity_rad_s.fill(1.0)
    return robot


def standing(config: SafetyConfig | None = None) -> Safety:
    safety = Safety(JointLimits.uniform(N, position_rad=2.0, current_a=10.0), config)
    for event in (
        SafetyEvent.OPERATOR_START,
        SafetyEvent.CHECKS_PASSED,
        SafetyEvent.OPERATOR_STAND,
    ):
        safety.handle(event)
    assert safety.state is RuntimeState.STAND
    return safety


def step(safety: Safety, robot: RobotState, command: JointCommand, timing=None) -> None:
    safety.step(robot, command, timing if timing is not None else CycleTiming())


def tilt(robot: RobotState, angle_rad: float) -> None:
    robot.sensors.imu.quaternion_wxyz[:] = (math.cos(angle_rad / 2), math.sin(angle_rad / 2), 0, 0)


FAULTS = {
    "hardware alert": (
        SafetyEvent.HARDWARE_ALERT,
        lambda r: r.joints.error_flags.__setitem__(4, 0b100),
    ),
    "joint limit": (SafetyEvent.JOINT_LIMIT, lambda r: r.joints.position_rad.__setitem__(4, 2.5)),
    "joint NaN": (SafetyEvent.JOINT_LIMIT, lambda r: r.joints.position_rad.__setitem__(4, np.nan)),
    "current limit": (
        SafetyEvent.CURRENT_LIMIT,
        lambda r: r.joints.current_a.__setitem__(4, -11.0),
    ),
    "fall": (SafetyEvent.FALL, lambda r: tilt(r, 0.7)),
    "NaN quaternion": (SafetyEvent.FALL, lambda r: r.sensors.imu.quaternion_wxyz.fill(np.nan)),
    "stale IMU": (
        SafetyEvent.STALE_SENSORS,
        lambda r: setattr(r.sensors.imu, "last_update_cycle", 95),
    ),
    "stale F/T": (
        SafetyEvent.STALE_SENSORS,
        lambda r: setattr(r.sensors.ft_right, "last_update_cycle", -1),
    ),
}


@pytest.mark.parametrize("name", sorted(FAULTS))
def test_each_fault_sends_a_standing_robot_to_safe(name: str) -> None:
    event, inject = FAULTS[name]
    safety = standing()
    robot = healthy()
    command = JointCommand.create(N)
    step(safety, robot, command)
    assert safety.state is RuntimeState.STAND and command.mode is CommandMode.CURRENT
    inject(robot)
    step(safety, robot, command)
    assert safety.state is RuntimeState.SAFE
    assert safety.last_event is event and safety.fault_event is event
    assert command.mode is CommandMode.DAMP


def test_motor_ids_and_bits_are_reported() -> None:
    safety = standing()
    robot = healthy()
    robot.joints.motor_id[:] = np.arange(31, 31 + N)
    robot.joints.error_flags[6] = 0b1100
    step(safety, robot, JointCommand.create(N))
    assert (safety.faulty_motor_id, safety.faulty_bit) == (37, 2)


def test_tilt_just_inside_the_threshold_is_not_a_fall() -> None:
    safety = standing(SafetyConfig(tilt_limit_rad=0.6))
    robot = healthy()
    tilt(robot, 0.59)
    step(safety, robot, JointCommand.create(N))
    assert safety.state is RuntimeState.STAND


def test_motor_silent_after_n_consecutive_cycles_only() -> None:
    safety = standing(SafetyConfig(motor_silent_cycles=3))
    robot = healthy()
    command = JointCommand.create(N)
    for missing in (1, 1, 0, 1, 1):  # the status in the middle resets the count
        robot.joints.missing[9] = missing
        step(safety, robot, command)
    assert safety.state is RuntimeState.STAND
    step(safety, robot, command)  # third consecutive silent cycle
    assert safety.state is RuntimeState.SAFE
    assert safety.fault_event is SafetyEvent.MOTOR_SILENT
    assert safety.faulty_motor_id == 10 and safety.faulty_bit == NO_BIT


def test_overrun_storm_counts_within_the_window() -> None:
    safety = standing(SafetyConfig(overrun_window_cycles=10, overrun_storm_count=3))
    robot = healthy()
    command = JointCommand.create(N)
    timing = CycleTiming()
    for overran in [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 1]:  # the first leaves the window
        timing.overran = overran
        step(safety, robot, command, timing)
    assert safety.state is RuntimeState.STAND
    timing.overran = 1
    step(safety, robot, command, timing)
    assert safety.state is RuntimeState.SAFE and safety.fault_event is SafetyEvent.OVERRUN_STORM


def test_non_finite_command_is_never_sent() -> None:
    safety = standing()
    robot = healthy()
    command = JointCommand.create(N)
    command.goal_current_a[2] = np.inf
    step(safety, robot, command)
    assert safety.fault_event is SafetyEvent.NON_FINITE_COMMAND
    assert command.mode is CommandMode.DAMP
    assert np.all(np.isfinite(command.goal_current_a))
    assert safety.faulty_motor_id == NO_MOTOR


def test_safe_sequence_damps_n_cycles_then_torque_off() -> None:
    config = SafetyConfig(
        damping_cycles=4, damping_gain_a_per_rad_s=0.5, damping_current_limit_a=2.0
    )
    safety = standing(config)
    robot = healthy()
    robot.joints.velocity_rad_s[:] = np.linspace(-10.0, 10.0, N)
    robot.joints.velocity_rad_s[0] = np.nan
    command = JointCommand.create(N)
    safety.request_stop()
    modes = []
    for _ in range(7):
        command.goal_current_a.fill(3.0)
        step(safety, robot, command)
        modes.append(command.mode)
        if command.mode is CommandMode.DAMP:
            expected = np.clip(-0.5 * robot.joints.velocity_rad_s, -2.0, 2.0)
            expected[0] = 0.0  # a NaN velocity damps with zero current
            np.testing.assert_allclose(command.goal_current_a, expected)
        else:
            assert not command.goal_current_a.any()
    assert modes == [CommandMode.DAMP] * 4 + [CommandMode.TORQUE_OFF] * 3
    assert safety.state is RuntimeState.OFF
    assert safety.last_event is SafetyEvent.SAFE_SEQUENCE_DONE
    assert safety.fault_event is SafetyEvent.NONE  # an operator stop is not a fault


def test_faults_before_torque_are_ignored_until_ready() -> None:
    safety = Safety(JointLimits.uniform(N))
    robot = RobotState.create(N, 3)
    robot.cycle = 100  # and no sensor ever seen: stale
    command = JointCommand.create(N)
    command.goal_current_a.fill(1.0)
    step(safety, robot, command)
    assert safety.state is RuntimeState.BOOT
    assert command.mode is CommandMode.TORQUE_OFF and not command.goal_current_a.any()
    for event in (SafetyEvent.OPERATOR_START, SafetyEvent.CHECKS_PASSED):
        safety.post(event)
        step(safety, robot, command)
    assert safety.state is RuntimeState.OFF  # READY then stale sensors: off, restart needed
    assert safety.fault_event is SafetyEvent.STALE_SENSORS


def test_goal_currents_are_clamped_to_the_limits_when_standing() -> None:
    safety = standing()
    command = JointCommand.create(N)
    command.goal_current_a[:] = np.linspace(-30.0, 30.0, N)
    step(safety, healthy(), command)
    assert command.goal_current_a.max() == 10.0 and command.goal_current_a.min() == -10.0


def test_posted_stop_is_never_lost_behind_a_later_command() -> None:
    safety = standing()
    safety.post(SafetyEvent.OPERATOR_STOP)
    safety.post(SafetyEvent.OPERATOR_WALK)
    step(safety, healthy(), JointCommand.create(N))
    assert safety.state is RuntimeState.SAFE


def test_config_is_validated() -> None:
    with pytest.raises(SafetyConfigError, match="damping_cycles"):
        SafetyConfig(damping_cycles=0)
    with pytest.raises(SafetyConfigError, match="tilt_limit_rad"):
        SafetyConfig(tilt_limit_rad=4.0)


floats = st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(floats, min_size=N, max_size=N),
    st.lists(floats, min_size=N, max_size=N),
    st.lists(floats, min_size=4, max_size=4),
    st.lists(st.integers(0, 255), min_size=N, max_size=N),
    st.lists(st.integers(0, 1), min_size=N, max_size=N),
    st.sampled_from(list(RuntimeState)),
)
def test_safety_step_never_raises_and_never_sends_non_finite(
    values, velocities, quaternion, flags, missing, state
) -> None:
    safety = standing()
    safety.state = state
    robot = healthy()
    robot.joints.position_rad[:] = values
    robot.joints.current_a[:] = values
    robot.joints.velocity_rad_s[:] = velocities
    robot.joints.error_flags[:] = flags
    robot.joints.missing[:] = missing
    robot.sensors.imu.quaternion_wxyz[:] = quaternion
    command = JointCommand.create(N)
    command.goal_current_a[:] = velocities
    for _ in range(3):
        step(safety, robot, command)
        assert np.all(np.isfinite(command.goal_current_a))
