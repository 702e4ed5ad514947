"""StateEstimator on synthetic sensor data: CoP per foot and combined, contact loss, reset."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.errors import FirmwareError
from firmware_py.estimation import EstimatorConfig, OdometryConfig, StateEstimator
from firmware_py.estimation.contact import LEFT, RIGHT
from firmware_py.model import RobotModel
from firmware_py.runtime.state import ForceTorqueState, RobotState

DT = 0.005
HEIGHT = 0.03  # F/T sensor above the sole (strider.toml)


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def standing_still(model: RobotModel) -> RobotState:
    state = RobotState.create()
    state.joints.position_rad[:] = model.description.standing_positions()
    state.sensors.imu.accel_m_s2[:] = (0.0, 0.0, 9.81)
    return state


def load(
    sensor: ForceTorqueState, vertical_n: float, cop_in_sensor_xy: tuple[float, float]
) -> None:
    """The wrench of a vertical force through a point of the sole (sensor axes)."""
    point = np.array([cop_in_sensor_xy[0], cop_in_sensor_xy[1], -HEIGHT])
    sensor.force_n[:] = (0.0, 0.0, vertical_n)
    sensor.torque_nm[:] = np.cross(point, sensor.force_n)


def test_cop_per_foot_combined_and_without_contact(model: RobotModel) -> None:
    estimator = StateEstimator(model)
    state = standing_still(model)
    left, right = state.sensors.ft_left, state.sensors.ft_right
    load(left, 300.0, (0.02, 0.01))
    load(right, 100.0, (-0.01, 0.0))
    for _ in range(10):
        estimator.update(state, DT)
    e, soles = state.estimate, estimator.odometry.sole_in_world_m
    # Standing, the feet are level and aligned with the world axes.
    assert np.allclose(e.cop_left_in_world_m, soles[LEFT, :2] + [0.02, 0.01], atol=1e-9)
    assert np.allclose(e.cop_right_in_world_m, soles[RIGHT, :2] + [-0.01, 0.0], atol=1e-9)
    expected = 0.75 * e.cop_left_in_world_m + 0.25 * e.cop_right_in_world_m
    assert np.allclose(e.cop_measured_in_world_m, expected, atol=1e-9)
    # At rest the DCM is the CoM, which stands over the feet's midpoint within 1 mm.
    assert np.allclose(e.dcm_in_world_m, e.com_position_in_world_m[:2], atol=1e-9)
    assert np.allclose(e.com_position_in_world_m[:2], 0.0, atol=1e-3)
    assert np.allclose(e.com_velocity_in_world_m_s, 0.0, atol=1e-9)

    # The right foot unloads: at once its "CoP" is its sole centre and the combined one the
    # left foot's; it lifts off lift_off_cycles later.
    load(right, 0.0, (0.0, 0.0))
    for _ in range(estimator.config.contact.lift_off_cycles):
        estimator.update(state, DT)
        assert np.allclose(e.cop_right_in_world_m, soles[RIGHT, :2])
        assert np.allclose(e.cop_measured_in_world_m, e.cop_left_in_world_m)
    assert estimator.contacts.in_contact == [True, False]

    # No foot carrying weight: the combined CoP keeps its last value, also after lift-off.
    held = e.cop_measured_in_world_m.copy()
    load(left, 0.0, (0.0, 0.0))
    for _ in range(estimator.config.contact.lift_off_cycles):
        estimator.update(state, DT)
        assert np.array_equal(e.cop_measured_in_world_m, held)
    assert estimator.contacts.count == 0


def test_reset_starts_over_from_the_configured_feet(model: RobotModel) -> None:
    config = EstimatorConfig(odometry=OdometryConfig(initial_feet_midpoint_xy_m=(2.0, 1.0)))
    estimator = StateEstimator(model, model.description, config)
    state = standing_still(model)
    load(state.sensors.ft_left, 220.0, (0.0, 0.0))
    load(state.sensors.ft_right, 220.0, (0.0, 0.0))
    estimator.update(state, DT)
    assert np.allclose(state.estimate.com_position_in_world_m[:2], (2.0, 1.0), atol=1e-3)
    estimator.odometry.anchor_in_world_m[:, 0] += 0.5  # as if the robot had walked
    estimator.update(state, DT)
    assert state.estimate.com_position_in_world_m[0] > 2.0 + 1e-3
    estimator.reset()
    estimator.update(state, DT)
    assert np.allclose(state.estimate.com_position_in_world_m[:2], (2.0, 1.0), atol=1e-3)
    # The pinocchio velocity of the estimate: at rest, zero.
    assert np.allclose(estimator.v, 0.0, atol=1e-9)


def test_rejects_a_description_without_left_and_right_feet(model: RobotModel) -> None:
    description = model.description
    feet = tuple(dataclasses.replace(f, side=f"{f.side}_front") for f in description.feet)
    with pytest.raises(FirmwareError, match="must have feet"):
        StateEstimator(model, dataclasses.replace(description, feet=feet))


def test_a_rotated_imu_mounting_gives_the_pelvis_orientation_and_rate() -> None:
    """An IMU mounted rolled 0.3 rad and yawed 0.5 rad in the pelvis: the pelvis standing
    level and turning about the vertical at 0.2 rad/s comes out as such."""
    base = RobotModel().description
    frames = tuple(
        dataclasses.replace(f, origin_rpy_rad=(0.3, 0.0, 0.5)) if f.name == base.imu.frame else f
        for f in base.frames
    )
    model = RobotModel(dataclasses.replace(base, frames=frames))
    mounting = pin.rpy.rpyToMatrix(0.3, 0.0, 0.5)  # IMU axes -> pelvis axes
    estimator = StateEstimator(model)
    state = standing_still(model)
    imu = state.sensors.imu
    imu.quaternion_wxyz[:] = pin.Quaternion(mounting).coeffs()[[3, 0, 1, 2]]
    imu.accel_m_s2[:] = mounting.T @ [0.0, 0.0, 9.81]
    imu.gyro_rad_s[:] = mounting.T @ [0.0, 0.0, 0.2]
    load(state.sensors.ft_left, 220.0, (0.0, 0.0))
    load(state.sensors.ft_right, 220.0, (0.0, 0.0))
    estimator.update(state, DT)
    yaw = 0.2 * DT
    assert np.allclose(estimator.pelvis_quaternion_wxyz, [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])
    assert np.allclose(estimator.pelvis_angular_velocity_rad_s, [0.0, 0.0, 0.2])
    # Level pelvis: the feet stand flat, side by side.
    soles = estimator.odometry.sole_in_world_m
    assert np.allclose(soles[:, 2], 0.0, atol=1e-6)


def test_package_boundary_no_pybullet_no_sim_bus() -> None:
    """firmware_py.estimation never imports the plant's world (DESIGN.md)."""
    code = (
        "import sys, firmware_py.estimation; "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('pybullet', 'sim_bus')))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip().splitlines()[-1] == "[]"
