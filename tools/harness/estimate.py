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
  and their force-weighted mean;
- push detection by momentum (Newton on the whole robot): the horizontal external force is
  ``m c_ddot - sum F_ft`` (the CoM acceleration by a difference of the CoM velocity, the ankle
  F/T forces turned into world axes); above ``push_force_threshold_n`` for
  ``push_confirm_cycles`` cycles in a row it sets ``replan_requested``, every cycle while it
  lasts. A touchdown makes up to 25 ms of false force: the foot's mass below the sensor
  stops at once. (The LIP walker's test, the DCM leaving its one-cycle LIP prediction, does
  not work on the whole robot: walking alone moves the DCM up to 7 mm per cycle off that
  prediction, where a 100 N push adds 2.9 mm.)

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

    def __init__(self, plant: Plant, omega: float, *, push_force_threshold_n: float = 30.0,
                 push_confirm_cycles: int = 6,
                 com_noise_m: float = 0.0, com_velocity_noise_m_s: float = 0.0,
                 rng: np.random.Generator | None = None, dt_s: float = 0.005) -> None:
        self.plant = plant
        self.omega = omega
        self.push_force_threshold_n = push_force_threshold_n
        self.push_confirm_cycles = push_confirm_cycles
        self._cycles_above = 0
        self.mass_kg = plant.body.total_mass_kg
        self._previous_com_velocity: np.ndarray | None = None
        self._contact_force = np.zeros(3)
        self.external_force_n = np.zeros(2)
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
        self._contact_force.fill(0.0)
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
        self._detect_push(state, com_velocity)

    def _foot_cop(self, side: str, ft: ForceTorqueState, cop_out: np.ndarray, cycle: int) -> float:
        """Sensor wrench into ``ft`` and the foot's CoP [m] into ``cop_out``; returns f_z [N]."""
        force, torque = self.plant.ft_wrench(side)
        ft.force_n[:] = force
        ft.torque_nm[:] = torque
        ft.last_update_cycle = cycle
        fz = float(force[2])
        position, quaternion = self.plant.link_pose_in_world(self.foot_links[side])
        self._contact_force += rotation_from_quaternion(quaternion) @ force
        if fz <= 1e-6:
            cop_out[:] = position[0:2]
            return fz
        h = self.sole_height_below_sensor_m[side]
        local = np.array([(-torque[1] - force[0] * h) / fz, (torque[0] - force[1] * h) / fz, -h])
        world = position + rotation_from_quaternion(quaternion) @ local
        cop_out[:] = world[0:2]
        return fz

    def _detect_push(self, state: RobotState, com_velocity: np.ndarray) -> None:
        """External horizontal force from the momentum balance; sets ``replan_requested``."""
        if self._previous_com_velocity is not None:
            for k in range(2):
                acceleration = (com_velocity[k] - self._previous_com_velocity[k]) / self.dt_s
                self.external_force_n[k] = (self.mass_kg * acceleration
                                            - self._contact_force[k])
            size = math.hypot(self.external_force_n[0], self.external_force_n[1])
            self._cycles_above = self._cycles_above + 1 if size > self.push_force_threshold_n \
                else 0
            if self._cycles_above >= self.push_confirm_cycles:
                est = state.estimate
                est.replan_requested = True
                est.push_count += 1
                est.push_last_size_m = size / (self.mass_kg * self.omega) * self.dt_s
                est.push_last_time_ns = state.time_ns
        self._previous_com_velocity = np.array(com_velocity, dtype=float)
