"""The IMU attitude filter on synthetic data: tilt convergence, yaw from the gyro only, bias."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from firmware_py.estimation.attitude import AttitudeFilter, acceleration_in_world_m_s2
from firmware_py.estimation.config import AttitudeConfig
from firmware_py.estimation.quaternion import (
    integrate_quaternion_wxyz,
    quaternion_from_tilt_wxyz,
    quaternion_multiply_wxyz,
    rotation_from_quaternion_wxyz,
)

G = 9.81
DT = 0.005


def quaternion(axis: tuple[float, float, float], angle_rad: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.array([math.cos(angle_rad / 2), *(math.sin(angle_rad / 2) * a)])


def angle_deg(u: np.ndarray, v: np.ndarray) -> float:
    """Angle [deg] between two vectors (atan2: exact near zero, where acos is not)."""
    return math.degrees(math.atan2(float(np.linalg.norm(np.cross(u, v))), float(u @ v)))


def angle_between_deg(a: np.ndarray, b: np.ndarray) -> float:
    """Angle [deg] of the rotation between two unit quaternions (w, x, y, z)."""
    relative = quaternion_multiply_wxyz(a * np.array([1, -1, -1, -1]), b, np.zeros(4))
    return math.degrees(2.0 * math.atan2(float(np.linalg.norm(relative[1:])), abs(relative[0])))


def tilt_deg(q: np.ndarray, truth: np.ndarray) -> float:
    """Angle [deg] between the believed and the true up axis (yaw does not count)."""
    up = rotation_from_quaternion_wxyz(q, np.zeros((3, 3)))[2]
    true_up = rotation_from_quaternion_wxyz(truth, np.zeros((3, 3)))[2]
    return angle_deg(up, true_up)


def yaw_deg(q: np.ndarray) -> float:
    w, x, y, z = q
    return math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def static_reading(truth: np.ndarray) -> np.ndarray:
    """Specific force of an IMU at rest with orientation ``truth``: R^T (0, 0, g)."""
    return rotation_from_quaternion_wxyz(truth, np.zeros((3, 3))).T @ np.array([0, 0, G])


def test_quaternion_helpers_agree_with_rotation_matrices() -> None:
    a, b = quaternion((1, 2, 3), 0.7), quaternion((-1, 0, 2), -1.1)
    r = lambda q: rotation_from_quaternion_wxyz(q, np.zeros((3, 3)))  # noqa: E731
    product = quaternion_multiply_wxyz(a, b, np.zeros(4))
    assert np.allclose(r(product), r(a) @ r(b))
    assert np.allclose(r(a) @ r(a).T, np.eye(3))
    # Integrating a constant body rate for 1 s turns by |w| about w.
    q = np.array([1.0, 0, 0, 0])
    for _ in range(200):
        integrate_quaternion_wxyz(q, 0.3, -0.2, 0.5, DT)
    assert np.allclose(q, quaternion((0.3, -0.2, 0.5), math.sqrt(0.38)), atol=1e-12)
    tilt = quaternion_from_tilt_wxyz(static_reading(a), 0.0, np.zeros(4))
    assert tilt_deg(tilt, a) < 1e-9 and abs(yaw_deg(tilt)) < 1e-9
    # At rest, the acceleration in world is zero.
    assert np.allclose(acceleration_in_world_m_s2(a, static_reading(a), G, np.zeros(3)), 0)


def test_converges_from_a_tilted_start_at_the_tilt_gain_rate() -> None:
    """Started 10 deg off in roll and pitch, the error decays as exp(-gain t)."""
    config = AttitudeConfig(startup_s=0.0, bias_gain_per_s2=0.0)
    truth = quaternion((0, 0, 1), 0.4)  # level, yawed
    wrong = quaternion_multiply_wxyz(truth, quaternion((1, 1, 0), math.radians(10)), np.zeros(4))
    attitude = AttitudeFilter(config, G)
    attitude.reset(wrong)
    force, zero = static_reading(truth), np.zeros(3)
    errors = []
    for _ in range(int(4.0 / DT)):
        attitude.update(zero, force, truth, DT)
        errors.append(tilt_deg(attitude.quaternion_wxyz, truth))
    at_time_constant = errors[round(1.0 / config.tilt_gain_per_s / DT) - 1]
    assert at_time_constant == pytest.approx(10.0 * math.exp(-1.0), rel=0.05)
    assert errors[-1] < 10.0 * math.exp(-0.5 * 4.0) * 1.05
    # The correction turns only about the horizontal error axis: what remains of the whole
    # rotation error is the tilt, no heading error was introduced.
    assert angle_between_deg(attitude.quaternion_wxyz, truth) == pytest.approx(errors[-1], abs=1e-6)


def test_startup_window_converges_fast_and_calibrates_the_gyro_with_noise() -> None:
    """Standing still, tilted 15 deg, noisy and biased gyro and accelerometer: the start-up
    gain removes the tilt error and the gyro's mean becomes the bias, yaw included."""
    rng = np.random.default_rng(3)
    truth = quaternion((1, -2, 0), math.radians(15))
    bias = np.array([0.006, -0.004, 0.005])
    attitude = AttitudeFilter(AttitudeConfig(), G)
    attitude.reset(np.array([1.0, 0, 0, 0]))
    force = static_reading(truth)
    for _ in range(int(5.0 / DT)):
        gyro = bias + rng.normal(0, 0.004, 3)
        accel = force + rng.normal(0, 0.03, 3)
        attitude.update(gyro, accel, truth, DT)
    assert tilt_deg(attitude.quaternion_wxyz, truth) < 0.2
    assert np.allclose(attitude.gyro_bias_rad_s, bias, atol=0.001)
    # The calibrated bias keeps yaw from drifting: 5 s of a 0.005 rad/s bias would be 1.4 deg.
    assert abs(yaw_deg(attitude.quaternion_wxyz) - yaw_deg(truth)) < 0.3


