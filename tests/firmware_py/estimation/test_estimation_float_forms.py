"""The estimator's second pass of Python-float forms against the numpy (or earlier) forms they
replace, bit for bit, on random inputs with zeros, -0.0, large and tiny magnitudes: the
Kalman correction on float rows, the CoP helpers, the quaternion product, the push criteria,
the external-force observer's fused filter and offset, the inlined contact hysteresis, the
odometry's anchors and, through a whole estimator, the combined CoP, the sensor forces and
the attitude's rate."""

from __future__ import annotations

import math

import numpy as np
import pytest
from float_samples import draw, same

from firmware_py.estimation import StateEstimator
from firmware_py.estimation.config import ContactConfig, ExternalForceConfig
from firmware_py.estimation.contact import LEFT, RIGHT, FootContacts, contact_with_hysteresis
from firmware_py.estimation.cop import cop_xy_in_sensor_frame, weighted_mean_xy
from firmware_py.estimation.external_force import ExternalForceObserver, median_of_three
from firmware_py.estimation.kalman import ComKalmanFilter, clip_like_numpy, correct_rows
from firmware_py.estimation.odometry import LegOdometry
from firmware_py.estimation.push import dcm_error_xy_m, unexplained_dcm_rate_xy_m_s
from firmware_py.estimation.quaternion import quaternion_product
from firmware_py.model import RobotModel
from firmware_py.runtime.state import RobotState

DT = 0.005


def test_correct_rows_is_numpy_x_plus_k_e() -> None:
    """``x += K e`` on float rows (gated and not, one and two columns) is numpy's
    ``x + K[:, None] * e`` with ``e = clip(z - x[c])``."""
    rng = np.random.default_rng(11)
    for _ in range(3000):
        columns = int(rng.integers(1, 3))
        state, gain = draw(rng, (3, columns)), draw(rng, (3,))
        measurement = draw(rng, (columns,))
        component = int(rng.integers(0, 3))
        # the gate's bound is sigma * sqrt(variance) > 0 (at a zero bound clip_like_numpy
        # and np.clip differ in the sign of a zero: see test_clip_like_numpy_keeps_its_zeros)
        bound = math.inf if rng.random() < 0.5 else 10.0 ** float(rng.uniform(-8, 8))
        innovation = measurement - state[component]
        if bound != math.inf:
            innovation = np.clip(innovation, -bound, bound)
        plain = state + gain[:, None] * innovation[None, :]
        rows = state.tolist()
        correct_rows(rows, component, measurement.tolist(), tuple(gain.tolist()), bound)
        assert same(rows, plain)


def test_predicted_rows_and_set_rows_are_predict() -> None:
    """The steady path's prediction (float rows out, written back) is :meth:`predict`'s."""
    rng = np.random.default_rng(12)
    a, b = ComKalmanFilter(2, 40.0, (0.01, 0.1, 1.0)), ComKalmanFilter(2, 40.0, (0.01, 0.1, 1.0))
    for _ in range(500):
        start = draw(rng, (3, 2))
        a.state[:], b.state[:] = start, start
        dt = DT if rng.random() < 0.8 else 0.004
        a.predict(dt, covariance=False)
        rows = b.predicted_rows(dt)
        assert same(b.state, start)  # untouched until written back
        b.set_rows(rows)
        assert same(a.state, b.state)


def test_cop_helpers_are_the_numpy_scalar_forms() -> None:
    rng = np.random.default_rng(13)
    for _ in range(3000):
        f, tau = draw(rng, (3,)), draw(rng, (3,))
        if f[2] == 0.0:
            f[2] = 150.0
        d = float(abs(draw(rng, (1,))[0]))
        x, y = cop_xy_in_sensor_frame(*f.tolist(), *tau[0:2].tolist(), d)
        assert same((x, y), (-(tau[1] + f[0] * d) / f[2], (tau[0] - f[1] * d) / f[2]))
        a, b = draw(rng, (2,)), draw(rng, (2,))
        wa, wb = abs(draw(rng, (2,)))
        if wa + wb == 0.0:
            wb = 1.0
        plain = a * (wa / (wa + wb)) + b * (wb / (wa + wb))
        assert same(weighted_mean_xy(*a.tolist(), float(wa), *b.tolist(), float(wb)), plain)


def test_quaternion_product_is_the_numpy_scalar_form() -> None:
    rng = np.random.default_rng(14)
    for _ in range(3000):
        a, b = draw(rng, (4,)), draw(rng, (4,))
        plain = (
            a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
        )
        assert same(quaternion_product(a.tolist(), b.tolist()), plain)


def test_push_criteria_of_floats_are_the_array_forms() -> None:
    rng = np.random.default_rng(15)
    for _ in range(3000):
        dcm, desired, com, acc, cop = (draw(rng, (2,)) for _ in range(5))
        w = 3.0 + float(rng.random())
        difference = dcm - desired
        assert same(dcm_error_xy_m(*dcm.tolist(), *desired.tolist()),
                    math.hypot(difference[0], difference[1]))  # fmt: skip
        rate = acc / w - w * (com - cop)
        assert same(unexplained_dcm_rate_xy_m_s(*com.tolist(), *acc.tolist(), *cop.tolist(), w),
                    math.hypot(rate[0], rate[1]))  # fmt: skip


