"""Accelerometer level calibration: the bias from the kinematic up while standing still."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_py.estimation.config import EstimatorConfigError, LevelConfig
from firmware_py.estimation.level import LevelCalibration
from firmware_py.estimation.quaternion import (
    align_up_wxyz,
    align_yaw_wxyz,
    rotation_from_quaternion_wxyz,
)

G = 9.81
DT = 0.005
CONFIG = LevelConfig(settle_s=0.2, duration_s=0.3)


def _stand(calibration: LevelCalibration, up: np.ndarray, bias: np.ndarray, cycles: int,
           rng: np.random.Generator, gyro: float = 0.004, forces: tuple[float, float] = (220.0,
           220.0)) -> list[int]:
    """Still cycles: specific force g up + bias + noise; the cycles that completed."""
    done = []
    for k in range(cycles):
        f = G * up + bias + rng.normal(0.0, 0.03, 3)
        rate = np.array([gyro, 0.0, 0.0])
        if calibration.update(f, rate, up, forces[0], forces[1], DT):
            done.append(k)
    return done


def test_still_stand_learns_the_bias_once_after_settling_and_averaging() -> None:
    rng = np.random.default_rng(3)
    up = np.array([0.03, -0.02, 1.0])
    up /= np.linalg.norm(up)
    bias = np.array([0.08, -0.05, 0.02])
    calibration = LevelCalibration(CONFIG, G)
    done = _stand(calibration, up, bias, 200, rng)
    assert done == [round((0.2 + 0.3) / DT) - 1]  # once, at 0.5 s
    assert np.allclose(calibration.bias_m_s2, bias, atol=0.01)
    assert np.allclose(calibration.up_in_imu, up, atol=1e-9)
    calibration.reset()
    assert not calibration.done and not calibration.bias_m_s2.any()


def test_motion_or_an_unloaded_foot_restarts_the_wait() -> None:
    rng = np.random.default_rng(4)
    up, bias = np.array([0.0, 0.0, 1.0]), np.array([0.05, 0.0, 0.0])
    calibration = LevelCalibration(CONFIG, G)
    assert _stand(calibration, up, bias, 90, rng) == []
    assert _stand(calibration, up, bias, 1, rng, gyro=0.1) == []  # it moved
    assert calibration.elapsed_s == 0.0
    assert _stand(calibration, up, bias, 90, rng) == []
    assert _stand(calibration, up, bias, 1, rng, forces=(220.0, 40.0)) == []  # one foot light
    assert _stand(calibration, up, bias, 100, rng) == [99]


def test_a_result_too_large_for_a_bias_is_refused_and_disabled_means_none() -> None:
    rng = np.random.default_rng(5)
    tilted_up = np.array([math.sin(0.1), 0.0, math.cos(0.1)])  # standing on a 6 deg slope
    level_up = np.array([0.0, 0.0, 1.0])
    calibration = LevelCalibration(CONFIG, G)
    # The kinematics say level, the accelerometer says 0.1 rad: 0.98 m/s^2 is not a bias.
    for _ in range(150):
        calibration.update(G * tilted_up, np.zeros(3), level_up, 220.0, 220.0, DT)
    assert not calibration.done and not calibration.bias_m_s2.any()
    off = LevelCalibration(LevelConfig(enabled=False), G)
    assert off.done
    assert _stand(off, level_up, np.array([0.1, 0.0, 0.0]), 200, rng) == []
    assert not off.bias_m_s2.any()


def test_config_is_validated() -> None:
    with pytest.raises(EstimatorConfigError, match=r"LevelConfig\.duration_s"):
        LevelConfig(duration_s=0.0)
    LevelConfig(settle_s=0.0)


def _random_orientation(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A random unit quaternion (w, x, y, z) and its rotation matrix."""
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return q, rotation_from_quaternion_wxyz(q, np.zeros((3, 3)))


def test_align_up_turns_the_believed_up_onto_the_kinematic_one_and_keeps_heading() -> None:
    rng = np.random.default_rng(6)
    for _ in range(20):
        q, before = _random_orientation(rng)
        target = before.T @ np.array([0.0, 0.0, 1.0]) + rng.normal(0.0, 0.02, 3)
        target /= np.linalg.norm(target)
        align_up_wxyz(q, target)
        after = rotation_from_quaternion_wxyz(q, np.zeros((3, 3)))
        assert np.allclose(after.T @ [0.0, 0.0, 1.0], target, atol=1e-12)
        assert abs(np.linalg.norm(q) - 1.0) < 1e-12
        # The least rotation: the frame turned by the tilt change only (~0.02 rad).
        angle = math.acos(min(1.0, (np.trace(before.T @ after) - 1.0) / 2.0))
        assert angle < 0.1


def test_align_yaw_points_the_forward_axis_at_world_x_and_keeps_the_up() -> None:
    rng = np.random.default_rng(8)
    for _ in range(20):
        q, before = _random_orientation(rng)
        forward = rng.normal(size=3)
        forward /= np.linalg.norm(forward)
        f_world = before @ forward
        removed = align_yaw_wxyz(q, forward)
        assert removed == pytest.approx(math.atan2(f_world[1], f_world[0]), abs=1e-12)
        after = rotation_from_quaternion_wxyz(q, np.zeros((3, 3)))
        turned = after @ forward
        assert abs(turned[1]) < 1e-12 and turned[0] > 0.0
        assert turned[2] == pytest.approx(f_world[2], abs=1e-12)  # a turn about world z only
        assert np.allclose(after.T @ [0.0, 0.0, 1.0], before.T @ [0.0, 0.0, 1.0], atol=1e-12)
        assert abs(np.linalg.norm(q) - 1.0) < 1e-12
    q = np.array([1.0, 0.0, 0.0, 0.0])
    assert align_yaw_wxyz(q, np.array([0.0, 0.0, 1.0])) == 0.0  # vertical: no heading
    assert np.array_equal(q, [1.0, 0.0, 0.0, 0.0])
