"""The CoM Kalman filter on synthetic LIP trajectories with noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_py.estimation.com_filter import ComStateFilter
from firmware_py.estimation.config import ComFilterConfig, EstimatorConfig
from firmware_py.estimation.kalman import (
    ACCELERATION,
    POSITION,
    VELOCITY,
    ComKalmanFilter,
    clip_like_numpy,
    constant_acceleration_model,
)

DT = 0.005
OMEGA = EstimatorConfig().lip_omega_per_s


def lip_walk(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A walking-like LIP trajectory: forward at 0.2 m/s with a surge, lateral sway.

    Position, velocity, acceleration (n x 3, z constant at 0.65 m) and the CoP (n x 2) that
    makes it a LIP motion: p = c - c_ddot / omega^2.
    """
    f = 1.0 / 1.5  # one gait cycle (two steps) per 1.5 s
    w = 2 * math.pi * f
    c = np.stack([0.2 * t + 0.01 * np.sin(2 * w * t), 0.04 * np.sin(w * t), 0.65 + 0 * t], 1)
    v = np.stack([0.2 + 0.02 * w * np.cos(2 * w * t), 0.04 * w * np.cos(w * t), 0 * t], 1)
    a = np.stack([-0.04 * w * w * np.sin(2 * w * t), -0.04 * w * w * np.sin(w * t), 0 * t], 1)
    cop = c[:, :2] - a[:, :2] / OMEGA**2
    return c, v, a, cop


def test_discrete_model_is_the_white_jerk_integral() -> None:
    """Q = integral of e^(A s) B q B^T e^(A^T s) ds over the step, computed numerically."""
    dt, q = 0.005, 100.0
    transition, noise = np.zeros((3, 3)), np.zeros((3, 3))
    constant_acceleration_model(dt, q, transition, noise)
    s = np.linspace(0.0, dt, 20001)
    g = np.stack([s**2 / 2, s, np.ones_like(s)], 1)  # e^(A s) B for the jerk input
    numeric = np.trapezoid(g[:, :, None] * g[:, None, :], s, axis=0) * q
    assert np.allclose(noise, numeric, rtol=1e-6, atol=0)
    assert np.allclose(transition, [[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]])


def test_tracks_a_lip_walk_from_noisy_position_and_acceleration() -> None:
    rng = np.random.default_rng(11)
    t = np.arange(0, 6.0, DT)
    c, v, a, _ = lip_walk(t)
    position_std, acceleration_std = 0.002, 0.3
    kf = ComKalmanFilter(2, 100.0, (0.01, 0.1, 1.0))
    estimates = np.zeros((len(t), 3, 2))
    for k in range(len(t)):
        z_position = c[k, :2] + rng.normal(0, position_std, 2)
        z_acceleration = a[k, :2] + rng.normal(0, acceleration_std, 2)
        if k == 0:
            kf.reset(z_position)
        else:
            kf.predict(DT)
        kf.update(POSITION, z_position, position_std**2)
        kf.update(ACCELERATION, z_acceleration, acceleration_std**2)
        estimates[k] = kf.state
    settled = slice(200, None)  # after 1 s
    position_rms = np.sqrt(np.mean((estimates[settled, POSITION] - c[settled, :2]) ** 2))
    velocity_rms = np.sqrt(np.mean((estimates[settled, VELOCITY] - v[settled, :2]) ** 2))
    velocity_max = np.max(np.abs(estimates[settled, VELOCITY] - v[settled, :2]))
    dcm_error = (estimates[settled, POSITION] + estimates[settled, VELOCITY] / OMEGA) - (
        c[settled, :2] + v[settled, :2] / OMEGA
    )
    print(f"position rms {position_rms * 1e3:.2f} mm, velocity rms {velocity_rms:.4f} m/s")
    assert position_rms < 0.5 * position_std  # better than one measurement
    assert velocity_rms < 0.01 and velocity_max < 0.03
    assert np.max(np.abs(dcm_error)) < 0.01
    # The covariance stays symmetric positive definite.
    assert np.allclose(kf.covariance, kf.covariance.T)
    assert np.all(np.linalg.eigvalsh(kf.covariance) > 0)


