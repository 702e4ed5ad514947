"""Current mode through the bus: torque = Kt * efficiency * current (clamped), encoder read-back
through direction and zero offset, Present Current = command + noise."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest
from robot_bus_host import TinyHost

from protocol import tables
from sim_bus.robot import RobotSim, RobotSimConfig

EFFICIENCY = 0.9
#: (joint, goal current [raw LSB]): both motor directions, non-zero offsets, three models.
COMMANDS = {
    "left_knee": 150,  # H54-200, direction -1, offset -1330
    "right_hip_roll": -90,  # H54-100, direction +1, offset 1520
    "left_elbow": 250,  # M42-10, direction -1, offset 655
    "right_shoulder_roll": -400,  # H42-20, direction +1, offset 505
}


@pytest.fixture(scope="module")
def sim() -> Iterator[RobotSim]:
    config = RobotSimConfig(gear_efficiency=EFFICIENCY, hold_base="always")
    with RobotSim(config=config, seed=3) as robot:
        yield robot


def expected_joint_torque(sim: RobotSim, joint: str, raw: int) -> float:
    """direction * Kt * efficiency * current [N m] on the plant joint."""
    motor = sim.description.joint(joint).motor
    assert motor is not None
    model = tables.model(motor.model.name)
    current_a = raw * model.si_scale(model.goal_current_name)
    return motor.direction * model.torque_constant() * EFFICIENCY * current_a


def test_motors_start_with_torque_off_in_position_mode(sim: RobotSim) -> None:
    host = TinyHost(sim)
    assert host.read("right_knee", "torque_enable") == 0
    assert host.read("right_knee", "operating_mode") == 3
    assert host.read("right_knee", "return_delay_time") == 250
    sim.advance(2_000_000)
    assert sim.plant.joint("right_knee").torque_command() == 0.0


def test_goal_current_becomes_joint_torque_and_moves_the_joint(sim: RobotSim) -> None:
    host = TinyHost(sim)
    for joint, raw in COMMANDS.items():
        host.enable(joint, mode=0)
        assert host.write(joint, "goal_torque", raw) == 0
    start = {joint: sim.plant.joint(joint).position() for joint in COMMANDS}
    sim.advance(5_000_000)
    for joint, raw in COMMANDS.items():
        applied = sim.plant.joint(joint).torque_command()
        assert applied == pytest.approx(expected_joint_torque(sim, joint, raw), rel=1e-6)
    # The light arm joints (no gravity load about their axes worth the torque) move with it.
    sim.advance(50_000_000)
    for joint in ("left_elbow", "right_shoulder_roll"):
        moved = sim.plant.joint(joint).position() - start[joint]
        assert np.sign(moved) == np.sign(expected_joint_torque(sim, joint, COMMANDS[joint]))


def test_current_is_clamped_by_the_torque_limit(sim: RobotSim) -> None:
    host = TinyHost(sim)
    joint = "right_ankle_pitch"
    assert host.write(joint, "goal_torque", 600) == 0  # within the initial limit, 620
    assert host.write(joint, "torque_limit", 200) == 0  # EEPROM: allowed while torque is off
    host.enable(joint, mode=0)
    sim.advance(3_000_000)
    applied = sim.plant.joint(joint).torque_command()
    assert applied == pytest.approx(expected_joint_torque(sim, joint, 200), rel=1e-6)
    currents = [host.read(joint, "present_current") for _ in range(40)]
    assert abs(np.mean(currents) - 200) < 1.0


def test_present_position_is_the_joint_angle_through_mounting_and_encoder(sim: RobotSim) -> None:
    host = TinyHost(sim)
    sim.advance(20_000_000)
    for joint in sim.description.joint_names:
        motor = sim.description.joint(joint).motor
        assert motor is not None
        tick_rad = tables.rad_per_tick(tables.model(motor.model.name).resolution)
        q = sim.plant.joint(joint).position()
        ticks = host.read(joint, "present_position")
        exact = motor.direction * q / tick_rad + motor.zero_offset_ticks
        assert abs(ticks - exact) <= 0.5 + 1e-6, joint
        recovered = motor.direction * (ticks - motor.zero_offset_ticks) * tick_rad
        assert abs(recovered - q) <= tick_rad, joint


def test_present_current_is_the_command_plus_noise(sim: RobotSim) -> None:
    host = TinyHost(sim)
    joint, raw = "left_knee", COMMANDS["left_knee"]
    lsb_a = tables.model("H54-200-S500-R").si_scale("present_current")
    currents = np.array([host.read(joint, "present_current") for _ in range(200)])
    noise_std_lsb = sim.config.current_noise_std_a / lsb_a
    assert len(set(currents.tolist())) > 1
    assert abs(currents.mean() - raw) < 0.5
    assert currents.std() == pytest.approx(noise_std_lsb, rel=0.3)


def test_noise_off_reports_the_command_exactly() -> None:
    with RobotSim(config=RobotSimConfig.noiseless(hold_base="always")) as sim:
        host = TinyHost(sim)
        host.enable("left_knee", mode=0)
        assert host.write("left_knee", "goal_torque", -77) == 0
        sim.advance(5_000_000)
        assert {host.read("left_knee", "present_current") for _ in range(10)} == {-77}
