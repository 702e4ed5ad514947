"""The stance soles' tilt correction: the attitude is pulled to a flat, loaded sole's up."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.estimation.config import LevelConfig
from firmware_py.estimation.contact import SIDES
from firmware_py.estimation.quaternion import rotation_from_quaternion_wxyz
from firmware_py.estimation.stance_tilt import StanceTilt
from firmware_py.model import RobotModel

DT = 0.005
HEIGHT_M = 0.05  # the F/T frame above the sole (the standing pose's)


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def _sole_up_in_imu(model: RobotModel) -> np.ndarray:
    """The soles' mean z axis in IMU axes for the standing posture (FK on model.data)."""
    q = model.neutral_configuration()
    model.index.joints_into_q(np.array(model.description.standing_positions()), q)
    model.update_kinematics(q)
    placements = model.data.oMf
    up = sum(placements[model.sole_frame_id[s]].rotation[:, 2] for s in SIDES)
    up = placements[model.imu_frame_id].rotation.T @ up
    return up / np.linalg.norm(up)


def _believed_up(q_wxyz: np.ndarray) -> np.ndarray:
    return rotation_from_quaternion_wxyz(q_wxyz, np.zeros((3, 3))).T @ np.array([0.0, 0.0, 1.0])


def _feet(*feet: tuple[float, tuple[float, float]]) -> tuple[tuple[float, float], np.ndarray]:
    """The stance tilt's inputs for (force [N], CoP on the sole [m]) per foot: the forces and
    the CoPs in each sensor frame (the sole plane HEIGHT_M below it)."""
    cops = np.array([[x, y, -HEIGHT_M] for _, (x, y) in feet])
    return (feet[0][0], feet[1][0]), cops


def _tilt(model: RobotModel, config: LevelConfig) -> StanceTilt:
    return StanceTilt(config, model, SIDES, ((0.1, 0.055), (0.1, 0.055)))


def test_a_flat_loaded_sole_pulls_the_tilt_at_the_gain_and_keeps_the_heading(model) -> None:
    tilt = _tilt(model, LevelConfig(stance_tilt_gain_per_s=2.0))
    kinematic_up = _sole_up_in_imu(model)
    q = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, math.radians(0.5), 0.3)).coeffs()[[3, 0, 1, 2]]
    q = np.array(q)
    start = math.acos(float(_believed_up(q) @ kinematic_up))
    forces, cops = _feet((220.0, (0.01, -0.005)), (5.0, (0.0, 0.0)))  # one foot loaded
    yaw = math.atan2(*rotation_from_quaternion_wxyz(q, np.zeros((3, 3)))[[1, 0], 0])
    for _ in range(100):  # 0.5 s: e^-1 of the error left at 2/s
        assert tilt.update(q, forces, cops, DT)
    left = math.acos(min(1.0, float(_believed_up(q) @ kinematic_up)))
    assert tilt.flat == [True, False]
    assert left == pytest.approx(start * math.exp(-1.0), rel=0.05)
    new_yaw = math.atan2(*rotation_from_quaternion_wxyz(q, np.zeros((3, 3)))[[1, 0], 0])
    assert new_yaw == pytest.approx(yaw, abs=2e-3)


@pytest.mark.parametrize(
    ("force_n", "cop"), [(220.0, (0.07, 0.0)), (220.0, (0.0, -0.04)), (60.0, (0.0, 0.0))],
    ids=["rolling-on-the-toe", "rolling-on-the-edge", "barely-loaded"],
)
def test_no_correction_from_a_rolling_or_light_sole(model, force_n, cop) -> None:
    tilt = _tilt(model, LevelConfig())
    _sole_up_in_imu(model)
    q = np.array([0.999, 0.03, 0.0, 0.0])
    q /= np.linalg.norm(q)
    before = q.copy()
    forces, cops = _feet((force_n, cop), (force_n, cop))
    assert not tilt.update(q, forces, cops, DT)
    assert np.array_equal(q, before) and tilt.flat == [False, False]


def test_gain_zero_turns_it_off(model) -> None:
    tilt = _tilt(model, LevelConfig(stance_tilt_gain_per_s=0.0))
    _sole_up_in_imu(model)
    q = np.array([0.999, 0.03, 0.0, 0.0])
    q /= np.linalg.norm(q)
    forces, cops = _feet((220.0, (0.0, 0.0)), (220.0, (0.0, 0.0)))
    assert not tilt.update(q, forces, cops, DT)
    assert tilt.corrections == 0
