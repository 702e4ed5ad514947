"""The harness's stand-in for the state estimator: the plant's ground truth into a RobotState.

What the real estimator (``firmware_py/estimation``) will compute from the IMU, the joint
encoders and the ankle F/T sensors is read here from the plant, simply:

- joints: positions and velocities of the plant's joints;
- IMU: the pelvis attitude (the IMU frame is aligned with the pelvis) and its angular velocity
  in IMU axes; the specific force is not used by the controller and left at zero;
- ankle F/T: the plant's sensor wrenches (foot on leg, at the sensor, in sensor axes);
- estimate: the whole-body CoM and its velocity (ground truth), the DCM
  ``xi = c + c_dot / omega`` (x, y), each foot's CoP from its F/T wrench and the sensor's pose
  (the sole plane lies ``h`` below the sensor frame, ``h`` from the description's sole frame),
  and their force-weighted mean; push detection as in the LIP walker: the measured DCM leaving
  its one-cycle LIP prediction (under the measured CoP) by more than a threshold sets
  ``replan_requested``.

Optional seeded white noise on the CoM (position, velocity) mimics an estimator's error.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.runtime.state import ForceTorqueState, RobotState
from sim_bus.plant import Plant
from sim_bus.plant.body import whole_body_com
from sim_bus.plant.frames import rotation_from_quaternion

SIDES = ("right", "left")


class GroundTruthEstimator:
    """Fills ``state`` from the plant every cycle (see the module docstring)."""

    def __init__(self, plant: Plant, omega: float, *, push_threshold_m: float = 3e-3,
                 com_noise_m: float = 0.0, com_velocity_noise_m_s: float = 0.0,
                 rng: np.random.Generator | None = None, dt_s: float = 0.005) -> None:
        self.plant = plant
        self.omega = omega
        self.push_threshold_m = push_threshold_m
        self.com_noise_m = com_noise_m
        self.com_velocity_noise_m_s = com_velocity_noise_m_s
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.dt_s = dt_s
        d = plant.description
        self.sole_height_below_sensor_m = {}
        for foot in d.feet:
            frame = next(f for f in d.frames if f.name == foot.sole_frame)
            self.sole_height_below_sensor_m[foot.side] = -frame.origin_xyz_m[2]
        self.foot_links = {foot.side: foot.link for foot in d.feet}
        self._predicted_dcm: tuple[float, float] | None = None
        self.last_innovation_m = 0.0

    def update(self, state: RobotState, contact_force_n: float = 20.0) -> None:
        """Read the plant into ``state`` (joints, sensors, estimate)."""
        plant = self.plant
        np.copyto(state.joints.position_rad, plant.joint_arrays.position_rad)
        np.copyto(state.joints.velocity_rad_s, plant.joint_arrays.velocity_rad_s)
        _, quaternion = plant.base_pose()
        _, angular = plant.base_twist()
        rotation = rotation_from_quaternion(quaternion)
        imu = state.sensors.imu
        imu.quaternion_wxyz[:] = (quaternion[3], quaternion[0], quaternion[1], quaternion[2])
        imu.gyro_rad_s[:] = rotation.T @ angular
        imu.last_update_cycle = state.cycle
        est = state.estimate
        com, com_velocity = whole_body_com(plant.body)
        est.com_position_in_world_m[:] = com
        est.com_velocity_in_world_m_s[:] = com_velocity
        if self.com_noise_m > 0.0:
            est.com_position_in_world_m[0:2] += self.rng.normal(0.0, self.com_noise_m, 2)
        if self.com_velocity_noise_m_s > 0.0:
            est.com_velocity_in_world_m_s[0:2] += self.rng.normal(
                0.0, self.com_velocity_noise_m_s, 2)
        c, v = est.com_position_in_world_m, est.com_velocity_in_world_m_s
        est.dcm_in_world_m[0] = c[0] + v[0] / self.omega
        est.dcm_in_world_m[1] = c[1] + v[1] / self.omega
        total, weighted_x, weighted_y = 0.0, 0.0, 0.0
        for side, ft, cop in (("right", state.sensors.ft_right, est.cop_right_in_world_m),
                              ("left", state.sensors.ft_left, est.cop_left_in_world_m)):
            fz = self._foot_cop(side, ft, cop, state.cycle)
            if fz > contact_force_n:
                total += fz
                weighted_x += fz * cop[0]
                weighted_y += fz * cop[1]
        if total > 0.0:
            est.cop_measured_in_world_m[0] = weighted_x / total
            est.cop_measured_in_world_m[1] = weighted_y / total
        self._detect_push(state)

    def _foot_cop(self, side: str, ft: ForceTorqueState, cop_out: np.ndarray, cycle: int) -> float:
        """Sensor wrench into ``ft`` and the foot's CoP [m] into ``cop_out``; returns f_z [N]."""
        force, torque = self.plant.ft_wrench(side)
        ft.force_n[:] = force
        ft.torque_nm[:] = torque
        ft.last_update_cycle = cycle
        fz = float(force[2])
        position, quaternion = self.plant.link_pose_in_world(self.foot_links[side])
        if fz <= 1e-6:
            cop_out[:] = position[0:2]
            return fz
        h = self.sole_height_below_sensor_m[side]
        local = np.array([(-torque[1] - force[0] * h) / fz, (torque[0] - force[1] * h) / fz, -h])
        world = position + rotation_from_quaternion(quaternion) @ local
        cop_out[:] = world[0:2]
        return fz

    def _detect_push(self, state: RobotState) -> None:
        """Innovation of the DCM against its one-cycle LIP prediction; sets replan_requested."""
        est = state.estimate
        xi = (float(est.dcm_in_world_m[0]), float(est.dcm_in_world_m[1]))
        if self._predicted_dcm is not None:
            innovation = max(abs(xi[0] - self._predicted_dcm[0]),
                             abs(xi[1] - self._predicted_dcm[1]))
            self.last_innovation_m = innovation
            if innovation > self.push_threshold_m:
                est.replan_requested = True
                est.push_count += 1
                est.push_last_size_m = innovation
                est.push_last_time_ns = state.time_ns
        g = math.exp(self.omega * self.dt_s)
        u = est.cop_measured_in_world_m
        self._predicted_dcm = (u[0] + (xi[0] - u[0]) * g, u[1] + (xi[1] - u[1]) * g)
