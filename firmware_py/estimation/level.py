"""Accelerometer level calibration from the leg kinematics, while standing still.

A MEMS accelerometer's turn-on bias (0.05 m/s^2 a BMI088-class part) is indistinguishable
from tilt for the attitude filter: at rest it reads ``g * up + b``, so the filter settles
``|b| / g`` off level (0.3 deg per 0.05 m/s^2), and the leg odometry carries that tilt to the
CoM (about 4 mm at 0.7 m). Standing on level ground with both soles flat, the kinematics give
the true up direction in IMU axes without the accelerometer: ``u = R_imu^T R_sole e_z`` (the
pelvis orientation cancels out of the relative rotation). Averaged over ``duration_s`` of
stillness (gyro quiet, both feet loaded) that follows ``settle_s`` of it,
``b = mean(f) - g * mean(u)``; the bias is kept for
the rest of the run and the filter's tilt is aligned with ``u`` once, at that moment.

It runs once per :meth:`LevelCalibration.reset`: the assumption (level ground, flat soles)
holds where the robot is started, not necessarily where it walks.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.estimation.config import LevelConfig


class LevelCalibration:
    """The accelerometer bias (IMU axes) [m/s^2] learnt while standing still (see above)."""

    def __init__(self, config: LevelConfig, gravity_m_s2: float) -> None:
        self.config = config
        self.gravity_m_s2 = gravity_m_s2
        self.bias_m_s2 = np.zeros(3)
        self.up_in_imu = np.zeros(3)  # the kinematic up of the calibration [-]
        self._force_sum = np.zeros(3)
        self._up_sum = np.zeros(3)
        self.reset()

    def reset(self) -> None:
        """Forget the bias; calibrate again at the next still stand."""
        self.done = not self.config.enabled
        self.bias_m_s2[:] = 0.0
        self._restart()

    def _restart(self) -> None:
        self._force_sum[:] = 0.0
        self._up_sum[:] = 0.0
        self._samples = 0
        self.elapsed_s = 0.0

    def update(self, specific_force_m_s2: np.ndarray, gyro_rad_s: np.ndarray,
               up_in_imu: np.ndarray, left_force_n: float, right_force_n: float,
               dt_s: float) -> bool:
        """One cycle of ``dt_s`` [s]; True in the cycle the calibration completes.

        ``specific_force_m_s2`` raw (bias included) and ``gyro_rad_s`` (its bias removed)
        in IMU axes,
        ``up_in_imu`` the kinematic up [-], the feet's vertical forces [N].
        """
        if self.done:
            return False
        c = self.config
        g = gyro_rad_s
        quiet = math.sqrt(float(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])) < c.still_gyro_rad_s
        if not (quiet and min(left_force_n, right_force_n) >= c.min_foot_force_n):
            self._restart()
            return False
        self.elapsed_s += dt_s
        if self.elapsed_s <= c.settle_s + 1e-9:
            return False
        self._force_sum += specific_force_m_s2
        self._up_sum += up_in_imu
        self._samples += 1
        if self.elapsed_s < c.settle_s + c.duration_s - 1e-9:
            return False
        n = self._samples
        up = self._up_sum / n
        up /= math.sqrt(float(up @ up))
        np.copyto(self.up_in_imu, up)
        bias = self._force_sum / n - self.gravity_m_s2 * up
        size = math.sqrt(float(bias @ bias))
        if size > c.max_bias_m_s2:  # not a bias: the assumption (level, flat, still) failed
            self._restart()
            return False
        np.copyto(self.bias_m_s2, bias)
        self.done = True
        return True
