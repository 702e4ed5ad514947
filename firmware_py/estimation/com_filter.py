"""Kalman filter of the centre of mass: position, velocity, acceleration per axis.

:class:`ComKalmanFilter` is the filter; :class:`ComStateFilter` feeds it the cycle's
measurements (kinematic CoM, IMU acceleration carried to the CoM, optional LIP acceleration).

Constant-acceleration model driven by white jerk of power spectral density ``q`` [m^2/s^5]:

    x = [p, v, a],  F = [[1, dt, dt^2/2], [0, 1, dt], [0, 0, 1]],
    Q = q [[dt^5/20, dt^4/8, dt^3/6], [dt^4/8, dt^3/3, dt^2/2], [dt^3/6, dt^2/2, dt]].

The axes share this model and every measurement they receive has the same noise, so they
share one covariance: the state is a 3 x n array (one column per axis: x and y for the
horizontal filter) and one 3 x 3 covariance serves all columns. Each measurement observes one
state component directly (the kinematic CoM observes p; the IMU or the LIP acceleration
observes a), so an update is a scalar Kalman update per column with the same gain.

Everything works in preallocated arrays (``out=``); nothing survives a call.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from firmware_py.estimation.config import ComFilterConfig

POSITION = 0
VELOCITY = 1
ACCELERATION = 2


def constant_acceleration_model(
    dt_s: float, jerk_psd_m2_s5: float, transition_out: np.ndarray, noise_out: np.ndarray
) -> None:
    """Discrete transition F and process noise Q of the white-jerk model over ``dt_s`` [s]."""
    dt = dt_s
    transition_out[:] = 0.0
    transition_out[0, 0] = transition_out[1, 1] = transition_out[2, 2] = 1.0
    transition_out[0, 1] = transition_out[1, 2] = dt
    transition_out[0, 2] = 0.5 * dt * dt
    q = jerk_psd_m2_s5
    dt2 = dt * dt
    dt3 = dt2 * dt
    noise_out[0, 0] = q * dt3 * dt2 / 20.0
    noise_out[0, 1] = noise_out[1, 0] = q * dt2 * dt2 / 8.0
    noise_out[0, 2] = noise_out[2, 0] = q * dt3 / 6.0
    noise_out[1, 1] = q * dt3 / 3.0
    noise_out[1, 2] = noise_out[2, 1] = q * dt2 / 2.0
    noise_out[2, 2] = q * dt


class ComKalmanFilter:
    """Constant-acceleration Kalman filter for ``columns`` axes sharing one covariance.

    ``state[POSITION]``, ``state[VELOCITY]``, ``state[ACCELERATION]`` are rows of ``columns``
    entries [m, m/s, m/s^2]; ``covariance`` is 3 x 3 (per axis).
    """

    def __init__(
        self,
        columns: int,
        jerk_psd_m2_s5: float,
        initial_std: tuple[float, float, float],
    ) -> None:
        self.columns = columns
        self.jerk_psd_m2_s5 = jerk_psd_m2_s5
        self.initial_variance = np.square(np.asarray(initial_std, dtype=float))
        self.state = np.zeros((3, columns))
        self.covariance = np.zeros((3, 3))
        self._transition = np.zeros((3, 3))
        self._noise = np.zeros((3, 3))
        self._model_dt_s = -1.0
        self._state_scratch = np.zeros((3, columns))
        self._covariance_scratch = np.zeros((3, 3))
        self._product = np.zeros((3, 3))
        # Flat views of state and covariance: one-index element writes are the cheapest.
        self._state_flat = self.state.reshape(-1)
        self._covariance_flat = self.covariance.reshape(-1)

    def reset(self, position: np.ndarray) -> None:
        """Start at ``position`` (one entry per column) at rest, initial covariance."""
        self.state[:] = 0.0
        self.state[POSITION] = position
        self.covariance[:] = 0.0
        np.fill_diagonal(self.covariance, self.initial_variance)

    def predict(self, dt_s: float) -> None:
        """Propagate state and covariance by ``dt_s`` [s]."""
        if dt_s != self._model_dt_s:
            constant_acceleration_model(dt_s, self.jerk_psd_m2_s5, self._transition, self._noise)
            self._model_dt_s = dt_s
        f = self._transition
        np.matmul(f, self.state, out=self._state_scratch)
        np.copyto(self.state, self._state_scratch)
        np.matmul(f, self.covariance, out=self._product)
        np.matmul(self._product, f.T, out=self._covariance_scratch)
        np.add(self._covariance_scratch, self._noise, out=self.covariance)

    def update(self, component: int, measurement: Sequence[float], variance: float,
               gate_sigma: float | None = None) -> None:
        """Fuse a direct measurement of row ``component`` (one value per column) with noise
        ``variance`` (in that row's unit squared); with ``gate_sigma`` the innovation is
        clipped to that many of its standard deviations (robust to outliers)."""
        # Python floats on the 3 x 3 and 3 x n numbers: the same IEEE operations, in the same
        # order, as the numpy expressions they replace (``K = P_c / s``, ``x += K e``,
        # ``P -= K P_c``), without a numpy call per operation.
        rows = self.covariance.tolist()
        measured = rows[component]  # P_c, read before P changes (P stays symmetric)
        innovation_variance = measured[component] + variance
        gain = (rows[0][component] / innovation_variance,
                rows[1][component] / innovation_variance,
                rows[2][component] / innovation_variance)  # fmt: skip
        state, flat = self.state.tolist(), self._state_flat
        current, columns = state[component], self.columns
        bound = None if gate_sigma is None else gate_sigma * innovation_variance**0.5
        for j in range(columns):
            innovation = float(measurement[j]) - current[j]
            if bound is not None:
                innovation = clip_like_numpy(innovation, -bound, bound)
            for k in (0, 1, 2):
                flat[k * columns + j] = state[k][j] + gain[k] * innovation
        p = self._covariance_flat
        for k in (0, 1, 2):
            row, g = rows[k], gain[k]
            p[3 * k] = row[0] - g * measured[0]
            p[3 * k + 1] = row[1] - g * measured[1]
            p[3 * k + 2] = row[2] - g * measured[2]


def clip_like_numpy(value: float, low: float, high: float) -> float:
    """``np.clip(value, low, high)`` of Python floats: numpy's ``min(max(value, low), high)``
    with its comparisons and its NaN propagation (a NaN operand on the left is kept)."""
    value = value if value != value or value > low else low
    return value if value != value or value < high else high


class ComStateFilter:
    """The CoM's position, velocity and acceleration in world from this cycle's measurements.

    x and y share one :class:`ComKalmanFilter` (two columns), z has its own. Measurements:

    - the kinematic CoM (pinocchio CoM of the estimated configuration) -> position;
    - the IMU's acceleration in world, carried from the IMU to the CoM with the kinematics:
      ``a_com = a_imu + d^2/dt^2 (c - p_imu)``, the second derivative by differencing the
      kinematic rate of ``c - p_imu`` (from joint velocities and gyro) over one cycle; the
      filter integrates it back, so the differencing's noise does not accumulate;
    - optionally (horizontal only) the LIP acceleration ``omega^2 (c - p_cop)``.

The acceleration measurements' innovations are clipped at ``acceleration_gate_sigma``.

    After :meth:`update`: ``position_m``, ``velocity_m_s``, ``acceleration_m_s2`` (3 each).
    """

    def __init__(self, config: ComFilterConfig) -> None:
        self.config = config
        initial = (
            config.initial_position_std_m,
            config.initial_velocity_std_m_s,
            config.initial_acceleration_std_m_s2,
        )
        self.horizontal = ComKalmanFilter(2, config.jerk_psd_m2_s5, initial)
        self.vertical = ComKalmanFilter(1, config.jerk_psd_m2_s5, initial)
        self._position_variance = config.position_std_m**2
        imu, lip = config.imu_acceleration_std_m_s2, config.lip_acceleration_std_m_s2
        self._imu_variance = None if imu is None else imu * imu
        self._lip_variance = None if lip is None else lip * lip
        self._gate = config.acceleration_gate_sigma
        self.position_m = np.zeros(3)
        self.velocity_m_s = np.zeros(3)
        self.acceleration_m_s2 = np.zeros(3)
        self._previous_rate_m_s = np.zeros(3)
        self._carried_m_s2 = np.zeros(3)
        self._xy = np.zeros(2)
        self._z = np.zeros(1)
        self.started = False

    def reset(self) -> None:
        """The next update starts the filters at its kinematic CoM, at rest."""
        self.started = False

    def shift(self, delta_m: np.ndarray) -> None:
        """Move the position estimate by ``delta_m`` (x, y, z) [m], velocity and acceleration
        unchanged: a correction of the frame the kinematic CoM is measured in."""
        if not self.started:
            return
        self.horizontal.state[POSITION, 0] += float(delta_m[0])
        self.horizontal.state[POSITION, 1] += float(delta_m[1])
        self.vertical.state[POSITION, 0] += float(delta_m[2])
        for k in range(3):
            self.position_m[k] += float(delta_m[k])

    def update(
        self,
        com_kinematic_m: np.ndarray,
        com_minus_imu_rate_m_s: np.ndarray,
        imu_acceleration_in_world_m_s2: np.ndarray,
        cop_xy_m: np.ndarray | None,
        omega_per_s: float,
        dt_s: float,
    ) -> None:
        """One cycle of ``dt_s`` [s]; ``cop_xy_m`` None when no foot is in contact."""
        # Python floats for the 3-vectors (bit for bit the numpy operations they replace).
        h, v = self.horizontal, self.vertical
        cx, cy, cz = com_kinematic_m.tolist()
        if not self.started:
            xy, z = self._xy, self._z
            xy[0], xy[1], z[0] = cx, cy, cz
            h.reset(xy)
            v.reset(z)
            ax = ay = az = 0.0
            self.started = True
        else:
            h.predict(dt_s)
            v.predict(dt_s)
            rx, ry, rz = com_minus_imu_rate_m_s.tolist()
            px, py, pz = self._previous_rate_m_s.tolist()
            ax, ay, az = (rx - px) / dt_s, (ry - py) / dt_s, (rz - pz) / dt_s
        np.copyto(self._previous_rate_m_s, com_minus_imu_rate_m_s)
        h.update(POSITION, (cx, cy), self._position_variance)
        v.update(POSITION, (cz,), self._position_variance)
        if self._imu_variance is not None:
            ix, iy, iz = imu_acceleration_in_world_m_s2.tolist()
            ax, ay, az = ax + ix, ay + iy, az + iz
            h.update(ACCELERATION, (ax, ay), self._imu_variance, self._gate)
            v.update(ACCELERATION, (az,), self._imu_variance, self._gate)
        carried = self._carried_m_s2  # kept for inspection: the carried IMU acceleration
        carried[0], carried[1], carried[2] = ax, ay, az
        if self._lip_variance is not None and cop_xy_m is not None:
            w2 = omega_per_s * omega_per_s
            lip = (w2 * (cx - float(cop_xy_m[0])), w2 * (cy - float(cop_xy_m[1])))
            h.update(ACCELERATION, lip, self._lip_variance, self._gate)
        (pxy, vxy, axy), ((pz,), (vz,), (az,)) = h.state.tolist(), v.state.tolist()
        self.position_m[0], self.position_m[1], self.position_m[2] = pxy[0], pxy[1], pz
        self.velocity_m_s[0], self.velocity_m_s[1], self.velocity_m_s[2] = vxy[0], vxy[1], vz
        acceleration = self.acceleration_m_s2
        acceleration[0], acceleration[1], acceleration[2] = axy[0], axy[1], az