def test_lip_acceleration_measurement_alone_tracks_the_walk() -> None:
    """No IMU: the kinematic CoM and omega^2 (c - p) with the measured CoP."""
    rng = np.random.default_rng(5)
    t = np.arange(0, 6.0, DT)
    c, v, _, cop = lip_walk(t)
    config = ComFilterConfig(imu_acceleration_std_m_s2=None, lip_acceleration_std_m_s2=0.5)
    com = ComStateFilter(config)
    errors = []
    for k in range(len(t)):
        measured = c[k] + rng.normal(0, 0.002, 3)
        com.update(measured, np.zeros(3), np.zeros(3), cop[k] + rng.normal(0, 0.002, 2), OMEGA, DT)
        errors.append(com.velocity_m_s[:2] - v[k, :2])
    velocity_rms = np.sqrt(np.mean(np.square(errors[200:])))
    assert velocity_rms < 0.015


def test_imu_acceleration_is_carried_from_the_pelvis_to_the_com() -> None:
    """The pelvis swings relative to the CoM (the legs move): the IMU reads the pelvis's
    acceleration; with the kinematic rate of (CoM - IMU) the filter still gets the CoM's."""
    t = np.arange(0, 4.0, DT)
    c, v, a, cop = lip_walk(t)
    w = 2 * math.pi * 1.5
    offset_rate = np.stack([0.03 * w * np.cos(w * t), 0 * t, 0.01 * w * np.cos(w * t)], 1)
    offset_acceleration = np.stack(
        [-0.03 * w * w * np.sin(w * t), 0 * t, -0.01 * w * w * np.sin(w * t)], 1
    )
    imu_acceleration = a - offset_acceleration
    errors = {}
    for carried in (True, False):
        com = ComStateFilter(ComFilterConfig(position_std_m=0.01, imu_acceleration_std_m_s2=0.1))
        worst = 0.0
        for k in range(len(t)):
            rate = offset_rate[k] if carried else np.zeros(3)
            com.update(c[k], rate, imu_acceleration[k], cop[k], OMEGA, DT)
            if k > 200:
                worst = max(worst, float(np.max(np.abs(com.velocity_m_s - v[k]))))
        errors[carried] = worst
    print(f"max velocity error carried {errors[True]:.4f}, not carried {errors[False]:.4f} m/s")
    assert errors[True] < 0.01 < errors[False]


@pytest.mark.parametrize("columns", [1, 2])
def test_a_direct_measurement_pulls_the_state_by_the_kalman_gain(columns: int) -> None:
    kf = ComKalmanFilter(columns, 100.0, (0.1, 0.1, 0.1))
    kf.reset(np.zeros(columns))
    kf.update(POSITION, np.full(columns, 1.0), 0.01)  # prior variance 0.01: halfway
    assert np.allclose(kf.state[POSITION], 0.5)
    assert kf.covariance[0, 0] == pytest.approx(0.005)


def _velocity_errors(gate: float | None, spike: float, push: float) -> tuple[float, float]:
    """Constant 0.2 m/s walk; one acceleration sample of ``spike`` [m/s^2] at 1 s (an impact)
    then, from 2 s, a sustained ``push`` [m/s^2]. Returns the worst velocity error within
    50 ms of the spike and the velocity error 60 ms into the push [m/s]."""
    kf = ComKalmanFilter(1, 100.0, (0.01, 0.1, 1.0))
    kf.reset(np.zeros(1))
    kf.state[VELOCITY] = 0.2
    position, velocity, after_spike = 0.0, 0.2, 0.0
    for k in range(int(2.06 / DT)):
        t = k * DT
        acceleration = push if t >= 2.0 else 0.0
        position += velocity * DT + 0.5 * acceleration * DT * DT
        velocity += acceleration * DT
        kf.predict(DT)
        kf.update(POSITION, np.array([position]), 0.002**2)
        measured = acceleration + (spike if k == int(1.0 / DT) else 0.0)
        kf.update(ACCELERATION, np.array([measured]), 1.0, gate)
        if 1.0 <= t <= 1.05:
            after_spike = max(after_spike, abs(float(kf.state[VELOCITY, 0]) - velocity))
    return after_spike, abs(float(kf.state[VELOCITY, 0]) - velocity)


