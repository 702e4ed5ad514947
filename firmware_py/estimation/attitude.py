"""IMU attitude filter: gyro integration with accelerometer tilt correction (Mahony).

The orientation is the unit quaternion ``(w, x, y, z)`` (Hamilton) rotating IMU-frame vectors
into the world frame (world z up), as in :class:`~firmware_py.runtime.state.ImuState`.

Each step the gyro rate minus the bias estimate is integrated exactly over ``dt``. The
specific force measured at rest points up (+g along the IMU's up axis), so the cross product of
its direction with the up axis the filter believes, ``e = a_hat x (R^T e_z)``, is the small
rotation that would align the two: ``tilt_gain * e`` is added to the rate and ``bias_gain * e``
is integrated into the gyro bias. ``e`` is perpendicular to the up axis, so the correction never
touches yaw: yaw is the gyro's alone. The correction fades out when the specific force's norm is
far from g (impacts, pushes). During a short start-up window the gain is higher, and if the
robot stands still the gyro's mean becomes the bias of all three axes.

Scalar maths on Python floats (the vectors are 3 and 4 long): nothing survives a call. The
quaternion helpers are in :mod:`firmware_py.estimation.quaternion`.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.estimation.config import AttitudeConfig
from firmware_py.estimation.quaternion import integrate_quaternion_wxyz, quaternion_from_tilt_wxyz


def acceleration_in_world_m_s2(
    q: np.ndarray, specific_force_m_s2: np.ndarray, gravity_m_s2: float, out: np.ndarray
) -> np.ndarray:
    """The IMU's linear acceleration in world ``a = R f + (0, 0, -g)`` [m/s^2] into ``out``.

    ``q`` (w, x, y, z) is the IMU's orientation, ``f`` its specific force in IMU axes.
    """
    w, x, y, z = q.tolist()  # Python floats: cheaper than numpy scalars, the same values
    fx, fy, fz = specific_force_m_s2.tolist()
    out[0] = (
        (1.0 - 2.0 * (y * y + z * z)) * fx + 2.0 * (x * y - z * w) * fy + 2.0 * (x * z + y * w) * fz
    )
    out[1] = (
        2.0 * (x * y + z * w) * fx + (1.0 - 2.0 * (x * x + z * z)) * fy + 2.0 * (y * z - x * w) * fz
    )
    out[2] = (
        2.0 * (x * z - y * w) * fx
        + 2.0 * (y * z + x * w) * fy
        + (1.0 - 2.0 * (x * x + y * y)) * fz
        - gravity_m_s2
    )
    return out


def tilt_error(q: np.ndarray, specific_force_m_s2: np.ndarray) -> tuple[float, float, float, float]:
    """``(e_x, e_y, e_z, |f|)``: measured-up x believed-up, in IMU axes, and the force norm.

    ``|e|`` is the sine of the tilt error; zero vector when the force is zero.
    """
    w, x, y, z = q.tolist()
    # Believed up axis in IMU axes: R^T e_z, the third row of R.
    ux = 2.0 * (x * z - w * y)
    uy = 2.0 * (y * z + w * x)
    uz = w * w - x * x - y * y + z * z
    fx, fy, fz = specific_force_m_s2.tolist()
    norm = math.sqrt(fx * fx + fy * fy + fz * fz)
    if norm <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    fx, fy, fz = fx / norm, fy / norm, fz / norm
    return fy * uz - fz * uy, fz * ux - fx * uz, fx * uy - fy * ux, norm


class AttitudeFilter:
    """The complementary filter's state: orientation IMU -> world (w, x, y, z), gyro bias.

    ``quaternion_wxyz``, ``gyro_bias_rad_s`` and ``angular_velocity_rad_s`` (the gyro minus
    the bias, IMU axes) are updated in place by :meth:`update`.
    Until the first update (or after :meth:`reset` without a quaternion) the filter is not
    initialised; the first update takes roll and pitch from the accelerometer.
    """

    def __init__(self, config: AttitudeConfig, gravity_m_s2: float) -> None:
        self.config = config
        self.gravity_m_s2 = gravity_m_s2
        self.quaternion_wxyz = np.array([1.0, 0.0, 0.0, 0.0])
        self.gyro_bias_rad_s = np.zeros(3)
        self.angular_velocity_rad_s = np.zeros(3)
        self._gyro_sum = np.zeros(3)
        # Element writes of Python floats into memoryviews: the cheapest (the same values).
        self._bias_out = memoryview(self.gyro_bias_rad_s)
        self._rate_out = memoryview(self.angular_velocity_rad_s)
        self.reset()

    def reset(self, quaternion_wxyz: np.ndarray | None = None) -> None:
        """Start over: from ``quaternion_wxyz`` if given, else from the next accelerometer
        reading; zero bias, start-up window again."""
        self.initialised = quaternion_wxyz is not None
        if quaternion_wxyz is not None:
            np.copyto(self.quaternion_wxyz, quaternion_wxyz)
            self.quaternion_wxyz /= math.sqrt(float(self.quaternion_wxyz @ self.quaternion_wxyz))
        self.gyro_bias_rad_s[:] = 0.0
        self._gyro_sum[:] = 0.0
        self.elapsed_s = 0.0
        self._startup_samples = 0
        self._still = True
        self._startup_done = self.config.startup_s <= 0.0

    def update(
        self,
        gyro_rad_s: np.ndarray,
        specific_force_m_s2: np.ndarray,
        imu_quaternion_wxyz: np.ndarray,
        dt_s: float,
        acceleration_in_world_m_s2: np.ndarray | None = None,
    ) -> np.ndarray:
        """One step [s]: gyro and specific force in IMU axes; ``imu_quaternion_wxyz`` (the
        IMU's own orientation output) is read only to initialise. Until initialised (in free
        fall without an IMU orientation) the orientation is only integrated.

        ``acceleration_in_world_m_s2``: the body's linear acceleration as estimated elsewhere
        (the CoM filter's, last cycle) [m/s^2]. The tilt correction fades out as its
        horizontal part grows: the accelerometer then reads more than gravity. (Subtracting
        it from the specific force instead was tried: that estimate contains the IMU's own
        tilt error, so the correction only slowed down, and pushes still pulled the tilt.)
        """
        c = self.config
        q = self.quaternion_wxyz
        if not self.initialised:
            self._initialise(specific_force_m_s2, imu_quaternion_wxyz)
        weight = 1.0
        if acceleration_in_world_m_s2 is not None:
            ax, ay, _ = acceleration_in_world_m_s2.tolist()  # no slice to make
            horizontal = math.hypot(ax, ay)
            weight = 1.0 - horizontal / c.horizontal_accel_gate_m_s2
            # max(0.0, x) and min(limit, x) below as the builtins' comparisons (the first
            # argument kept unless the second is greater, or smaller): their values, without
            # a call each (eight a cycle)
            weight = weight if weight > 0.0 else 0.0
        ex, ey, ez, norm = tilt_error(q, specific_force_m_s2)
        fade = 1.0 - abs(norm - self.gravity_m_s2) / c.accel_gate_m_s2
        weight *= fade if fade > 0.0 else 0.0
        startup = not self._startup_done
        kp = (c.startup_tilt_gain_per_s if startup else c.tilt_gain_per_s) * weight
        gx, gy, gz = gyro_rad_s.tolist()
        if not startup:
            ki_dt = c.bias_gain_per_s2 * weight * dt_s
            b = self.gyro_bias_rad_s
            limit = c.max_bias_rad_s
            low = -limit
            bx, by, bz = b.tolist()
            bx, by, bz = bx - ki_dt * ex, by - ki_dt * ey, bz - ki_dt * ez
            bx, by, bz = (bx if bx > low else low, by if by > low else low,
                          bz if bz > low else low)  # fmt: skip
            bx, by, bz = (bx if bx < limit else limit, by if by < limit else limit,
                          bz if bz < limit else limit)  # fmt: skip
            bias = self._bias_out
            bias[0], bias[1], bias[2] = bx, by, bz
        else:
            self._accumulate_still_gyro(gx, gy, gz)
            bx, by, bz = self.gyro_bias_rad_s.tolist()
        rx, ry, rz = gx - bx, gy - by, gz - bz
        rate = self._rate_out
        rate[0], rate[1], rate[2] = rx, ry, rz
        integrate_quaternion_wxyz(q, rx + kp * ex, ry + kp * ey, rz + kp * ez, dt_s)
        self.elapsed_s += dt_s
        if startup and self.elapsed_s >= c.startup_s:
            self._finish_startup()
        return q

    def _initialise(self, specific_force_m_s2: np.ndarray, imu_quaternion_wxyz: np.ndarray) -> None:
        """First orientation: the IMU's own, or the accelerometer's tilt once it reads ~g."""
        q = self.quaternion_wxyz
        if self.config.initial_orientation_from_imu:
            norm = math.sqrt(float(imu_quaternion_wxyz @ imu_quaternion_wxyz))
            if norm > 0.5:  # a zero or garbage quaternion: fall back to the accelerometer
                np.divide(imu_quaternion_wxyz, norm, out=q)
                self.initialised = True
                return
        f = specific_force_m_s2
        norm = math.sqrt(float(f @ f))
        if abs(norm - self.gravity_m_s2) < self.config.accel_gate_m_s2:
            quaternion_from_tilt_wxyz(f, 0.0, q)
            self.initialised = True

    def _accumulate_still_gyro(self, gx: float, gy: float, gz: float) -> None:
        if math.sqrt(gx * gx + gy * gy + gz * gz) > self.config.still_gyro_rad_s:
            self._still = False
        s = self._gyro_sum
        s[0] += gx
        s[1] += gy
        s[2] += gz
        self._startup_samples += 1

    def _finish_startup(self) -> None:
        self._startup_done = True
        if self._still and self._startup_samples > 0:
            limit = self.config.max_bias_rad_s
            np.divide(self._gyro_sum, self._startup_samples, out=self.gyro_bias_rad_s)
            np.clip(self.gyro_bias_rad_s, -limit, limit, out=self.gyro_bias_rad_s)
