"""The CoM's position, velocity and acceleration from the cycle's measurements.

:class:`ComStateFilter` feeds :class:`~firmware_py.estimation.kalman.ComKalmanFilter` (the
constant-acceleration model and its float forms are in :mod:`firmware_py.estimation.kalman`):
the kinematic CoM, the IMU acceleration carried to the CoM, optionally the LIP acceleration.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.estimation.config import ComFilterConfig
from firmware_py.estimation.kalman import (
    ACCELERATION,
    POSITION,
    ComKalmanFilter,
    clip3,
)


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
        # The filters' states as flat memoryviews (the steady path's element writes).
        self._horizontal_state_out = self.horizontal._state_bytes
        self._vertical_state_out = self.vertical._state_bytes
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
        cx, cy, cz = com_kinematic_m.tolist()
        rx, ry, rz = com_minus_imu_rate_m_s.tolist()
        if self.started and self._shared_covariance and dt_s == self._steady_dt_s:
            self._steady_update(cx, cy, cz, rx, ry, rz, imu_acceleration_in_world_m_s2, dt_s)
            return
        h, v = self.horizontal, self.vertical
        shared = self._shared_covariance
        if not self.started:
            xy, z = self._xy, self._z
            xy[0], xy[1], z[0] = cx, cy, cz
            h.reset(xy)
            v.reset(z)
            ax = ay = az = 0.0
            self.started = True
            self._have_last = False
        else:
            h.predict(dt_s)
            v.predict(dt_s, covariance=not shared)
            px, py, pz = self._previous_rate_m_s.tolist()
            ax, ay, az = (rx - px) / dt_s, (ry - py) / dt_s, (rz - pz) / dt_s
        self._steady_dt_s = None  # another period, or a start: off the fixed point
        previous = self._previous_out  # np.copyto's values, from the floats read above
        previous[0], previous[1], previous[2] = rx, ry, rz
        position_gain = gain, bound = h.update(POSITION, (cx, cy), self._position_variance)
        if shared:
            v.correct(POSITION, (cz,), gain, bound)
        else:
            v.update(POSITION, (cz,), self._position_variance)
        if self._imu_variance is not None:
            ix, iy, iz = imu_acceleration_in_world_m_s2.tolist()
            ax, ay, az = ax + ix, ay + iy, az + iz
            gain, bound = h.update(ACCELERATION, (ax, ay), self._imu_variance, self._gate)
            if shared:
                v.correct(ACCELERATION, (az,), gain, bound)
            else:
                v.update(ACCELERATION, (az,), self._imu_variance, self._gate)
        if shared:  # the vertical covariance is the horizontal one, bit for bit
            v._covariance_bytes[:] = h._covariance_bytes
            self._note_covariance(dt_s, position_gain, (gain, bound))
        carried = self._carried_m_s2  # kept for inspection: the carried IMU acceleration
        carried[0], carried[1], carried[2] = ax, ay, az
        if self._lip_variance is not None and cop_xy_m is not None:
            w2 = omega_per_s * omega_per_s
            lip = (w2 * (cx - float(cop_xy_m[0])), w2 * (cy - float(cop_xy_m[1])))
            h.update(ACCELERATION, lip, self._lip_variance, self._gate)
        self._write_outputs(h.state.tolist(), v.state.tolist())

    def _steady_update(self, cx: float, cy: float, cz: float, rx: float, ry: float, rz: float,
                       imu_acceleration_in_world_m_s2: np.ndarray, dt_s: float) -> None:
        """:meth:`update` at the covariances' fixed point (shared covariance, no LIP
        measurement): the kept gains, and both filters' states as Python floats from the
        prediction to the outputs (the same operations as the general path, which converts
        the state to floats and back once per measurement). ``(cx, cy, cz)`` the kinematic
        CoM [m], ``(rx, ry, rz)`` the rate of CoM - IMU [m/s].

        The three columns (x, y of the horizontal filter, z of the vertical one) are corrected
        as named floats: :func:`~firmware_py.estimation.kalman.correct_rows`'s operations in
        its order (each column's innovation read before its rows change), without its call,
        its loop and the write-back's loop (four corrections, two write-backs a cycle)."""
        h, v = self.horizontal, self.vertical
        # predict's BLAS calls (kept in numpy: a hand-written F x is not bit for bit BLAS's)
        (p0, p1), (v0, v1), (a0, a1) = h.predicted_rows(dt_s)
        (p2,), (v2,), (a2,) = v.predicted_rows(dt_s)
        px, py, pz = self._previous_rate_m_s.tolist()
        ax, ay, az = (rx - px) / dt_s, (ry - py) / dt_s, (rz - pz) / dt_s
        previous = self._previous_out
        previous[0], previous[1], previous[2] = rx, ry, rz
        ((gp, gv, ga), bound), acceleration = self._steady_gains
        # The kinematic CoM observes the position row. (Each correction is written out, not a
        # call: a function call per correction costs as much as the arithmetic.)
        e0, e1, e2 = cx - p0, cy - p1, cz - p2
        if bound != math.inf:
            e0, e1, e2 = clip3(e0, e1, e2, bound)
        p0, v0, a0 = p0 + gp * e0, v0 + gv * e0, a0 + ga * e0
        p1, v1, a1 = p1 + gp * e1, v1 + gv * e1, a1 + ga * e1
        p2, v2, a2 = p2 + gp * e2, v2 + gv * e2, a2 + ga * e2
        if self._imu_variance is not None:
            # The IMU's acceleration carried to the CoM observes the acceleration row (gated).
            ix, iy, iz = imu_acceleration_in_world_m_s2.tolist()
            ax, ay, az = ax + ix, ay + iy, az + iz
            (gp, gv, ga), bound = acceleration
            e0, e1, e2 = ax - a0, ay - a1, az - a2
            if bound != math.inf:
                e0, e1, e2 = clip3(e0, e1, e2, bound)
            p0, v0, a0 = p0 + gp * e0, v0 + gv * e0, a0 + ga * e0
            p1, v1, a1 = p1 + gp * e1, v1 + gv * e1, a1 + ga * e1
            p2, v2, a2 = p2 + gp * e2, v2 + gv * e2, a2 + ga * e2
        # set_rows' element writes (state rows p, v, a; the horizontal one has 2 columns)
        state = self._horizontal_state_out
        state[0], state[1], state[2], state[3], state[4], state[5] = p0, p1, v0, v1, a0, a1
        state = self._vertical_state_out
        state[0], state[1], state[2] = p2, v2, a2
        carried = self._carried_m_s2
        carried[0], carried[1], carried[2] = ax, ay, az
        position, velocity, acceleration_out = self._outputs  # _write_outputs' writes
        position[0], position[1], position[2] = p0, p1, p2
        velocity[0], velocity[1], velocity[2] = v0, v1, v2
        acceleration_out[0], acceleration_out[1], acceleration_out[2] = a0, a1, a2

    def _write_outputs(self, horizontal: list[list[float]], vertical: list[list[float]]) -> None:
        """``position_m``, ``velocity_m_s``, ``acceleration_m_s2`` from the two filters'
        state rows (Python floats, as :meth:`ComKalmanFilter.predicted_rows`)."""
        (pxy, vxy, axy), ((pz,), (vz,), (az,)) = horizontal, vertical
        position, velocity, acceleration = self._outputs
        position[0], position[1], position[2] = pxy[0], pxy[1], pz
        velocity[0], velocity[1], velocity[2] = vxy[0], vxy[1], vz
        acceleration[0], acceleration[1], acceleration[2] = axy[0], axy[1], az
