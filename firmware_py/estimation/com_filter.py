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

import math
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
        # Flat views of state and covariance, and memoryviews of them: one-index element writes
        # of Python floats into a memoryview are the cheapest (the same values).
        self._state_flat = self.state.reshape(-1)
        self._covariance_flat = self.covariance.reshape(-1)
        self._state_bytes = memoryview(self._state_flat)
        self._covariance_bytes = memoryview(self._covariance_flat)
        self._scratch_bytes = memoryview(self._state_scratch.reshape(-1))

    def reset(self, position: np.ndarray) -> None:
        """Start at ``position`` (one entry per column) at rest, initial covariance."""
        self.state[:] = 0.0
        self.state[POSITION] = position
        self.covariance[:] = 0.0
        np.fill_diagonal(self.covariance, self.initial_variance)

    def predict(self, dt_s: float, covariance: bool = True) -> None:
        """Propagate state and (unless ``covariance`` is False: a filter whose covariance is
        another's) covariance by ``dt_s`` [s]."""
        if dt_s != self._model_dt_s:
            constant_acceleration_model(dt_s, self.jerk_psd_m2_s5, self._transition, self._noise)
            self._model_dt_s = dt_s
        f = self._transition
        # ndarray.dot makes the BLAS calls np.matmul makes for these row-major operands (the
        # same numbers), without matmul's gufunc overhead (two thirds of its cost here).
        f.dot(self.state, out=self._state_scratch)
        self._state_bytes[:] = self._scratch_bytes  # np.copyto's bytes, without its call
        if covariance:
            f.dot(self.covariance, out=self._product)
            self._product.dot(f.T, out=self._covariance_scratch)
            np.add(self._covariance_scratch, self._noise, out=self.covariance)

    def update(self, component: int, measurement: Sequence[float], variance: float,
               gate_sigma: float | None = None) -> tuple[tuple[float, float, float], float]:
        """Fuse a direct measurement of row ``component`` (one value per column) with noise
        ``variance`` (in that row's unit squared); with ``gate_sigma`` the innovation is
        clipped to that many of its standard deviations (robust to outliers).

        Returns the gain and the innovation's bound (inf without a gate): what
        :meth:`correct` needs to apply the same update to a filter with the same covariance.
        """
        # Python floats on the 3 x 3 and 3 x n numbers: the same IEEE operations, in the same
        # order, as the numpy expressions they replace (``K = P_c / s``, ``x += K e``,
        # ``P -= K P_c``), without a numpy call per operation.
        rows = self.covariance.tolist()
        measured = rows[component]  # P_c, read before P changes (P stays symmetric)
        innovation_variance = measured[component] + variance
        gain = (rows[0][component] / innovation_variance,
                rows[1][component] / innovation_variance,
                rows[2][component] / innovation_variance)  # fmt: skip
        bound = math.inf if gate_sigma is None else gate_sigma * innovation_variance**0.5
        self.correct(component, measurement, gain, bound)
        p = self._covariance_bytes
        for k in (0, 1, 2):
            row, g = rows[k], gain[k]
            p[3 * k] = row[0] - g * measured[0]
            p[3 * k + 1] = row[1] - g * measured[1]
            p[3 * k + 2] = row[2] - g * measured[2]
        return gain, bound

    def correct(self, component: int, measurement: Sequence[float],
                gain: tuple[float, float, float], bound: float) -> None:
        """The state's part of :meth:`update` with a given ``gain`` and innovation ``bound``
        (inf: none); the covariance is left as it is."""
        state, flat = self.state.tolist(), self._state_bytes
        current, columns = state[component], self.columns
        (p, v, a), (gp, gv, ga) = state, gain
        gated = bound != math.inf
        for j in range(columns):
            innovation = float(measurement[j]) - current[j]
            if gated:
                innovation = clip_like_numpy(innovation, -bound, bound)
            flat[j] = p[j] + gp * innovation
            flat[columns + j] = v[j] + gv * innovation
            flat[2 * columns + j] = a[j] + ga * innovation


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
        # Without the LIP measurement (horizontal only) both filters start from the same
        # covariance and fuse the same variances at the same times: their covariances stay
        # equal, so the vertical one is computed once, by the horizontal filter, and copied.
        self._shared_covariance = self._lip_variance is None
        # The covariances do not depend on the measurements: they reach a fixed point (bit for
        # bit, after about 250 cycles at 200 Hz). Once a cycle of period ``_steady_dt_s`` left
        # the covariance as it found it, every later one of that period would compute the same
        # covariances and gains again: they are kept, and only the states are updated.
        self._steady_dt_s: float | None = None
        self._steady_gains: tuple[tuple[tuple[float, float, float], float], ...] = ()
        self._covariance_raw = memoryview(self.horizontal.covariance.reshape(-1)).cast("B")
        self._last_covariance = bytearray(self._covariance_raw.nbytes)
        self._have_last = False
        self.position_m = np.zeros(3)
        self.velocity_m_s = np.zeros(3)
        self.acceleration_m_s2 = np.zeros(3)
        self._outputs = tuple(
            memoryview(a) for a in (self.position_m, self.velocity_m_s, self.acceleration_m_s2)
        )
        self._previous_rate_m_s = np.zeros(3)
        self._previous_out = memoryview(self._previous_rate_m_s)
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

    def _note_covariance(
        self,
        dt_s: float,
        position: tuple[tuple[float, float, float], float],
        acceleration: tuple[tuple[float, float, float], float],
    ) -> None:
        """After a cycle that computed the covariance: steady if it is the one the cycle began
        with (bytes; a predicted cycle only), else kept for the next cycle's comparison."""
        raw = self._covariance_raw
        if self._have_last and raw == self._last_covariance:
            self._steady_dt_s = dt_s
            self._steady_gains = (position, acceleration)
        else:
            self._last_covariance[:] = raw
            self._have_last = True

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
        shared = self._shared_covariance
        cx, cy, cz = com_kinematic_m.tolist()
        rx, ry, rz = com_minus_imu_rate_m_s.tolist()
        steady = False
        if not self.started:
            xy, z = self._xy, self._z
            xy[0], xy[1], z[0] = cx, cy, cz
            h.reset(xy)
            v.reset(z)
            ax = ay = az = 0.0
            self.started = True
            self._steady_dt_s, self._have_last = None, False
        else:
            steady = shared and dt_s == self._steady_dt_s
            if not steady:  # another period: the covariance leaves the fixed point
                self._steady_dt_s = None
            h.predict(dt_s, covariance=not steady)
            v.predict(dt_s, covariance=not shared)
            px, py, pz = self._previous_rate_m_s.tolist()
            ax, ay, az = (rx - px) / dt_s, (ry - py) / dt_s, (rz - pz) / dt_s
        previous = self._previous_out  # np.copyto's values, from the floats read above
        previous[0], previous[1], previous[2] = rx, ry, rz
        if steady:
            gain, bound = self._steady_gains[0]
            h.correct(POSITION, (cx, cy), gain, bound)
        else:
            gain, bound = h.update(POSITION, (cx, cy), self._position_variance)
            position_gain = (gain, bound)
        if shared:
            v.correct(POSITION, (cz,), gain, bound)
        else:
            v.update(POSITION, (cz,), self._position_variance)
        if self._imu_variance is not None:
            ix, iy, iz = imu_acceleration_in_world_m_s2.tolist()
            ax, ay, az = ax + ix, ay + iy, az + iz
            if steady:
                gain, bound = self._steady_gains[1]
                h.correct(ACCELERATION, (ax, ay), gain, bound)
            else:
                gain, bound = h.update(ACCELERATION, (ax, ay), self._imu_variance, self._gate)
            if shared:
                v.correct(ACCELERATION, (az,), gain, bound)
            else:
                v.update(ACCELERATION, (az,), self._imu_variance, self._gate)
        if shared and not steady:  # the vertical covariance is the horizontal one, bit for bit
            v._covariance_bytes[:] = h._covariance_bytes
            self._note_covariance(dt_s, position_gain, (gain, bound))
        carried = self._carried_m_s2  # kept for inspection: the carried IMU acceleration
        carried[0], carried[1], carried[2] = ax, ay, az
        if self._lip_variance is not None and cop_xy_m is not None:
            w2 = omega_per_s * omega_per_s
            lip = (w2 * (cx - float(cop_xy_m[0])), w2 * (cy - float(cop_xy_m[1])))
            h.update(ACCELERATION, lip, self._lip_variance, self._gate)
        (pxy, vxy, axy), ((pz,), (vz,), (az,)) = h.state.tolist(), v.state.tolist()
        position, velocity, acceleration = self._outputs
        position[0], position[1], position[2] = pxy[0], pxy[1], pz
        velocity[0], velocity[1], velocity[2] = vxy[0], vxy[1], vz
        acceleration[0], acceleration[1], acceleration[2] = axy[0], axy[1], az
