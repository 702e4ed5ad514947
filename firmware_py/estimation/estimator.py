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
    sensor_height_above_sole_m,
    weighted_mean_xy,
)
from firmware_py.estimation.external_force import BelowSensorMomentum, ExternalForceObserver
from firmware_py.estimation.level import LevelCalibration
from firmware_py.estimation.odometry import LegOdometry
from firmware_py.estimation.push import (
    PushDetector,
    dcm_error_xy_m,
    unexplained_dcm_rate_xy_m_s,
)
from firmware_py.estimation.quaternion import (
    align_up_wxyz,
    align_yaw_wxyz,
    quaternion_product,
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
        self._cop_rotated = np.zeros(3)  # a foot's CoP in sensor frame, turned to world
        self._force_in_world_n = np.zeros(3)
        self.sensor_force_in_world_n = np.zeros(3)  # both F/T forces added, world axes [N]
        # Fixed: the mounting rotation as rows of floats (the scalar maths in _kinematics).
        rows = self._rotation_imu_to_pelvis.tolist()
        self._imu_in_pelvis_conjugate = tuple(self._imu_in_pelvis_conjugate_wxyz.tolist())
        self._pelvis_quaternion_out = memoryview(self.pelvis_quaternion_wxyz)
        self._imu_to_pelvis_rows = tuple(tuple(row) for row in rows)
        self._pelvis_rotation = model.placement_views(model.pelvis_frame_id)[1]
        self._v_linear = self.v[0:3]
        self._v_angular_out = memoryview(self.v)[3:6]
        self._v_index = model.index.v_index
        # Outputs as memoryviews: element writes of Python floats and byte copies are cheaper
        # than numpy's (the same values).
        self._specific_force_out = memoryview(self.specific_force_m_s2)
        self._pelvis_rate_out = memoryview(self.pelvis_angular_velocity_rad_s)
        self._base_velocity_out = memoryview(self.base_velocity_in_world_m_s)
        # Rows of the odometry's outputs and of the sensor-frame CoPs as views made once.
        od = self.odometry
        self._ft_rotations = (od.rotation_ft_to_world[LEFT], od.rotation_ft_to_world[RIGHT])
        self._ft_bottom_rows = (od.rotation_ft_to_world[LEFT, 2],
                                od.rotation_ft_to_world[RIGHT, 2])  # fmt: skip
        self._ft_positions = (od.ft_in_world_m[LEFT], od.ft_in_world_m[RIGHT])
        self._sole_positions = (od.sole_in_world_m[LEFT], od.sole_in_world_m[RIGHT])
        self._cop_in_sensor_rows = (self._cop_in_sensor_feet[LEFT],
                                    self._cop_in_sensor_feet[RIGHT])  # fmt: skip
        self._cop_in_sensor_out = tuple(memoryview(row) for row in self._cop_in_sensor_rows)
        self._sensor_force_out = memoryview(self.sensor_force_in_world_n)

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
        # The F/T forces as Python floats once (float(f[i])'s values), for every use below.
        forces = left.force_n.tolist(), right.force_n.tolist()
        left_z, right_z = forces[LEFT][2], forces[RIGHT][2]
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
        self._measured_cop(e, forces, left.torque_nm, right.torque_nm)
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
        # The push criteria of Python floats (dcm_error_m's and unexplained_dcm_rate_m_s's
        # numbers; the estimate's x y arrays have 2 entries)
        (cx, cy, _), (ax, ay, _) = com.position_m.tolist(), com.acceleration_m_s2.tolist()
        (dx, dy), (gx, gy) = e.dcm_in_world_m.tolist(), state.plan.dcm_desired_in_world_m.tolist()
        px, py = e.cop_measured_in_world_m.tolist()
        error = dcm_error_xy_m(dx, dy, gx, gy)
        rate = unexplained_dcm_rate_xy_m_s(cx, cy, ax, ay, px, py, self.omega_per_s)
        contacts = self.contacts
        self.push.update(
            error, rate, state.time_ns, dt_s, e, self.external_force.horizontal_n,
            contacts.touched_down[LEFT] or contacts.touched_down[RIGHT]
            or contacts.lifted_off[LEFT] or contacts.lifted_off[RIGHT],
        )  # fmt: skip

    def _kinematics(self, state: RobotState) -> None:
        """The pelvis attitude and rate from the IMU's, then the leg odometry."""
        # quaternion_multiply_wxyz's Python floats, the fixed mounting's converted once
        q = self._pelvis_quaternion_out
        q[0], q[1], q[2], q[3] = quaternion_product(
            self.attitude.quaternion_wxyz.tolist(), self._imu_in_pelvis_conjugate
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
        total, one = self.sensor_force_in_world_n, self._force_in_world_n
        # np.matmul's BLAS calls, cheaper; the in-place add in Python floats (numpy's
        # element-wise adds, without the ufunc call)
        self._ft_rotations[LEFT].dot(left.force_n, out=total)
        self._ft_rotations[RIGHT].dot(right.force_n, out=one)
        (lx, ly, lz), (rx, ry, rz) = total.tolist(), one.tolist()
        out = self._sensor_force_out
        out[0], out[1], out[2] = lx + rx, ly + ry, lz + rz

    def _measured_cop(
        self, e: EstimateState, forces: tuple[list[float], list[float]],
        left_torque_nm: np.ndarray, right_torque_nm: np.ndarray,
    ) -> None:
        """Each foot's vertical force in world and CoP (in its sensor frame, kept for the
        stance tilt, and in world), and the combined CoP; ``forces`` the F/T forces (LEFT,
        RIGHT) as Python floats [N], the torques [N m] in sensor axes."""
        weights = self.contacts.support_weight
        vertical = self.foot_vertical_force_n
        cops = [0.0, 0.0, 0.0, 0.0]  # x, y of LEFT, then of RIGHT [m], world
        # the per-foot views as locals: each read once per foot
        rotated, bottom_rows = self._cop_rotated, self._ft_bottom_rows
        heights = self.sensor_height_m
        for i, torque in ((LEFT, left_torque_nm), (RIGHT, right_torque_nm)):
            fx, fy, fz = forces[i]
            # vertical_force_in_world_n in Python floats (its numpy scalar maths, bit for bit)
            r20, r21, r22 = bottom_rows[i].tolist()
            vertical[i] = r20 * fx + r21 * fy + r22 * fz
            if weights[i] > 0.0:  # carrying: its CoP is defined
                tx, ty, _ = torque.tolist()
                d = heights[i]
                x, y = -(ty + fx * d) / fz, (tx - fy * d) / fz  # cop_xy_in_sensor_frame's
                cop = self._cop_in_sensor_out[i]  # cop_in_sensor_frame's row, in floats
                cop[0], cop[1], cop[2] = x, y, -d
                # point_in_world: the rotation by ndarray.dot (the BLAS call np.matmul makes
                # for this row-major matrix, without matmul's overhead: the same numbers),
                # the translation added in Python floats.
                self._ft_rotations[i].dot(self._cop_in_sensor_rows[i], out=rotated)
                (px, py, _), (tx, ty, _) = rotated.tolist(), self._ft_positions[i].tolist()
                cops[2 * i], cops[2 * i + 1] = px + tx, py + ty
            else:
                cops[2 * i], cops[2 * i + 1], _ = self._sole_positions[i].tolist()
        lx, ly, rx, ry = cops
        left_out, right_out = e.cop_left_in_world_m, e.cop_right_in_world_m
        left_out[0], left_out[1], right_out[0], right_out[1] = lx, ly, rx, ry
        # Weighted by the vertical forces of the feet that carry weight; with none (in the
        # air, or a landing's bounce) the last measured CoP is held. combine_cops_xy of the
        # floats just written.
        if weights[LEFT] > 0.0 or weights[RIGHT] > 0.0:  # contacts.loaded, without its call
            # max(vertical, 0.0) as the builtin's comparison (the first kept unless the
            # second is greater), without its call
            wl, wr = vertical
            wl = (0.0 if wl < 0.0 else wl) if weights[LEFT] > 0.0 else 0.0
            wr = (0.0 if wr < 0.0 else wr) if weights[RIGHT] > 0.0 else 0.0
            out = e.cop_measured_in_world_m
            out[0], out[1] = weighted_mean_xy(lx, ly, wl, rx, ry, wr)

    def _write_com_and_velocity(self, state: RobotState) -> None:
        """CoM, its velocity and the DCM into the estimate; the base velocity and ``v``."""
        e = state.estimate
        com = self.com
        inverse_omega = 1.0 / self.omega_per_s
        (px, py, pz), (vx, vy, vz) = com.position_m.tolist(), com.velocity_m_s.tolist()
        # np.copyto's values, written from the floats (no memoryviews of the estimate's
        # arrays to make every cycle)
        position, velocity = e.com_position_in_world_m, e.com_velocity_in_world_m_s
        position[0], position[1], position[2] = px, py, pz
        velocity[0], velocity[1], velocity[2] = vx, vy, vz
        e.dcm_in_world_m[0] = px + vx * inverse_omega
        e.dcm_in_world_m[1] = py + vy * inverse_omega
        # The CoM's velocity is the pelvis origin's plus the one with the origin held.
        rx, ry, rz = self.odometry.com_velocity_relative_m_s.tolist()
        base = self._base_velocity_out
        base[0], base[1], base[2] = vx - rx, vy - ry, vz - rz
        # ndarray.dot: the BLAS call np.matmul makes for a vector times this column-major
        # rotation (the same numbers), a third of its cost.
        self.base_velocity_in_world_m_s.dot(self._pelvis_rotation, out=self._v_linear)
        self._v_angular_out[:] = self._pelvis_rate_out  # v[3:6] = the rate, as bytes
        self.v[self._v_index] = state.joints.velocity_rad_s  # joints_into_v, inlined
