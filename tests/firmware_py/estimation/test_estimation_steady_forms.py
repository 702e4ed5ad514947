"""The estimator's steady-state float forms against the forms they replace, bit for bit, on
random inputs with zeros, -0.0, large and tiny magnitudes (and NaNs where a comparison could
differ): the CoM filter's steady path with its corrections written out, the builtins' min and
max written as comparisons (gyro-bias clamp and fades of the attitude filter, the median of
three and the gains of the external-force observer) and the CoP of each foot computed
inline in the estimator."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from float_samples import draw, same

from firmware_py.estimation import StateEstimator
from firmware_py.estimation.attitude import AttitudeFilter, tilt_error
from firmware_py.estimation.com_filter import ComStateFilter
from firmware_py.estimation.config import AttitudeConfig, ComFilterConfig, ExternalForceConfig
from firmware_py.estimation.contact import LEFT, RIGHT
from firmware_py.estimation.cop import cop_in_sensor_frame, point_in_world
from firmware_py.estimation.external_force import (
    ExternalForceObserver,
    median3,
    median_of_three,
)
from firmware_py.estimation.kalman import (
    ACCELERATION,
    POSITION,
    clip3,
    clip_like_numpy,
    correct_rows,
)
from firmware_py.estimation.quaternion import integrate_quaternion_wxyz
from firmware_py.model import RobotModel
from firmware_py.runtime.state import RobotState

DT = 0.005
SPECIAL = (0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1e300, -1e300, math.inf, -math.inf, math.nan)


def test_median3_is_median_of_three() -> None:
    """Ties of signed zeros, infinities, NaNs in any place: the builtins' values."""
    for a, b, c in itertools.product(SPECIAL, repeat=3):
        assert same(median3(a, b, c), median_of_three(a, b, c)), (a, b, c)
    rng = np.random.default_rng(40)
    for a, b, c in draw(rng, (5000, 3)).tolist():
        assert same(median3(a, b, c), median_of_three(a, b, c))


def test_clip3_is_clip_like_numpy() -> None:
    rng = np.random.default_rng(41)
    bounds = (1e-300, 1e-8, 1.0, 1e8, 1e300, math.inf)
    for values in itertools.product(SPECIAL, repeat=3):
        for bound in bounds:
            plain = [clip_like_numpy(v, -bound, bound) for v in values]
            assert same(clip3(*values, bound), plain), (values, bound)
    for values in draw(rng, (3000, 3)).tolist():
        bound = 10.0 ** float(rng.uniform(-8, 8))
        assert same(clip3(*values, bound), [clip_like_numpy(v, -bound, bound) for v in values])


class EarlierSteadyFilter(ComStateFilter):
    """The steady path as it was: float rows corrected by correct_rows, written back by
    set_rows (itself checked against numpy in test_estimation_float_forms)."""

    def _steady_update(self, cx, cy, cz, rx, ry, rz, imu, dt_s):  # type: ignore[no-untyped-def]
        h, v = self.horizontal, self.vertical
        horizontal, vertical = h.predicted_rows(dt_s), v.predicted_rows(dt_s)
        px, py, pz = self._previous_rate_m_s.tolist()
        ax, ay, az = (rx - px) / dt_s, (ry - py) / dt_s, (rz - pz) / dt_s
        self._previous_rate_m_s[:] = (rx, ry, rz)
        (gain, bound), (acceleration_gain, acceleration_bound) = self._steady_gains
        correct_rows(horizontal, POSITION, (cx, cy), gain, bound)
        correct_rows(vertical, POSITION, (cz,), gain, bound)
        if self._imu_variance is not None:
            ix, iy, iz = imu.tolist()
            ax, ay, az = ax + ix, ay + iy, az + iz
            correct_rows(horizontal, ACCELERATION, (ax, ay), acceleration_gain,
                         acceleration_bound)  # fmt: skip
            correct_rows(vertical, ACCELERATION, (az,), acceleration_gain, acceleration_bound)
        h.set_rows(horizontal)
        v.set_rows(vertical)
        self._carried_m_s2[:] = (ax, ay, az)
        self._write_outputs(horizontal, vertical)


