"""Tilt correction from the stance soles: on level ground a flat, loaded sole is level.

The attitude filter's tilt comes from the accelerometer, which while walking reads the body's
accelerations as well as gravity (its correction is faded out for most of a step) and from the
gyro, whose residual bias then drifts the tilt by a few hundredths of a degree per second:
0.3 deg after a few steps, which the leg odometry turns into 4 mm of CoM error. The stance
foot knows better: where the ground is level (the paper's bricks, the start-up floor: the
assumption of :mod:`~firmware_py.estimation.level`), a sole that carries weight with its CoP
well inside it (not rolling on an edge) has world up as its z axis, and the leg kinematics
carry that into IMU axes independently of the estimated attitude: ``u = R_imu^T R_sole e_z``.
Every cycle with such a sole, the filter's orientation is turned towards ``u`` at
``stance_tilt_gain_per_s`` (a complementary filter, as the accelerometer's correction: the
axis ``u x b``, ``b`` the believed up in IMU axes; yaw untouched).
"""

from __future__ import annotations

import numpy as np

from firmware_py.estimation.config import LevelConfig
from firmware_py.estimation.cop import cop_in_sensor_frame
from firmware_py.estimation.quaternion import integrate_quaternion_wxyz
from firmware_py.model import RobotModel
from firmware_py.runtime.state import ForceTorqueState


class StanceTilt:
    """The stance soles' tilt correction of the attitude (see the module docstring)."""

    def __init__(self, config: LevelConfig, model: RobotModel, sides: tuple[str, str],
                 sensor_height_m: tuple[float, float],
                 half_extent_m: tuple[tuple[float, float], tuple[float, float]]) -> None:
        self.config = config
        self.model = model
        self._sole_ids = tuple(model.sole_frame_id[side] for side in sides)
        self.sensor_height_m = sensor_height_m
        self.half_extent_m = half_extent_m
        self._cop = np.zeros(3)
        self._up_sum = np.zeros(3)
        self.up_in_imu = np.zeros(3)
        self.flat = [False, False]  # which soles counted this cycle
        self.corrections = 0  # cycles with a correction, since construction

    def _is_flat(self, i: int, sensor: ForceTorqueState) -> bool:
        c = self.config
        if float(sensor.force_n[2]) < c.stance_min_force_n:
            return False
        cop_in_sensor_frame(sensor.force_n, sensor.torque_nm, self.sensor_height_m[i], self._cop)
        hx, hy = self.half_extent_m[i]
        f = c.stance_cop_fraction
        return abs(float(self._cop[0])) <= f * hx and abs(float(self._cop[1])) <= f * hy

    def update(self, quaternion_wxyz: np.ndarray, sensors: tuple[ForceTorqueState,
               ForceTorqueState], dt_s: float) -> bool:
        """Turn the IMU orientation ``quaternion_wxyz`` (in place) towards the flat soles' up;
        uses the placements of the last kinematics on ``model.data``. True if it did."""
        gain = self.config.stance_tilt_gain_per_s
        if gain <= 0.0:
            return False
        placements = self.model.data.oMf
        total = self._up_sum
        total[:] = 0.0
        for i in (0, 1):
            self.flat[i] = self._is_flat(i, sensors[i])
            if self.flat[i]:
                total += placements[self._sole_ids[i]].rotation[:, 2]
        if not (self.flat[0] or self.flat[1]):
            return False
        up = self.up_in_imu
        np.matmul(total, placements[self.model.imu_frame_id].rotation, out=up)  # R_imu^T
        up /= float(np.sqrt(up @ up))
        w, x, y, z = (float(v) for v in quaternion_wxyz)
        # The world z axis in IMU axes as the filter believes it.
        bx, by, bz = 2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)
        ux, uy, uz = float(up[0]), float(up[1]), float(up[2])
        # q * d with d turning u onto b: the rate along u x b.
        ex, ey, ez = uy * bz - uz * by, uz * bx - ux * bz, ux * by - uy * bx
        integrate_quaternion_wxyz(quaternion_wxyz, gain * ex, gain * ey, gain * ez, dt_s)
        self.corrections += 1
        return True