class EarlierObserver(ExternalForceObserver):
    """The filter and the offset as they were: numpy rows read back after each step."""

    def update(self, imu, rate, q, force, dt_s):  # type: ignore[no-untyped-def]
        if not self.started:
            np.copyto(self._previous_rate_m_s, rate)
            np.copyto(self._previous_momentum, q)
            self.started = True
            return
        a = (rate - self._previous_rate_m_s) / dt_s + imu
        inertial = self.mass_above_sensors_kg * a
        inertial[2] = self.mass_above_sensors_kg * (a[2] + self.gravity_m_s2)
        residual = (q - self._previous_momentum) / -dt_s - force + inertial
        np.copyto(self._previous_rate_m_s, rate)
        np.copyto(self._previous_momentum, q)
        np.copyto(self.residual_n, residual)
        one, two = self._residuals[0].copy(), self._residuals[1].copy()
        self._residuals[2], self._residuals[1], self._residuals[0] = two, one, residual
        gain = min(self.config.gain_per_s * dt_s, 1.0)
        for k in range(3):
            value = median_of_three(residual[k], one[k], two[k])
            self.raw_force_in_world_n[k] += gain * (value - self.raw_force_in_world_n[k])
        self.elapsed_s += dt_s
        d = self.raw_force_in_world_n[0:2] - self.bias_xy_n
        self._cycles += 1
        if self.elapsed_s <= self.config.bias_initial_s:
            self.bias_xy_n += (1.0 / self._cycles) * d
        elif math.hypot(d[0], d[1]) < self.config.bias_freeze_force_n:
            self.bias_xy_n += min(dt_s / self.config.bias_time_constant_s, 1.0) * d
        self.force_in_world_n[0:2] = self.raw_force_in_world_n[0:2] - self.bias_xy_n
        self.force_in_world_n[2] = self.raw_force_in_world_n[2]
        self.horizontal_n = math.hypot(*self.force_in_world_n[0:2])


def test_external_force_observer_is_the_numpy_form() -> None:
    """The fused filter (median inlined, f_hat and the offset handed on as floats) against
    numpy rows, through the running mean, the slow filter and its freeze."""
    fast = ExternalForceObserver(ExternalForceConfig(), 45.0, 0.6, 9.81)
    plain = EarlierObserver(ExternalForceConfig(), 45.0, 0.6, 9.81)
    rng = np.random.default_rng(16)
    for k in range(600):
        push = 60.0 if 300 <= k < 330 else 0.0
        imu, rate, q = draw(rng, (3,)) * 1e-3, draw(rng, (3,)) * 1e-3, draw(rng, (3,)) * 1e-3
        force = np.array([push, 0.0, 9.81 * 44.4]) + draw(rng, (3,)) * 1e-2
        for observer in (fast, plain):
            observer.update(imu, rate, q, force, DT)
        for name in ("force_in_world_n", "raw_force_in_world_n", "bias_xy_n", "residual_n"):
            assert same(getattr(fast, name), getattr(plain, name)), (k, name)
        assert same(fast.horizontal_n, plain.horizontal_n)


def test_inlined_hysteresis_is_contact_with_hysteresis() -> None:
    config = ContactConfig()
    contacts = FootContacts(config)
    rng = np.random.default_rng(17)
    state, below = [False, False], [0, 0]
    for _ in range(3000):
        forces = [float(v) for v in rng.choice([0.0, -0.0, config.off_force_n,
                                                config.on_force_n, 1e6], 2)
                  + rng.normal(0.0, 15.0, 2) * (rng.random(2) < 0.7)]  # fmt: skip
        contacts.update(forces[LEFT], forces[RIGHT])
        for i in (LEFT, RIGHT):
            before = state[i]
            now = contact_with_hysteresis(before, forces[i], config.on_force_n,
                                          config.off_force_n)  # fmt: skip
            if before and not now:
                below[i] += 1
                now = below[i] < config.lift_off_cycles
            if now:
                below[i] = 0 if forces[i] >= config.off_force_n else below[i]
            state[i] = now
            assert contacts.in_contact[i] == now
            assert contacts.touched_down[i] == (now and not before)
            weight = max(0.0, forces[i] - config.off_force_n) if now else 0.0
            assert same(contacts.support_weight[i], weight)


def checked_lighter_feet_follow(self, contacts, soles, base):  # type: ignore[no-untyped-def]
    """:meth:`LegOdometry._lighter_feet_follow`, its anchors checked against numpy's
    ``a + g ((b + r) - a)``."""
    before = self.anchor_in_world_m.copy()
    LIGHTER[0](self, contacts, soles, base)
    heaviest = max([w for i, w in enumerate(contacts.support_weight)
                    if contacts.in_contact[i]] + [0.0])  # fmt: skip
    for i in (LEFT, RIGHT):
        gain = 1.0 - contacts.support_weight[i] / heaviest if heaviest > 0.0 else 0.0
        if contacts.in_contact[i] and gain > 0.0:
            plain = before[i] + gain * (
                (self.base_position_in_world_m + self._sole_relative_m[i]) - before[i]
            )
            assert same(self.anchor_in_world_m[i], plain)
            LIGHTER[1] += 1
        else:
            assert same(self.anchor_in_world_m[i], before[i])