def test_the_acceleration_gate_clips_an_impact_spike_but_passes_a_push() -> None:
    """A landing's 18 m/s^2 one-sample spike: the clipped update keeps the velocity error to
    a third of the plain update's; a 100 N push (2.2 m/s^2 sustained) is tracked alike."""
    gated_spike, gated_push = _velocity_errors(3.0, 18.0, 2.2)
    plain_spike, plain_push = _velocity_errors(None, 18.0, 2.2)
    assert plain_spike > 0.03
    assert gated_spike < plain_spike / 3.0
    assert gated_push == pytest.approx(plain_push, rel=0.05, abs=1e-3)


def test_state_filter_passes_the_configured_gate() -> None:
    """ComStateFilter's IMU acceleration update is clipped at ``acceleration_gate_sigma``."""
    errors = {}
    for gate in (3.0, None):
        f = ComStateFilter(ComFilterConfig(acceleration_gate_sigma=gate))
        zero, worst = np.zeros(3), 0.0
        for k in range(170):
            spike = np.array([20.0, 0.0, 0.0]) if k == 150 else zero
            f.update(np.array([0.0, 0.0, 0.65]), zero, spike, None, OMEGA, DT)
            worst = max(worst, abs(float(f.velocity_m_s[0])))
        errors[gate] = worst
    assert errors[None] > 0.03 and errors[3.0] < errors[None] / 3.0


def test_shift_moves_the_position_and_leaves_velocity_and_acceleration() -> None:
    f = ComStateFilter(ComFilterConfig())
    f.shift(np.array([1.0, 1.0, 1.0]))  # before the first update: nothing to move
    zero = np.zeros(3)
    for _ in range(50):
        f.update(np.array([0.1, 0.2, 0.65]), zero, zero, None, OMEGA, DT)
    before = (f.position_m.copy(), f.velocity_m_s.copy(), f.acceleration_m_s2.copy())
    f.shift(np.array([0.004, -0.002, 0.001]))
    assert np.allclose(f.position_m, before[0] + [0.004, -0.002, 0.001], atol=1e-15)
    assert np.array_equal(f.velocity_m_s, before[1])
    assert np.array_equal(f.acceleration_m_s2, before[2])
    # The next measurement agrees with the shifted position: no velocity kick.
    f.update(np.array([0.104, 0.198, 0.651]), zero, zero, None, OMEGA, DT)
    assert np.allclose(f.velocity_m_s, before[1], atol=1e-3)


def _numpy_update(state: np.ndarray, p: np.ndarray, component: int, z: np.ndarray,
                  variance: float, gate: float | None) -> None:
    """The Kalman update written with numpy arrays: ``K = P_c / s``, ``x += K e``,
    ``P -= K P_c`` (``e`` clipped to ``gate`` sigmas)."""
    s = float(p[component, component]) + variance
    gain = p[:, component : component + 1] / s
    innovation = (z - state[component])[None, :]
    if gate is not None:
        innovation = np.clip(innovation, -gate * s**0.5, gate * s**0.5)
    state += gain * innovation
    p -= gain * p[component : component + 1, :]


@pytest.mark.parametrize("columns", [1, 2])
@pytest.mark.parametrize("gate", [None, 1.0])
def test_the_update_is_the_numpy_update_bit_for_bit(columns: int, gate: float | None) -> None:
    rng = np.random.default_rng(columns)
    kf = ComKalmanFilter(columns, 100.0, (0.1, 0.2, 0.3))
    kf.reset(rng.normal(size=columns))
    state, covariance = kf.state.copy(), kf.covariance.copy()
    for k in range(200):
        kf.predict(DT)
        state, covariance = kf.state.copy(), kf.covariance.copy()
        component = (POSITION, ACCELERATION, VELOCITY)[k % 3]
        z = rng.normal(size=columns) * (10.0 if k % 7 == 0 else 0.1)
        kf.update(component, z, 0.01 + 0.001 * k, gate)
        _numpy_update(state, covariance, component, z, 0.01 + 0.001 * k, gate)
        assert np.array_equal(kf.state, state) and np.array_equal(kf.covariance, covariance)


@pytest.mark.parametrize("value", [-2.0, -1.0, 0.5, 1.0, 3.0, math.inf, -math.inf, math.nan])
def test_clip_like_numpy(value: float) -> None:
    expected = float(np.clip(value, -1.0, 1.0))
    got = clip_like_numpy(value, -1.0, 1.0)
    assert got == expected or (math.isnan(got) and math.isnan(expected))