def test_yaw_follows_the_gyro_and_the_tilt_stays_level() -> None:
    attitude = AttitudeFilter(AttitudeConfig(), G)
    attitude.reset(np.array([1.0, 0, 0, 0]))
    truth = np.array([1.0, 0, 0, 0])
    for _ in range(int(2.0 / DT)):
        # Turning about the vertical at 0.5 rad/s; a still IMU's accelerometer reads +g.
        attitude.update(np.array([0.0, 0.0, 0.5]), static_reading(truth), truth, DT)
        integrate_quaternion_wxyz(truth, 0.0, 0.0, 0.5, DT)
    assert yaw_deg(attitude.quaternion_wxyz) == pytest.approx(math.degrees(1.0), abs=1e-6)
    assert angle_between_deg(attitude.quaternion_wxyz, truth) < 1e-6


def test_learns_the_horizontal_gyro_bias_after_startup() -> None:
    config = AttitudeConfig(startup_s=0.0, bias_gain_per_s2=0.5, tilt_gain_per_s=1.0)
    attitude = AttitudeFilter(config, G)
    truth = np.array([1.0, 0, 0, 0])
    attitude.reset(truth)
    bias = np.array([0.01, -0.008, 0.0])
    for _ in range(int(20.0 / DT)):
        attitude.update(bias, static_reading(truth), truth, DT)
    assert np.allclose(attitude.gyro_bias_rad_s, bias, atol=5e-4)
    assert tilt_deg(attitude.quaternion_wxyz, truth) < 0.01


def test_no_tilt_correction_while_the_body_accelerates() -> None:
    """A 2 m/s^2 forward acceleration makes the accelerometer look tilted by 11.5 deg; with
    that acceleration known, the gate holds the correction off."""
    config = AttitudeConfig(startup_s=0.0)
    truth = np.array([1.0, 0, 0, 0])
    accelerating = np.array([2.0, 0.0, G])  # R^T (a - g) for a = (2, 0, 0)
    runs = {}
    for gated in (False, True):
        attitude = AttitudeFilter(config, G)
        attitude.reset(truth)
        estimate = np.array([2.0, 0.0, 0.0]) if gated else None
        for _ in range(int(0.2 / DT)):
            attitude.update(np.zeros(3), accelerating, truth, DT, estimate)
        runs[gated] = tilt_deg(attitude.quaternion_wxyz, truth)
    assert runs[False] > 0.9  # 11.5 deg * (1 - exp(-0.45 / s * 0.2 s))
    assert runs[True] == 0.0


def test_initialises_from_the_imu_or_waits_for_gravity() -> None:
    truth = quaternion((0.3, 1, 0.2), 0.3)
    from_imu = AttitudeFilter(AttitudeConfig(), G)
    from_imu.update(np.zeros(3), np.zeros(3), truth, DT)  # free fall: the IMU's own is used
    assert angle_between_deg(from_imu.quaternion_wxyz, truth) < 1e-9
    config = dataclasses.replace(AttitudeConfig(), initial_orientation_from_imu=False)
    from_accel = AttitudeFilter(config, G)
    from_accel.update(np.zeros(3), np.zeros(3), truth, DT)
    assert not from_accel.initialised  # in free fall the accelerometer tells nothing
    from_accel.update(np.zeros(3), static_reading(truth), truth, DT)
    assert from_accel.initialised
    assert tilt_deg(from_accel.quaternion_wxyz, truth) < 1e-6
    assert abs(yaw_deg(from_accel.quaternion_wxyz)) < 1e-6


def test_no_gyro_calibration_if_the_robot_moves_during_startup() -> None:
    attitude = AttitudeFilter(AttitudeConfig(startup_s=0.5, still_gyro_rad_s=0.05), G)
    truth = np.array([1.0, 0, 0, 0])
    attitude.reset(truth)
    for k in range(int(1.0 / DT)):
        gyro = np.array([0.0, 0.0, 0.2 if k == 10 else 0.01])  # one real turn among the bias
        attitude.update(gyro, static_reading(truth), truth, DT)
    assert attitude.gyro_bias_rad_s[2] == 0.0  # not observable by tilt, and not calibrated


def test_learned_bias_is_clamped() -> None:
    config = AttitudeConfig(startup_s=0.0, bias_gain_per_s2=2.0, max_bias_rad_s=0.02)
    attitude = AttitudeFilter(config, G)
    truth = np.array([1.0, 0, 0, 0])
    attitude.reset(truth)
    for _ in range(int(10.0 / DT)):
        attitude.update(np.array([0.1, 0.0, 0.0]), static_reading(truth), truth, DT)
    assert attitude.gyro_bias_rad_s[0] == pytest.approx(0.02)


def test_no_tilt_correction_when_the_specific_force_is_not_gravity() -> None:
    """An impact doubles the specific force (and tilts it): outside the norm gate it is
    ignored; at g it corrects."""
    config = AttitudeConfig(startup_s=0.0, accel_gate_m_s2=2.0)
    truth = np.array([1.0, 0, 0, 0])
    results = []
    for scale in (2.0, 1.0):
        attitude = AttitudeFilter(config, G)
        attitude.reset(quaternion((1, 0, 0), math.radians(5)))
        for _ in range(int(0.5 / DT)):
            attitude.update(np.zeros(3), scale * static_reading(truth), truth, DT)
        results.append(tilt_deg(attitude.quaternion_wxyz, truth))
    assert results[0] == pytest.approx(5.0, abs=1e-9)
    assert results[1] < 5.0 * math.exp(-0.5 * 0.5) * 1.01
