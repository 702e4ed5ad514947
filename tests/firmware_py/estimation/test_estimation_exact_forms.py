"""The estimator's Python-float and ``ndarray.dot`` forms against the straightforward numpy
expressions they replace: after every update on noisy standing data, each replaced quantity is
recomputed the plain way from the update's own inputs and compared bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from firmware_py.estimation import StateEstimator
from firmware_py.estimation.com_filter import ComStateFilter
from firmware_py.estimation.config import ComFilterConfig
from firmware_py.estimation.contact import LEFT, RIGHT
from firmware_py.estimation.cop import point_in_world, vertical_force_in_world_n
from firmware_py.estimation.kalman import ComKalmanFilter, constant_acceleration_model
from firmware_py.estimation.quaternion import rotation_from_quaternion
from firmware_py.estimation.stance_tilt import soles_up_in_imu
from firmware_py.model import RobotModel
from firmware_py.runtime.state import RobotState

DT = 0.005


def same(a: np.ndarray | float, b: np.ndarray | float) -> bool:
    return np.asarray(a, dtype=float).tobytes() == np.asarray(b, dtype=float).tobytes()


def _inputs(state: RobotState, rng: np.random.Generator, standing: np.ndarray, k: int) -> None:
    still = k < 150  # the level calibration first (it needs the robot still)
    noise = 1e-4 if still else 0.02
    state.joints.position_rad[:] = standing + rng.normal(0.0, noise, standing.shape)
    state.joints.velocity_rad_s[:] = rng.normal(0.0, noise * 10, standing.shape)
    imu = state.sensors.imu
    imu.gyro_rad_s[:] = rng.normal(0.0, noise, 3)
    imu.accel_m_s2[:] = np.array([0.0, 0.0, 9.81]) + rng.normal(0.0, noise * 10, 3)
    for sensor in (state.sensors.ft_left, state.sensors.ft_right):
        unloaded = not still and rng.random() < 0.1
        sensor.force_n[:] = rng.normal(0.0, 3.0, 3) + np.array(
            [0.0, 0.0, 5.0 if unloaded else 220.0]
        )
        sensor.torque_nm[:] = rng.normal(0.0, 1.5, 3)
    state.time_ns = k * 5_000_000


def test_every_replaced_quantity_is_the_plain_expressions() -> None:
    model = RobotModel()
    estimator = StateEstimator(model)
    state = RobotState.create()
    standing = np.array(model.description.standing_positions())
    rng = np.random.default_rng(23)
    data, odometry = model.data, estimator.odometry
    corrections = 0
    for k in range(400):
        _inputs(state, rng, standing, k)
        estimator.update(state, DT)
        oMf, e = data.oMf, state.estimate
        # kinematics: the pelvis rate, the odometry's rates and outputs
        rate = np.matmul(
            estimator._rotation_imu_to_pelvis, estimator.attitude.angular_velocity_rad_s
        )
        assert same(estimator.pelvis_angular_velocity_rad_s, rate)
        omega = np.matmul(oMf[model.pelvis_frame_id].rotation, odometry._v_relative[3:6])
        assert same(odometry._omega_in_world, omega)
        assert same(odometry.com_velocity_relative_m_s, data.vcom[0])
        imu = oMf[model.imu_frame_id].translation
        cross = np.cross(omega, imu)
        assert same(odometry.com_minus_imu_rate_m_s, data.vcom[0] - cross)
        base = odometry.base_position_in_world_m
        assert same(odometry.q[0:3], base)
        assert same(odometry.sole_in_world_m, odometry._sole_relative_m + base)
        for i, side in ((LEFT, "left"), (RIGHT, "right")):
            ft = oMf[model.ft_frame_id[side]]
            assert same(odometry.ft_in_world_m[i], ft.translation + base)
            assert same(odometry.rotation_ft_to_world[i], ft.rotation)
            assert same(odometry._sole_relative_m[i], oMf[model.sole_frame_id[side]].translation)
        assert same(odometry.com_in_world_m, data.com[0] + base)
        # measured CoP: the vertical forces and the points in world
        sensors = (state.sensors.ft_left, state.sensors.ft_right)
        cops = (e.cop_left_in_world_m, e.cop_right_in_world_m)
        for i in (LEFT, RIGHT):
            rotation = odometry.rotation_ft_to_world[i]
            force = vertical_force_in_world_n(rotation, sensors[i].force_n)
            assert same(estimator.foot_vertical_force_n[i], force)
            if estimator.contacts.support_weight[i] > 0.0:
                world = point_in_world(
                    odometry.ft_in_world_m[i],
                    rotation,
                    estimator._cop_in_sensor_feet[i],
                    np.zeros(3),
                )
                assert same(cops[i], world[0:2])
            else:
                assert same(cops[i], odometry.sole_in_world_m[i, 0:2])
        # the stance tilt's up (the module function is the plain form)
        tilt = estimator.stance_tilt
        if tilt.corrections > corrections:
            corrections = tilt.corrections
            up = soles_up_in_imu(
                model, tilt._sole_ids, (tilt.flat[0], tilt.flat[1]), np.zeros(3), np.zeros(3)
            )
            assert same(tilt.up_in_imu, up)
        # below the sensors: the right part's CoM offset (the last one computed)
        below = estimator.below_sensors
        offset = np.matmul(oMf[model.ft_frame_id["right"]].rotation, below.com_in_sensor_m[1])
        assert same(below._offset_m, offset)
        # the CoM into the estimate, the base velocity, v; the sensors' forces in world
        com = estimator.com
        assert same(e.com_position_in_world_m, com.position_m)
        velocity = com.velocity_m_s - odometry.com_velocity_relative_m_s
        assert same(estimator.base_velocity_in_world_m_s, velocity)
        assert same(estimator.v[0:3], np.matmul(velocity, oMf[model.pelvis_frame_id].rotation))
        assert same(estimator.v[3:6], estimator.pelvis_angular_velocity_rad_s)
        forces = np.matmul(odometry.rotation_ft_to_world[LEFT], sensors[LEFT].force_n)
        forces += np.matmul(odometry.rotation_ft_to_world[RIGHT], sensors[RIGHT].force_n)
        assert same(estimator.sensor_force_in_world_n, forces)
    assert corrections > 100 and estimator.level.done


class PlainKalman(ComKalmanFilter):
    """``predict`` as the np.matmul expressions."""

    def predict(self, dt_s: float, covariance: bool = True) -> None:
        if dt_s != self._model_dt_s:
            constant_acceleration_model(dt_s, self.jerk_psd_m2_s5, self._transition, self._noise)
            self._model_dt_s = dt_s
        f = self._transition
        self.state[:] = np.matmul(f, self.state)
        if covariance:
            self.covariance[:] = np.matmul(np.matmul(f, self.covariance), f.T) + self._noise


def test_the_filter_is_the_plain_filter_with_its_own_vertical_covariance() -> None:
    """``ndarray.dot`` for np.matmul, one covariance computed for both axes groups, and,
    once the covariance stands still, the kept gains: through a change of period and a
    reset, every state and covariance is the plain filter's."""
    config = ComFilterConfig()
    fast = ComStateFilter(config)
    plain = ComStateFilter(config)
    plain._shared_covariance = False
    initial = (
        config.initial_position_std_m,
        config.initial_velocity_std_m_s,
        config.initial_acceleration_std_m_s2,
    )
    plain.horizontal = PlainKalman(2, config.jerk_psd_m2_s5, initial)
    plain.vertical = PlainKalman(1, config.jerk_psd_m2_s5, initial)
    rng = np.random.default_rng(4)
    assert fast._shared_covariance
    steady_cycles = 0
    for k in range(1500):
        if k == 1000:
            for f in (fast, plain):
                f.reset()
        dt = 0.004 if 600 <= k < 650 else DT  # another period: the covariance moves again
        com = np.array([0.01, -0.02, 0.65]) + rng.normal(0.0, 0.003, 3)
        rate = rng.normal(0.0, 0.05, 3)
        acceleration = rng.normal(0.0, 0.5 if k % 50 else 30.0, 3)  # and gated outliers
        for f in (fast, plain):
            f.update(com, rate, acceleration, None, 3.2, dt)
        for a, b in ((fast.horizontal, plain.horizontal), (fast.vertical, plain.vertical)):
            assert same(a.state, b.state) and same(a.covariance, b.covariance), k
        assert same(fast.position_m, plain.position_m)
        assert same(fast.acceleration_m_s2, plain.acceleration_m_s2)
        steady_cycles += fast._steady_dt_s == dt
    assert steady_cycles > 600  # the kept gains served half the cycles (~250 to converge)