@pytest.mark.parametrize("gated", [True, False])
def test_steady_update_is_the_correct_rows_form(gated: bool) -> None:
    """At the covariances' fixed point, fed extreme measurements (the gate clips most of
    them): states, outputs and the carried acceleration are the earlier steady path's; the
    kept bounds are also swapped for finite and infinite ones (both branches of each)."""
    config = ComFilterConfig() if gated else ComFilterConfig(acceleration_gate_sigma=None)
    fast, plain = ComStateFilter(config), EarlierSteadyFilter(config)
    rng = np.random.default_rng(42 + gated)
    for _ in range(400):  # to the fixed point on ordinary data
        com = np.array([0.01, -0.02, 0.65]) + rng.normal(0.0, 0.003, 3)
        rate, acceleration = rng.normal(0.0, 0.05, 3), rng.normal(0.0, 0.5, 3)
        for f in (fast, plain):
            f.update(com, rate, acceleration, None, 3.2, DT)
    assert fast._steady_dt_s == DT and plain._steady_dt_s == DT
    steady = fast._steady_gains
    for k in range(3000):
        if k % 500 == 0:  # the bounds: as kept, then finite or infinite for both rows
            (gp, bp), (ga, ba) = steady
            choice = k // 500 % 3
            if choice == 1:
                bp, ba = 1e-3, 10.0 ** float(rng.uniform(-6, 3))
            elif choice == 2:
                bp = ba = math.inf
            for f in (fast, plain):
                f._steady_gains = ((gp, bp), (ga, ba))
        state = draw(rng, (3, 3))
        for f in (fast, plain):  # the same starting state, extreme values included
            f.horizontal.state[:] = state[:, 0:2]
            f.vertical.state[:] = state[:, 2:3]
            f._previous_rate_m_s[:] = state[0]
        com, rate, acceleration = draw(rng, (3,)), draw(rng, (3,)), draw(rng, (3,))
        for f in (fast, plain):
            f.update(com, rate, acceleration, None, 3.2, DT)
        for name in ("position_m", "velocity_m_s", "acceleration_m_s2", "_carried_m_s2",
                     "_previous_rate_m_s"):  # fmt: skip
            assert same(getattr(fast, name), getattr(plain, name)), (k, name)
        assert same(fast.horizontal.state, plain.horizontal.state), k
        assert same(fast.vertical.state, plain.vertical.state), k


class EarlierAttitude(AttitudeFilter):
    """The update as it was: the builtins' min and max in the fades and the bias clamp."""

    def update(self, gyro, force, imu_q, dt_s, acceleration=None):  # type: ignore[no-untyped-def]
        c = self.config
        q = self.quaternion_wxyz
        if not self.initialised:
            self._initialise(force, imu_q)
        weight = 1.0
        if acceleration is not None:
            ax, ay, _ = acceleration.tolist()
            weight = max(0.0, 1.0 - math.hypot(ax, ay) / c.horizontal_accel_gate_m_s2)
        ex, ey, ez, norm = tilt_error(q, force)
        weight *= max(0.0, 1.0 - abs(norm - self.gravity_m_s2) / c.accel_gate_m_s2)
        startup = not self._startup_done
        kp = (c.startup_tilt_gain_per_s if startup else c.tilt_gain_per_s) * weight
        gx, gy, gz = gyro.tolist()
        if not startup:
            ki_dt = c.bias_gain_per_s2 * weight * dt_s
            limit = c.max_bias_rad_s
            bx, by, bz = self.gyro_bias_rad_s.tolist()
            bx = min(limit, max(-limit, bx - ki_dt * ex))
            by = min(limit, max(-limit, by - ki_dt * ey))
            bz = min(limit, max(-limit, bz - ki_dt * ez))
            self.gyro_bias_rad_s[:] = (bx, by, bz)
        else:
            self._accumulate_still_gyro(gx, gy, gz)
            bx, by, bz = self.gyro_bias_rad_s.tolist()
        rx, ry, rz = gx - bx, gy - by, gz - bz
        self.angular_velocity_rad_s[:] = (rx, ry, rz)
        integrate_quaternion_wxyz(q, rx + kp * ex, ry + kp * ey, rz + kp * ez, dt_s)
        self.elapsed_s += dt_s
        if startup and self.elapsed_s >= c.startup_s:
            self._finish_startup()
        return q