LIGHTER = [LegOdometry._lighter_feet_follow, 0]  # the method itself, the anchors checked


@pytest.mark.parametrize("seed", [0, 1])
def test_estimator_float_forms_are_the_numpy_forms(seed: int, monkeypatch) -> None:
    """A whole estimator on noisy standing data with lifted feet (zeros and -0.0 among the
    torques and rates): the combined CoP, the sensor forces' sum, the attitude's rate, the
    CoM's copies, the push criteria and the lighter feet's anchors, against numpy."""
    monkeypatch.setattr(LegOdometry, "_lighter_feet_follow", checked_lighter_feet_follow)
    LIGHTER[1] = 0
    model = RobotModel()
    estimator = StateEstimator(model)
    state = RobotState.create()
    standing = np.array(model.description.standing_positions())
    rng = np.random.default_rng(30 + seed)
    for k in range(500):
        still = k < 150
        noise = 1e-4 if still else 0.02
        state.joints.position_rad[:] = standing + rng.normal(0.0, noise, standing.shape)
        state.joints.velocity_rad_s[:] = draw(rng, standing.shape) * 1e-8 + rng.normal(
            0.0, noise * 10, standing.shape
        )
        imu = state.sensors.imu
        imu.gyro_rad_s[:] = rng.normal(0.0, noise, 3) * (rng.random(3) < 0.9)
        imu.accel_m_s2[:] = np.array([0.0, 0.0, 9.81]) + rng.normal(0.0, noise * 10, 3)
        for sensor in (state.sensors.ft_left, state.sensors.ft_right):
            lifted = not still and rng.random() < 0.15
            load = np.array([0.0, 0.0, 5.0 if lifted else 220.0])
            sensor.force_n[:] = rng.normal(0.0, 3.0, 3) + load
            sensor.torque_nm[:] = draw(rng, (3,)) * 1e-7 + rng.normal(0.0, 1.5, 3) * (
                rng.random(3) < 0.8
            )
        state.time_ns = k * 5_000_000
        before = state.estimate.cop_measured_in_world_m.copy()
        started = estimator.attitude._startup_done  # its bias stands still within a cycle
        estimator.update(state, DT)
        e, weights = state.estimate, estimator.contacts.support_weight
        forces = estimator.foot_vertical_force_n
        if weights[LEFT] > 0.0 or weights[RIGHT] > 0.0:
            wl = max(forces[LEFT], 0.0) if weights[LEFT] > 0.0 else 0.0
            wr = max(forces[RIGHT], 0.0) if weights[RIGHT] > 0.0 else 0.0
            total = wl + wr
            plain = e.cop_left_in_world_m * (wl / total) + e.cop_right_in_world_m * (wr / total)
            assert same(e.cop_measured_in_world_m, plain)
        else:
            assert same(e.cop_measured_in_world_m, before)
        rotations = estimator.odometry.rotation_ft_to_world
        sensor_sum = np.matmul(rotations[LEFT], state.sensors.ft_left.force_n) + np.matmul(
            rotations[RIGHT], state.sensors.ft_right.force_n
        )
        assert same(estimator.sensor_force_in_world_n, sensor_sum)
        attitude = estimator.attitude
        if started:
            rate = imu.gyro_rad_s - attitude.gyro_bias_rad_s
            assert same(attitude.angular_velocity_rad_s, rate)
        com = estimator.com
        assert same(e.com_position_in_world_m, com.position_m)
        assert same(e.com_velocity_in_world_m_s, com.velocity_m_s)
        assert same(e.dcm_in_world_m, com.position_m[0:2] + com.velocity_m_s[0:2] * (
            1.0 / estimator.omega_per_s))  # fmt: skip
        assert same(estimator.v[6:], estimator.odometry._v_relative[6:])
        push = estimator.push
        dcm = e.dcm_in_world_m - state.plan.dcm_desired_in_world_m
        assert same(push.dcm_error_m, math.hypot(dcm[0], dcm[1]))
        w = estimator.omega_per_s
        rate = com.acceleration_m_s2[0:2] / w - w * (
            e.com_position_in_world_m[0:2] - e.cop_measured_in_world_m
        )
        assert same(push.dcm_rate_m_s, math.hypot(rate[0], rate[1]))
    assert LIGHTER[1] > 100


def test_clip_like_numpy_keeps_its_zeros() -> None:
    """The gate's clip of signed zeros and extreme values is np.clip's for the positive
    bounds the gate has (at a zero bound np.clip(-0.0, -0.0, 0.0) is -0.0, the clip 0.0)."""
    for value in (0.0, -0.0, 1e300, -1e300, 5e-324):
        for bound in (1e-300, 1.0, math.inf):
            assert same(clip_like_numpy(value, -bound, bound), np.clip(value, -bound, bound))
