"""Start-up and shutdown of the bus master: settings written and read back, every mismatch
reported at once with torque left off, transient errors retried, confirmed torque-off."""

from __future__ import annotations

import pytest
from busmaster_fakes import EmulatedRobot

from firmware_py.busmaster import (
    BusMasterConfig,
    BusMasterConfigError,
    DxlBusMaster,
    StartupError,
    chain_layouts,
)
from firmware_py.runtime.state import JointCommand, RobotState
from protocol.telemetry.codes import CommandMode


def test_start_up_writes_the_settings_and_leaves_torque_off() -> None:
    robot = EmulatedRobot(held=True)
    bus = DxlBusMaster(robot.description, robot.transports, lambda: 0)
    report = bus.start()
    assert report.baud_bps == (1_000_000,) * 3 and report.return_delay_s == (0.0,) * 3
    for layout in bus.layouts:
        for motor in layout.motors:
            memory = robot.device(motor.dxl_id).memory
            assert memory.get("return_delay_time") == 0
            assert memory.get("operating_mode") == 0
            assert memory.get("torque_limit") == motor.current_limit_raw
            assert (memory.get("min_position_limit"), memory.get("max_position_limit")) == (
                motor.position_limits_raw
            )
            assert memory.get("torque_enable") == 0
    assert any("right_knee" in line and "H54-200-S500-R" in line for line in report.lines)


def test_every_mismatch_is_reported_and_torque_never_enabled() -> None:
    robot = EmulatedRobot(held=True, models={4: "H54-100-S500-R", 15: "H42-20-S300-R"})
    robot.chain_of(9).remove_motor(9)
    robot.device(17).raise_hardware_error(1 << 5)
    bus = DxlBusMaster(robot.description, robot.transports, lambda: 0)
    with pytest.raises(StartupError) as caught:
        bus.start()
    error = caught.value
    assert error.ids == (4, 9, 15, 17)
    text = str(error)
    assert "ID 4 (right_knee): wrong model: the motor is H54-100-S500-R" in text
    assert "expects H54-200-S500-R (54024)" in text
    assert "ID 15 (right_shoulder_yaw): wrong model" in text
    assert "ID 9 (left_hip_pitch): ping: ID 9: no reply" in text
    assert "ID 17 (left_shoulder_pitch): Hardware Error Status 0x20 (overload)" in text
    assert "torque not enabled" in text
    assert not bus.started
    # a refused start-up never sends a cycle's command: write() has no chains to write to
    command = JointCommand.create(20)
    command.mode = CommandMode.CURRENT
    bus.write(command, 0)
    assert not any(robot.torque_enabled().values())


def test_a_lost_or_corrupt_reply_at_start_up_is_retried() -> None:
    robot = EmulatedRobot(held=True)
    robot.chain_of(2).faults.corrupt_reply(2, next_n=1)
    robot.chain_of(12).faults.drop_reply(12, next_n=2)
    report = DxlBusMaster(robot.description, robot.transports, lambda: 0).start()
    assert "1 exchange(s) retried" in report.lines[0]
    assert any(
        line.startswith("chain left_leg") and "2 exchange(s) retried" in line
        for line in report.lines
    )


def test_one_transport_per_chain_is_required() -> None:
    robot = EmulatedRobot()
    with pytest.raises(BusMasterConfigError, match=r"2 transport\(s\) for 3 chains"):
        DxlBusMaster(robot.description, robot.transports[:2], lambda: 0)


def test_shutdown_confirms_torque_off_motor_by_motor_and_names_the_silent_one() -> None:
    robot = EmulatedRobot(held=True)
    bus = DxlBusMaster(robot.description, robot.transports, lambda: 0)
    bus.start()
    state, command = RobotState.create(20, 3), JointCommand.create(20)
    command.mode = CommandMode.CURRENT
    bus.read(state.joints, state.chains, 0)
    bus.write(command, 0)
    assert all(robot.torque_enabled().values())
    robot.chain_of(16).remove_motor(16)
    failed = bus.shutdown()
    assert len(failed) == 1 and "ID 16 (right_elbow)" in failed[0]
    enabled = robot.torque_enabled()
    assert enabled.pop(16) is True and not any(enabled.values())


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("read_block", "fast", "read_block"),
        ("return_delay_s", 1e-3, "return_delay_s"),
        ("current_limit_scale", 0.0, "current_limit_scale"),
        ("baud_bps", -1, "baud_bps"),
        ("startup_attempts", 0, "startup_attempts"),
    ],
)
def test_configuration_errors_name_the_field(field: str, value: object, match: str) -> None:
    with pytest.raises(BusMasterConfigError, match=match):
        BusMasterConfig(**{field: value})


def test_current_limits_follow_the_rated_current_and_are_capped() -> None:
    robot = EmulatedRobot()
    layouts = chain_layouts(robot.description, BusMasterConfig())
    knee = layouts[0].motor(4)  # H54-200: 44.7 N m / 4.81 N m/A = 9.29 A -> 576 LSB
    assert knee.current_limit_raw == 576
    assert knee.current_limit_a == pytest.approx(9.28, abs=0.01)
    capped = chain_layouts(robot.description, BusMasterConfig(current_limit_scale=100.0))
    assert capped[0].motor(4).current_limit_raw == 1860  # the item's maximum
