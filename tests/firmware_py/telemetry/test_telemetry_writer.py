"""The telemetry stage copies the cycle's state into the record and the record into the ring."""

from __future__ import annotations

import numpy as np
import pytest

from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.fault_monitor import JointLimits
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.telemetry.errors import TelemetryError
from firmware_py.telemetry.ring import Ring
from firmware_py.telemetry.writer import RingTelemetry
from protocol.telemetry import TelemetrySchema, TimeBase, decode
from protocol.telemetry.codes import CommandMode, RuntimeState, SafetyEvent, SupportPhase


def test_record_carries_the_cycle() -> None:
    schema = TelemetrySchema(20, 3)
    telemetry = RingTelemetry(schema, TimeBase.MONOTONIC, slot_count=4)
    robot = RobotState.create(20, 3)
    robot.joints.position_rad[:] = np.linspace(-1, 1, 20)
    robot.joints.error_flags[5] = 0x21
    robot.chains.timeouts[2] = 7
    robot.sensors.imu.quaternion_wxyz[:] = (0.5, 0.5, 0.5, 0.5)
    robot.estimate.dcm_in_world_m[:] = (0.1, -0.02)
    robot.estimate.push_count = 2
    robot.plan.support_phase = SupportPhase.LEFT
    robot.plan.remaining_step_time_s = 0.31
    command = JointCommand.create(20)
    command.goal_current_a.fill(1.5)
    command.mode = CommandMode.CURRENT
    timing = CycleTiming()
    timing.cycle, timing.wake_ns, timing.slack_ns, timing.overruns = 41, 10**12, -5, 3
    safety = Safety(JointLimits.uniform(20))
    safety.state = RuntimeState.WALK
    safety.fault_event = SafetyEvent.FALL
    telemetry.publish(robot, command, timing, safety, compute_ns=1234)

    out = bytearray(schema.record_size)
    assert telemetry.ring.pop_into(out)
    d = decode(schema, out)
    assert (d["cycle"], d["time_ns"], d["time_base"]) == (41, 10**12, TimeBase.MONOTONIC)
    np.testing.assert_array_equal(d["joint_position_rad"], robot.joints.position_rad)
    assert d["joint_error_flags"][5] == 0x21 and d["chain_timeouts"].tolist() == [0, 0, 7]
    assert d["imu_quaternion_wxyz"].tolist() == [0.5] * 4
    assert d["dcm_in_world_m"].tolist() == [0.1, -0.02]
    assert d["joint_goal_current_a"].tolist() == [1.5] * 20
    assert (d["runtime_state"], d["command_mode"]) == (RuntimeState.WALK, CommandMode.CURRENT)
    assert (d["timing_slack_ns"], d["timing_overruns"], d["timing_compute_ns"]) == (-5, 3, 1234)
    assert d["safety_fault_event"] == SafetyEvent.FALL and d["push_count"] == 2
    assert d["plan_support_phase"] == SupportPhase.LEFT
    assert d["plan_remaining_step_time_s"] == 0.31


def test_schema_and_state_must_agree() -> None:
    telemetry = RingTelemetry(TelemetrySchema(12, 2), TimeBase.SIM)
    with pytest.raises(TelemetryError, match="12 joints"):
        telemetry.bind(RobotState.create(20, 2), JointCommand.create(20))
    with pytest.raises(TelemetryError, match="slots"):
        RingTelemetry(TelemetrySchema(12, 2), TimeBase.SIM, Ring(10, 4))


