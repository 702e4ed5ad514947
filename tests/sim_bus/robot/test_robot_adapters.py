"""The motor's view of a joint (direction, zero offset, encoder) and the sensor truth adapters."""

from __future__ import annotations

import numpy as np
import pytest

from protocol import tables
from sim_bus.dxl import JointModel
from sim_bus.robot import RobotSim
from sim_bus.robot.adapters import MotorJoint, PlantImu, PlantWrench

RESOLUTION = 501_923
TICK = tables.rad_per_tick(RESOLUTION)


def adapter(direction: int, quantize: bool, q: float = 0.3, qd: float = 0.7) -> MotorJoint:
    return MotorJoint(
        JointModel(position_rad=q, velocity_rad_s=qd),
        direction=direction,
        zero_offset_ticks=1875,
        resolution=RESOLUTION,
        quantize=quantize,
    )


@pytest.mark.parametrize("direction", [1, -1])
def test_motor_angle_velocity_and_torque_follow_the_mounting(direction: int) -> None:
    motor = adapter(direction, quantize=False)
    assert motor.position() == pytest.approx(direction * 0.3 + 1875 * TICK, abs=1e-12)
    assert motor.velocity() == pytest.approx(direction * 0.7)
    motor.apply_torque(2.5)
    assert motor.torque_nm == 2.5
    assert motor.joint.torque() == direction * 2.5  # type: ignore[attr-defined]
    ticks = round(motor.position() / TICK)
    assert motor.joint_angle_rad(ticks) == pytest.approx(0.3, abs=TICK)


def test_quantization_rounds_the_motor_angle_to_whole_ticks() -> None:
    exact, quantized = adapter(-1, quantize=False), adapter(-1, quantize=True)
    ticks = quantized.position() / TICK
    assert ticks == pytest.approx(round(ticks), abs=1e-6)
    assert abs(quantized.position() - exact.position()) <= TICK / 2 + 1e-15
    assert quantized.position() != exact.position()


def test_truth_adapters_read_the_plant_once_per_step() -> None:
    with RobotSim(config=None) as sim:
        sim.advance(3_000_000)
        imu, left = PlantImu(sim.plant), PlantWrench(sim.plant, "left")
        reading = sim.plant.imu()
        x, y, z, w = reading.quaternion_imu_to_world_xyzw
        assert np.allclose(imu.orientation_imu_in_world_wxyz(), [w, x, y, z])
        assert np.allclose(imu.specific_force_in_imu_m_s2(), reading.specific_force_in_imu_m_s2)
        force, torque = sim.plant.ft_wrench("left")
        assert np.allclose(left.force_in_sensor_n(), force)
        assert np.allclose(left.torque_in_sensor_nm(), torque)
        cached = imu.angular_velocity_in_imu_rad_s()
        assert imu.angular_velocity_in_imu_rad_s() is cached
        sim.advance(1_000_000)
        assert imu.angular_velocity_in_imu_rad_s() is not cached
