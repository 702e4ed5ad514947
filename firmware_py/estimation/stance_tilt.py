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

import math

import numpy as np

from firmware_py.estimation.config import LevelConfig
from firmware_py.estimation.quaternion import integrate_quaternion_wxyz
from firmware_py.model import RobotModel


def soles_up_in_imu(model: RobotModel, sole_ids: tuple[int, int], use: tuple[bool, bool],
                    total_out: np.ndarray, up_out: np.ndarray) -> np.ndarray:
    """The mean z axis of the ``use``d soles in IMU axes, ``R_imu^T sum R_sole e_z``,
    normalised, into ``up_out`` (the placements of the last kinematics on ``model.data``;
    the pelvis orientation cancels). At least one sole must be used."""
    return soles_axis_in_imu(model, sole_ids, use, 2, total_out, up_out)


def soles_axis_in_imu(model: RobotModel, sole_ids: tuple[int, int], use: tuple[bool, bool],
                      axis: int, total_out: np.ndarray, out: np.ndarray) -> np.ndarray:
    """The mean of the ``use``d soles' ``axis`` (0 x forward, 1 y, 2 z up) in IMU axes,
    normalised, into ``out`` (as :func:`soles_up_in_imu`)."""
    placements = model.data.oMf
    total_out[:] = 0.0
    for i in (0, 1):
        if use[i]:
            total_out += placements[sole_ids[i]].rotation[:, axis]
    np.matmul(total_out, placements[model.imu_frame_id].rotation, out=out)
    out /= float(np.sqrt(out @ out))
    return out


class StanceTilt:
    """The stance soles' tilt correction of the attitude (see the module docstring)."""

    def __init__(self, config: LevelConfig, model: RobotModel, sides: tuple[str, str],
                 half_extent_m: tuple[tuple[float, float], tuple[float, float]]) -> None:
        self.config = config
        self.model = model
        self._sole_ids = (model.sole_frame_id[sides[0]], model.sole_frame_id[sides[1]])
        self.half_extent_m = half_extent_m
        self._up_sum = np.zeros(3)
        self.up_in_imu = np.zeros(3)
        # The soles' z axes (rotation columns) and the IMU's rotation as views of pinocchio's
        # placements (see RobotModel.placement_views).
        self._sole_up = tuple(model.placement_views(i)[1][:, 2] for i in self._sole_ids)
        self._imu_rotation = model.placement_views(model.imu_frame_id)[1]
        self.flat = [False, False]  # which soles counted this cycle
        self.corrections = 0  # cycles with a correction, since construction

    def _is_flat(self, i: int, vertical_force_n: float, cop_in_sole_m: list[float]) -> bool:
        """Whether sole ``i`` carries enough [N] with its CoP (sensor frame [m], Python
        floats) well inside it."""
        c = self.config
        if vertical_force_n < c.stance_min_force_n:
            return False
        hx, hy = self.half_extent_m[i]
        f = c.stance_cop_fraction
        px, py, _ = cop_in_sole_m
        return abs(px) <= f * hx and abs(py) <= f * hy

    def _flat_soles_up(self) -> tuple[float, float, float]:
        """:func:`soles_up_in_imu` of the flat soles, into ``up_in_imu`` (and its sum into
        ``_up_sum``): numpy's numbers, bit for bit. The sum and the normalisation in Python
        floats (numpy's element-wise adds from 0.0, its dot product and division); the
        rotation into IMU axes by ndarray.dot: the BLAS call np.matmul makes for a vector
        times a column-major matrix, the same numbers, a third of matmul's cost."""
        tx = ty = tz = 0.0
        for i in (0, 1):
            if self.flat[i]:
                cx, cy, cz = self._sole_up[i].tolist()
                tx, ty, tz = tx + cx, ty + cy, tz + cz
        total = self._up_sum
        total[0], total[1], total[2] = tx, ty, tz
        up = self.up_in_imu
        total.dot(self._imu_rotation, out=up)
        ux, uy, uz = up.tolist()
        norm = math.sqrt(ux * ux + uy * uy + uz * uz)
        ux, uy, uz = ux / norm, uy / norm, uz / norm
        up[0], up[1], up[2] = ux, uy, uz
        return ux, uy, uz

    def update(self, quaternion_wxyz: np.ndarray, vertical_force_n: tuple[float, float],
               cop_in_sole_m: np.ndarray, dt_s: float) -> bool:
        """Turn the IMU orientation ``quaternion_wxyz`` (in place) towards the flat soles' up;
        ``vertical_force_n`` each foot's F/T force z [N] and ``cop_in_sole_m`` its CoP in its
        sensor frame (rows in the sides' order, read only where the force is above
        ``stance_min_force_n``); uses the placements of the last kinematics on
        ``model.data``. True if it did."""
        gain = self.config.stance_tilt_gain_per_s
        if gain <= 0.0:
            return False
        cops = cop_in_sole_m.tolist()  # both rows as Python floats, one conversion
        flat = self.flat
        flat[0] = self._is_flat(0, vertical_force_n[0], cops[0])
        flat[1] = self._is_flat(1, vertical_force_n[1], cops[1])
        if not (self.flat[0] or self.flat[1]):
            return False
        ux, uy, uz = self._flat_soles_up()
        w, x, y, z = quaternion_wxyz.tolist()
        # The world z axis in IMU axes as the filter believes it.
        bx, by, bz = 2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)
        # q * d with d turning u onto b: the rate along u x b.
        ex, ey, ez = uy * bz - uz * by, uz * bx - ux * bz, ux * by - uy * bx
        integrate_quaternion_wxyz(quaternion_wxyz, gain * ex, gain * ey, gain * ez, dt_s)
        self.corrections += 1
        return True