def test_state_in_record_writes_telemetry_in_place() -> None:
    schema = TelemetrySchema(20, 3)
    telemetry = RingTelemetry(schema, TimeBase.SIM, slot_count=4)
    state, command = telemetry.state_in_record(motor_ids=np.arange(101, 121))
    assert telemetry.copied_fields == ()
    assert state.sensors.imu.quaternion_wxyz.tolist() == [1.0, 0.0, 0.0, 0.0]
    assert state.joints.motor_id[0] == 101 and state.joint_count == 20 and state.chain_count == 3
    state.joints.velocity_rad_s[:] = 2.5  # a stage writing its state...
    command.goal_current_a[7] = -1.0
    state.estimate.cop_left_in_world_m[:] = (0.3, 0.1)
    timing = CycleTiming()
    timing.cycle = 3
    telemetry.publish(state, command, timing, Safety(JointLimits.uniform(20)), 0)
    out = bytearray(schema.record_size)
    assert telemetry.ring.pop_into(out)
    d = decode(schema, out)  # ...is in the record without any copy
    assert d["joint_velocity_rad_s"].tolist() == [2.5] * 20
    assert d["joint_goal_current_a"][7] == -1.0
    assert d["cop_left_in_world_m"].tolist() == [0.3, 0.1]


def test_a_separate_state_is_copied_field_by_field() -> None:
    telemetry = RingTelemetry(TelemetrySchema(20, 3), TimeBase.SIM)
    telemetry.bind(RobotState.create(20, 3), JointCommand.create(20))
    assert "joint_position_rad" in telemetry.copied_fields
    assert len(telemetry.copied_fields) == 27


def test_scalar_fields_are_written_as_numpy_writes_them() -> None:
    """The memoryview stores of the scalar fields give the record bytes numpy's element
    assignment gives, for the types the stages hand over (ints, bools, IntEnums, floats,
    numpy scalars)."""
    from firmware_py.telemetry.writer import _SCALAR_FIELDS

    schema = TelemetrySchema(20, 3)
    telemetry = RingTelemetry(schema, TimeBase.SIM, slot_count=4)
    reference = RingTelemetry(schema, TimeBase.SIM, slot_count=4)
    robot, command, timing = RobotState.create(20, 3), JointCommand.create(20), CycleTiming()
    safety = Safety(JointLimits.uniform(20))
    rng = np.random.default_rng(8)
    for k in range(200):
        timing.cycle, timing.wake_ns = k, int(rng.integers(0, 2**62))
        timing.slack_ns, timing.lateness_ns = int(rng.integers(-(2**40), 2**40)), -k
        timing.period_ns, timing.skipped_total, timing.overruns = 5_000_000 + k, k // 7, k // 3
        robot.plan.step_index = np.uint32(k) if k % 2 else k
        robot.plan.support_phase = SupportPhase(k % 3)
        robot.plan.remaining_step_time_s = float(rng.normal()) if k % 3 else np.float64(0.25)
        robot.plan.step_timing_optimised = bool(k % 2)
        robot.estimate.push_count = k
        robot.estimate.push_last_size_m = float(rng.normal())
        robot.estimate.push_last_time_ns = int(rng.integers(0, 2**62))
        safety.state = RuntimeState(k % 7)
        safety.last_event, safety.fault_event = SafetyEvent(k % 5), SafetyEvent((k + 1) % 5)
        safety.faulty_motor_id, safety.faulty_bit = int(rng.integers(0, 256)), k % 8
        command.mode = CommandMode(k % 3)
        compute_ns = int(rng.integers(0, 10**7))
        telemetry.publish(robot, command, timing, safety, compute_ns)
        views = reference.record.views
        values = dict(zip(_SCALAR_FIELDS, (
            timing.cycle, timing.wake_ns, safety.state, command.mode, timing.slack_ns,
            timing.lateness_ns, timing.period_ns, timing.skipped_total, timing.overruns,
            compute_ns, robot.plan.step_index, robot.plan.support_phase,
            robot.plan.remaining_step_time_s, robot.plan.step_timing_optimised,
            robot.estimate.push_count, robot.estimate.push_last_size_m,
            robot.estimate.push_last_time_ns, safety.last_event, safety.fault_event,
            safety.faulty_motor_id, safety.faulty_bit,
        ), strict=True))  # fmt: skip
        reference.bind(robot, command)
        for view, source in reference._arrays:
            np.copyto(view, source)
        for name, value in values.items():
            views[name][0] = value  # numpy's element assignment
        assert bytes(telemetry.record.buffer) == bytes(reference.record.buffer), k
