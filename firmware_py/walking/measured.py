"""What the walking controllers read from the runtime state, in the forms they use.

The pelvis attitude is the IMU's (its frame is aligned with the pelvis, robot description
``[frames.imu]``); its angular velocity is the gyro's, turned into world axes; the pelvis
linear velocity, needed only for the small velocity-product terms of the inverse dynamics, is
taken as the CoM velocity estimate. Contact is an ankle F/T normal force above a threshold.

Given an ``attitude`` source (any object with ``pelvis_quaternion_wxyz`` and
``pelvis_angular_velocity_rad_s`` in pelvis axes, e.g. the
:class:`~firmware_py.estimation.StateEstimator`, updated before the controller each cycle),
the pelvis attitude and rate are that filtered estimate instead of the raw IMU sample (whose
white noise and bias would otherwise enter the feedback directly).
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.estimation.quaternion import rotation_from_quaternion
from firmware_py.runtime.state import RobotState


class MeasuredState:
    """Preallocated views of one cycle's measurements (refreshed by :meth:`update`)."""

    def __init__(self, attitude: object | None = None) -> None:
        self.attitude = attitude
        self.quaternion_xyzw = np.array([0.0, 0.0, 0.0, 1.0])
        self.rotation_pelvis_to_world = np.eye(3)
        self.angular_velocity_in_world_rad_s = np.zeros(3)
        self.cop_feet_in_world_m = np.zeros((2, 2))  # rows: right, left
        self.foot_force_z_n = np.zeros(2)
        self.foot_loaded = np.zeros(2, dtype=bool)
        self.time_s = 0.0
        self._quaternion_out = memoryview(self.quaternion_xyzw)
        self._cop_rows = (self.cop_feet_in_world_m[0], self.cop_feet_in_world_m[1])

    def update(self, state: RobotState, contact_force_n: float) -> None:
        """Read the cycle's IMU, F/T and CoP estimates and the clock."""
        source = self.attitude
        if source is not None:
            quaternion, gyro = source.pelvis_quaternion_wxyz, source.pelvis_angular_velocity_rad_s
        else:
            quaternion, gyro = state.sensors.imu.quaternion_wxyz, state.sensors.imu.gyro_rad_s
        # Python floats: numpy's float64 arithmetic (sqrt correctly rounded in both), cheaper.
        w, x, y, z = quaternion.tolist()
        norm = math.sqrt(w * w + x * x + y * y + z * z)
        if norm < 1e-9:
            w, x, y, z, norm = 1.0, 0.0, 0.0, 0.0, 1.0
        w, x, y, z = w / norm, x / norm, y / norm, z / norm
        out = self._quaternion_out
        out[0], out[1], out[2], out[3] = x, y, z, w
        r = rotation_from_quaternion(w, x, y, z, self.rotation_pelvis_to_world)
        np.matmul(r, gyro, out=self.angular_velocity_in_world_rad_s)
        estimate, sensors = state.estimate, state.sensors
        cop = self._cop_rows
        cop[0][:] = estimate.cop_right_in_world_m
        cop[1][:] = estimate.cop_left_in_world_m
        forces = self.foot_force_z_n
        forces[0], forces[1] = sensors.ft_right.force_n[2], sensors.ft_left.force_n[2]
        np.greater(forces, contact_force_n, out=self.foot_loaded)
        self.time_s = state.time_ns * 1e-9