@pytest.mark.parametrize("startup_s", [0.0, 0.5])
def test_attitude_min_max_as_comparisons(startup_s: float) -> None:
    """Strong bias gains on a tight clamp (the clamp hit on either side and passed), fades
    below zero, at zero and between, signed zeros in the rates: the earlier filter's
    orientation, bias and rate."""
    config = AttitudeConfig(startup_s=startup_s, bias_gain_per_s2=50.0, max_bias_rad_s=1e-3)
    fast, plain = AttitudeFilter(config, 9.81), EarlierAttitude(config, 9.81)
    rng = np.random.default_rng(43)
    imu_q = np.array([1.0, 0.0, 0.0, 0.0])
    for k in range(3000):
        gyro = draw(rng, (3,)) * 1e-4
        force = np.array([0.0, 0.0, 9.81]) + draw(rng, (3,)) * 1e-3
        if k % 7 == 0:  # exactly at a fade's edge, or far outside
            force[2] = 9.81 + (2.0 if k % 14 else 50.0)
        acceleration = None if k % 5 == 0 else draw(rng, (3,)) * 1e-1
        if k % 11 == 0:
            acceleration = np.array([0.5, 0.0, 0.0])  # the horizontal fade exactly at 0
        for f in (fast, plain):
            f.update(gyro, force, imu_q, DT, acceleration)
        for name in ("quaternion_wxyz", "gyro_bias_rad_s", "angular_velocity_rad_s"):
            assert same(getattr(fast, name), getattr(plain, name)), (k, name)
    assert np.any(np.abs(fast.gyro_bias_rad_s) == 1e-3)  # the clamp was reached


def test_observer_filter_median_with_ties() -> None:
    """The observer's median of three and its gain's min(K dt, 1) through ``_filter``, with
    residual histories of signed zeros, ties and extremes, against median_of_three."""
    rng = np.random.default_rng(44)
    for gain_per_s in (20.0, 400.0):  # K dt below 1 and cut to 1
        observer = ExternalForceObserver(ExternalForceConfig(gain_per_s=gain_per_s),
                                         45.0, 0.6, 9.81)  # fmt: skip
        for _ in range(3000):
            history = rng.choice(SPECIAL[:8], size=(3, 3))
            if rng.random() < 0.5:
                history = draw(rng, (3, 3))
            residual = tuple(rng.choice(SPECIAL[:8], size=3).tolist())
            raw = draw(rng, (3,))
            observer._residuals[:] = history
            observer.raw_force_in_world_n[:] = raw
            got = observer._filter(residual, DT)
            gain = min(gain_per_s * DT, 1.0)
            for k in range(3):
                median = median_of_three(residual[k], history[0, k], history[1, k])
                assert same(got[k], raw[k] + gain * (median - raw[k]))
            assert same(observer._residuals[1:], history[0:2])
            assert same(observer._residuals[0], residual)


def test_inline_cop_is_cop_in_sensor_frame_then_point_in_world() -> None:
    """Each loaded foot's CoP (sensor frame and world) against cop_in_sensor_frame and
    point_in_world, on noisy standing data with signed zeros and tiny torques."""
    model = RobotModel()
    estimator = StateEstimator(model)
    state = RobotState.create()
    state.joints.position_rad[:] = model.description.standing_positions()
    rng = np.random.default_rng(45)
    checked = 0
    for k in range(300):
        for sensor in (state.sensors.ft_left, state.sensors.ft_right):
            load = 5.0 if k > 100 and rng.random() < 0.2 else 220.0
            sensor.force_n[:] = draw(rng, (3,)) * 1e-6 + np.array([0.0, 0.0, load])
            sensor.torque_nm[:] = draw(rng, (3,)) * 1e-6
        state.sensors.imu.accel_m_s2[:] = (0.0, 0.0, 9.81)
        estimator.update(state, DT)
        e = state.estimate
        sensors = (state.sensors.ft_left, state.sensors.ft_right)
        outputs = (e.cop_left_in_world_m, e.cop_right_in_world_m)
        od = estimator.odometry
        for i in (LEFT, RIGHT):
            if estimator.contacts.support_weight[i] > 0.0:
                cop = cop_in_sensor_frame(sensors[i].force_n, sensors[i].torque_nm,
                                          estimator.sensor_height_m[i], np.zeros(3))  # fmt: skip
                assert same(estimator._cop_in_sensor_feet[i], cop)
                world = point_in_world(od.ft_in_world_m[i], od.rotation_ft_to_world[i], cop,
                                       np.zeros(3))  # fmt: skip
                assert same(outputs[i], world[0:2])
                checked += 1
    assert checked > 400