@pytest.mark.parametrize("seed", [0, 1])
def test_dot_is_matmul_for_the_estimators_operands(seed: int) -> None:
    """The BLAS calls ``ndarray.dot`` makes are np.matmul's, for the shapes and memory orders
    the estimator uses (row-major matrix times vector, vector times column-major matrix,
    3 x 3 times 3 x 2, 3 x 1, 3 x 3 and a transposed 3 x 3), zeros, signs and non-finite
    values included."""
    rng = np.random.default_rng(seed)

    def draw(shape: tuple[int, ...]) -> np.ndarray:
        x = rng.normal(size=shape) * 10.0 ** rng.integers(-8, 8, size=shape)
        pick = rng.random(shape)
        x[pick < 0.05] = 0.0
        x[(pick >= 0.05) & (pick < 0.08)] = -0.0
        x[(pick >= 0.08) & (pick < 0.09)] = np.inf
        return x

    for _ in range(3000):
        m, f, v = draw((3, 3)), np.asfortranarray(draw((3, 3))), draw((3,))
        for a, b, shape in (
            (m, v, (3,)),
            (v, f, (3,)),
            (m, draw((3, 2)), (3, 2)),
            (m, draw((3, 1)), (3, 1)),
            (m, draw((3, 3)), (3, 3)),
            (m, draw((3, 3)).T, (3, 3)),
        ):
            out_dot, out_matmul = np.zeros(shape), np.zeros(shape)
            with np.errstate(invalid="ignore"):
                a.dot(b, out=out_dot)
                np.matmul(a, b, out=out_matmul)
            assert out_dot.tobytes() == out_matmul.tobytes()


def test_rotation_of_numpy_scalars_is_their_own_arithmetic() -> None:
    """rotation_from_quaternion converts numpy scalars to floats first: numpy's scalar
    arithmetic gives the same numbers."""
    rng = np.random.default_rng(6)
    out = np.zeros((3, 3))
    for _ in range(2000):
        w, x, y, z = (np.float64(c) for c in rng.normal(size=4) / 2.0)
        plain = np.array([
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
            [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
            [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
        ])  # fmt: skip
        assert same(rotation_from_quaternion(w, x, y, z, out), plain)
