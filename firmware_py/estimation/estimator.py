"""The state estimator of the 200 Hz cycle (implements the runtime's ``Estimator``).

One :meth:`StateEstimator.update` per cycle, in this order:

1. attitude: the pelvis IMU's gyro and accelerometer -> IMU orientation (Mahony filter), and
   from the IMU's mounting the pelvis orientation and angular velocity;
2. contacts: each foot's F/T vertical force, with hysteresis;
3. odometry: leg forward kinematics (pinocchio) with that orientation, the pelvis placed so
   that the stance feet stay where they landed -> the kinematic CoM, the feet's poses;
4. measured CoP: per foot in contact from its F/T wrench, in world, and combined;
5. CoM Kalman filter (:class:`~firmware_py.estimation.com_filter.ComStateFilter`): the
   kinematic CoM, the IMU's acceleration carried to the CoM; DCM = c + v / omega;
6. the external force from the momentum balance
   (:class:`~firmware_py.estimation.external_force.ExternalForceObserver`): the IMU's
   acceleration carried to the CoM, the F/T forces turned into world axes with the feet's
   estimated orientation, the sole plates' momentum below the sensors;
7. push detection against ``state.plan.dcm_desired_in_world_m`` and on that force.

It writes ``state.estimate`` in place and keeps the rest for the controller and for tests:
``pelvis_quaternion_wxyz``, ``odometry`` (its ``q``, base position, feet poses), ``v`` (the
pinocchio velocity: pelvis origin velocity and angular velocity in pelvis axes, joint rates),
``base_velocity_in_world_m_s``, ``contacts``, ``com.acceleration_m_s2``, ``push``,
``external_force`` and its ``external_force_in_world_n`` (3 entries [N], world axes, the
horizontal offset removed; the same array every cycle, for telemetry). A foot out
of contact gets its sole centre as its CoP (there is no pressure to measure); with no foot in
contact the combined CoP keeps its last value. No per-cycle allocation survives a call.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from firmware_py.errors import FirmwareError
from firmware_py.estimation.attitude import AttitudeFilter, acceleration_in_world_m_s2
from firmware_py.estimation.com_filter import ComStateFilter
from firmware_py.estimation.config import EstimatorConfig
from firmware_py.estimation.contact import LEFT, RIGHT, SIDES, FootContacts
from firmware_py.estimation.cop import (
    combine_cops_xy,
    cop_in_sensor_frame,
    sensor_height_above_sole_m,
)
from firmware_py.estimation.external_force import BelowSensorMomentum, ExternalForceObserver
from firmware_py.estimation.level import LevelCalibration
from firmware_py.estimation.odometry import LegOdometry
from firmware_py.estimation.push import PushDetector, dcm_error_m, unexplained_dcm_rate_m_s
from firmware_py.estimation.quaternion import (
    align_up_wxyz,
    align_yaw_wxyz,
    quaternion_multiply_wxyz,
)
from firmware_py.estimation.stance_tilt import StanceTilt, soles_axis_in_imu, soles_up_in_imu
from firmware_py.model import RobotModel
from firmware_py.runtime.state import EstimateState, ForceTorqueState, RobotState
from protocol.robot import RobotDescription


class StateEstimator:
    """Attitude, kinematics, CoM/DCM, measured CoP and push detection, in place.

    ``model`` is the firmware's pinocchio model of ``description`` (default: the model's own;
    it must have a left and a right foot and the model's joints; the IMU frame, feet and
    F/T sensors are taken from the model); the estimator runs its kinematics on ``model.data``, so a
    component that needs the data afterwards runs its own update. ``config`` defaults to
    :class:`EstimatorConfig`.
    """

    def __init__(
        self,
        model: RobotModel,
        description: RobotDescription | None = None,
        config: EstimatorConfig | None = None,
    ) -> None:
        self.model = model
        self.description = description if description is not None else model.description
        sides = sorted(foot.side for foot in self.description.feet)
        if sides != sorted(SIDES) or self.description.joint_names != model.index.joint_names:
            raise FirmwareError(
                f"StateEstimator: description {self.description.name!r} must have feet "
                f"{sorted(SIDES)} (has {sides}) and the model's joints"
            )
        self.config = config if config is not None else EstimatorConfig()
        c = self.config
        self.omega_per_s = c.lip_omega_per_s
        self.attitude = AttitudeFilter(c.attitude, c.gravity_m_s2)
        self.level = LevelCalibration(c.level, c.gravity_m_s2)
        self.specific_force_m_s2 = np.zeros(3)  # the accelerometer less the level bias
        self._up_in_imu = np.zeros(3)
        self._soles_up = np.zeros(3)
        self._soles_forward_in_imu = np.zeros(3)
        self.heading_aligned_rad = 0.0  # the heading the level calibration removed [rad]
        self._sole_ids = (model.sole_frame_id[SIDES[LEFT]], model.sole_frame_id[SIDES[RIGHT]])
        self._com_before_m = np.zeros(3)
        self.contacts = FootContacts(c.contact)
        self.odometry = LegOdometry(model, c.odometry)
        self.com = ComStateFilter(c.com_filter)
        mounting, self.sensor_height_m = self._fixed_geometry()
        feet = {foot.side: foot for foot in self.description.feet}
        self.stance_tilt = StanceTilt(
            c.level, model, SIDES,
            tuple((0.5 * feet[s].length_m, 0.5 * feet[s].width_m) for s in SIDES),  # type: ignore[arg-type]
        )
        self.below_sensors = BelowSensorMomentum(model, self.description)
        self.external_force = ExternalForceObserver(
            c.external_force, model.total_mass_kg, self.below_sensors.total_kg, c.gravity_m_s2
        )
        self.external_force_in_world_n = self.external_force.force_in_world_n
        self.push = PushDetector(
            c.push, dcm_per_impulse_m_per_n_s=1.0 / (model.total_mass_kg * self.omega_per_s)
        )
        self._imu_in_pelvis_conjugate_wxyz, self._rotation_imu_to_pelvis = mounting
        self.pelvis_quaternion_wxyz = np.array([1.0, 0.0, 0.0, 0.0])
        self.pelvis_angular_velocity_rad_s = np.zeros(3)  # pelvis axes
        self.imu_acceleration_in_world_m_s2 = np.zeros(3)
        self.base_velocity_in_world_m_s = np.zeros(3)
        self.v = np.zeros(model.nv)
        self.foot_vertical_force_n = [0.0, 0.0]  # LEFT, RIGHT: world z [N], this cycle
        self._cop_in_sensor_feet = np.zeros((2, 3))  # rows LEFT, RIGHT: sensor frame [m]
        self._cop_in_world = np.zeros(3)
        self._force_in_world_n = np.zeros(3)
        self.sensor_force_in_world_n = np.zeros(3)  # both F/T forces added, world axes [N]
        # Fixed: the mounting rotation as rows of floats (the scalar maths in _kinematics).
        rows = self._rotation_imu_to_pelvis.tolist()
        self._imu_to_pelvis_rows = tuple(tuple(row) for row in rows)
        self._pelvis_rotation = model.placement_views(model.pelvis_frame_id)[1]
        self._v_linear = self.v[0:3]
        # Outputs as memoryviews: element writes of Python floats and byte copies are cheaper
        # than numpy's (the same values).
        self._specific_force_out = memoryview(self.specific_force_m_s2)
        self._pelvis_rate_out = memoryview(self.pelvis_angular_velocity_rad_s)
        self._base_velocity_out = memoryview(self.base_velocity_in_world_m_s)
        self._cop_out = memoryview(self._cop_in_world)

    def _fixed_geometry(self) -> tuple[tuple[np.ndarray, np.ndarray], tuple[float, float]]:
        """The IMU's mounting in the pelvis (conjugate quaternion w x y z, rotation IMU ->
        pelvis) and each F/T sensor's height above its sole [m], from the neutral pose."""
        m = self.model
        m.update_kinematics(m.neutral_configuration())
        placements = m.data.oMf
        imu_in_pelvis = placements[m.pelvis_frame_id].inverse() * placements[m.imu_frame_id]
        quaternion = pin.Quaternion(imu_in_pelvis.rotation)
        conjugate = np.array([quaternion.w, -quaternion.x, -quaternion.y, -quaternion.z])
        heights = tuple(
            sensor_height_above_sole_m(
                placements[m.ft_frame_id[side]].translation,
                placements[m.ft_frame_id[side]].rotation,
                placements[m.sole_frame_id[side]].translation,
            )
            for side in SIDES
        )
        return (conjugate, np.array(imu_in_pelvis.rotation)), (heights[0], heights[1])

    def reset(self) -> None:
        """Start over at the next update (attitude, feet placement, filters, push state)."""
        self.attitude.reset()
        self.level.reset()
        self.contacts.reset()
        self.odometry.reset()
        self.com.reset()
        self.external_force.reset()
        self.push.reset()

    def update(self, state: RobotState, dt_s: float) -> None:
        """Estimate this cycle's state from ``state.joints`` and ``state.sensors`` [dt_s s]."""
        imu = state.sensors.imu
        attitude = self.attitude
        started = self.com.started
        # Python floats: numpy's element-wise subtraction, without its call.
        (ax, ay, az), (bx, by, bz) = imu.accel_m_s2.tolist(), self.level.bias_m_s2.tolist()
        force = self._specific_force_out
        force[0], force[1], force[2] = ax - bx, ay - by, az - bz
        attitude.update(
            imu.gyro_rad_s,
            self.specific_force_m_s2,
            imu.quaternion_wxyz,
            dt_s,
            self.com.acceleration_m_s2 if started else None,
        )
        left, right = state.sensors.ft_left, state.sensors.ft_right
        left_z, right_z = float(left.force_n[2]), float(right.force_n[2])
        self.contacts.update(left_z, right_z)
        self._kinematics(state)
        if not self.level.done and self._level(
            imu.accel_m_s2, attitude.angular_velocity_rad_s, left, right, dt_s
        ):
            # The tilt was just aligned: the kinematic CoM moves with it (mm). That is a
            # correction, not a motion: the CoM filter's position takes the same step.
            np.copyto(self._com_before_m, self.odometry.com_in_world_m)
            self._kinematics(state)
            np.subtract(self.odometry.com_in_world_m, self._com_before_m, out=self._com_before_m)
            self.com.shift(self._com_before_m)
        odometry, e = self.odometry, state.estimate
        self._measured_cop(e, left, right)
        if self.level.done:  # after the calibration: the accelerometer's own tilt is right
            self.stance_tilt.update(attitude.quaternion_wxyz, (left_z, right_z),
                                    self._cop_in_sensor_feet, dt_s)
        acceleration_in_world_m_s2(
            attitude.quaternion_wxyz,
            self.specific_force_m_s2,
            self.config.gravity_m_s2,
            self.imu_acceleration_in_world_m_s2,
        )
        com = self.com
        com.update(
            odometry.com_in_world_m,
            odometry.com_minus_imu_rate_m_s,
            self.imu_acceleration_in_world_m_s2,
            e.cop_measured_in_world_m if self.contacts.loaded else None,
            self.omega_per_s,
            dt_s,
        )
        self._write_com_and_velocity(state)
        self._sensor_forces_in_world(left, right)
        self.external_force.update(
            self.imu_acceleration_in_world_m_s2,
            odometry.com_minus_imu_rate_m_s,
            self.below_sensors.update(odometry.com_velocity_relative_m_s),
            self.sensor_force_in_world_n,
            dt_s,
        )
        error = dcm_error_m(e.dcm_in_world_m, state.plan.dcm_desired_in_world_m)
        rate = unexplained_dcm_rate_m_s(
            e.com_position_in_world_m, com.acceleration_m_s2, e.cop_measured_in_world_m,
            self.omega_per_s,
        )  # fmt: skip
        contacts = self.contacts
        self.push.update(
            error, rate, state.time_ns, dt_s, e, self.external_force.horizontal_n,
            contacts.touched_down[LEFT] or contacts.touched_down[RIGHT]
            or contacts.lifted_off[LEFT] or contacts.lifted_off[RIGHT],
        )  # fmt: skip

    def _kinematics(self, state: RobotState) -> None:
        """The pelvis attitude and rate from the IMU's, then the leg odometry."""
        quaternion_multiply_wxyz(
            self.attitude.quaternion_wxyz,
            self._imu_in_pelvis_conjugate_wxyz,
            self.pelvis_quaternion_wxyz,
        )
        # Python floats: numpy's matmul of the column-major rotation (a plain sum from 0.0 in
        # index order, no BLAS), bit for bit, without its call.
        gx, gy, gz = self.attitude.angular_velocity_rad_s.tolist()
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = self._imu_to_pelvis_rows
        rate = self._pelvis_rate_out
        rate[0] = 0.0 + r00 * gx + r01 * gy + r02 * gz
        rate[1] = 0.0 + r10 * gx + r11 * gy + r12 * gz
        rate[2] = 0.0 + r20 * gx + r21 * gy + r22 * gz
        self.odometry.update(
            state.joints.position_rad,
            state.joints.velocity_rad_s,
            self.pelvis_quaternion_wxyz,
            self.pelvis_angular_velocity_rad_s,
            self.contacts,
        )

    def _level(self, accel_m_s2: np.ndarray, gyro_rad_s: np.ndarray, left: ForceTorqueState,
               right: ForceTorqueState, dt_s: float) -> bool:
        """The level calibration's cycle (after the odometry's kinematics): the soles' mean
        z axis in IMU axes is the kinematic up; when the calibration completes, the
        attitude's tilt is aligned with it and True is returned."""
        level = self.level
        if level.done:
            return False
        up = soles_up_in_imu(self.model, self._sole_ids, (True, True), self._soles_up,
                             self._up_in_imu)
        if not level.update(accel_m_s2, gyro_rad_s, up, float(left.force_n[2]),
                            float(right.force_n[2]), dt_s):
            return False
        align_up_wxyz(self.attitude.quaternion_wxyz, level.up_in_imu)
        if self.config.level.align_heading:
            forward = soles_axis_in_imu(self.model, self._sole_ids, (True, True), 0,
                                        self._soles_up, self._soles_forward_in_imu)
            self.heading_aligned_rad = align_yaw_wxyz(self.attitude.quaternion_wxyz, forward)
            # The feet stood still since start-up: placed again, around the same midpoint,
            # with the start stance's heading.
            self.odometry.reset()
        return True

    def _sensor_forces_in_world(self, left: ForceTorqueState, right: ForceTorqueState) -> None:
        """Both F/T forces in world axes (each turned with its foot's estimated orientation),
        added into ``sensor_force_in_world_n``."""
        rotations = self.odometry.rotation_ft_to_world
        total, one = self.sensor_force_in_world_n, self._force_in_world_n
        rotations[LEFT].dot(left.force_n, out=total)  # np.matmul's BLAS call, cheaper
        rotations[RIGHT].dot(right.force_n, out=one)
        total += one

    def _measured_cop(
        self, e: EstimateState, left: ForceTorqueState, right: ForceTorqueState
    ) -> None:
        odometry = self.odometry
        forces = self.foot_vertical_force_n
        for i, sensor, out in ((LEFT, left, e.cop_left_in_world_m),
                               (RIGHT, right, e.cop_right_in_world_m)):  # fmt: skip
            rotation = odometry.rotation_ft_to_world[i]
            fx, fy, fz = sensor.force_n.tolist()
            _, _, (r20, r21, r22) = rotation.tolist()
            # vertical_force_in_world_n in Python floats (its numpy scalar maths, bit for bit)
            forces[i] = r20 * fx + r21 * fy + r22 * fz
            if self.contacts.support_weight[i] > 0.0:  # carrying: its CoP is defined
                cop = self._cop_in_sensor_feet[i]  # kept for the stance tilt
                cop_in_sensor_frame(sensor.force_n, sensor.torque_nm, self.sensor_height_m[i],
                                    cop)  # fmt: skip
                # point_in_world: the rotation by ndarray.dot (the BLAS call np.matmul makes
                # for this row-major matrix, without matmul's overhead: the same numbers),
                # the translation added in Python floats.
                rotation.dot(cop, out=self._cop_in_world)
                (px, py, pz), (tx, ty, tz) = (self._cop_in_world.tolist(),
                                              odometry.ft_in_world_m[i].tolist())  # fmt: skip
                world = self._cop_out
                world[0], world[1], world[2] = px + tx, py + ty, pz + tz
                out[0], out[1] = world[0], world[1]
            else:
                sole = odometry.sole_in_world_m[i].tolist()
                out[0], out[1] = sole[0], sole[1]
        # Weighted by the vertical forces of the feet that carry weight; with none (in the
        # air, or a landing's bounce) the last measured CoP is held.
        weights = self.contacts.support_weight
        if self.contacts.loaded:
            combine_cops_xy(
                e.cop_left_in_world_m,
                max(forces[LEFT], 0.0) if weights[LEFT] > 0.0 else 0.0,
                e.cop_right_in_world_m,
                max(forces[RIGHT], 0.0) if weights[RIGHT] > 0.0 else 0.0,
                e.cop_measured_in_world_m,
            )

    def _write_com_and_velocity(self, state: RobotState) -> None:
        """CoM, its velocity and the DCM into the estimate; the base velocity and ``v``."""
        e = state.estimate
        com = self.com
        memoryview(e.com_position_in_world_m)[:] = memoryview(com.position_m)
        memoryview(e.com_velocity_in_world_m_s)[:] = memoryview(com.velocity_m_s)
        inverse_omega = 1.0 / self.omega_per_s
        (px, py, _), (vx, vy, vz) = com.position_m.tolist(), com.velocity_m_s.tolist()
        e.dcm_in_world_m[0] = px + vx * inverse_omega
        e.dcm_in_world_m[1] = py + vy * inverse_omega
        # The CoM's velocity is the pelvis origin's plus the one with the origin held.
        rx, ry, rz = self.odometry.com_velocity_relative_m_s.tolist()
        base = self._base_velocity_out
        base[0], base[1], base[2] = vx - rx, vy - ry, vz - rz
        v = self.v
        # ndarray.dot: the BLAS call np.matmul makes for a vector times this column-major
        # rotation (the same numbers), a third of its cost.
        self.base_velocity_in_world_m_s.dot(self._pelvis_rotation, out=self._v_linear)
        v[3:6] = self.pelvis_angular_velocity_rad_s
        self.model.index.joints_into_v(state.joints.velocity_rad_s, v)
