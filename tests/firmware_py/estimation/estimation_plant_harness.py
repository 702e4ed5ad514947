"""The robot standing on the PyBullet plant, its sensors copied into a RobotState every 5 ms.

The standing controller is the test's own (as in ``tests/sim_bus/plant``): every 5 ms it
computes, with pinocchio on the plant's ground-truth state, PD + floating-base gravity
compensation torques (both soles carrying the weight) and holds them for 5 physics steps. The
estimator sees only what the robot's sensors would give: joint angles and rates, the IMU
(gyro, specific force, orientation converted from x, y, z, w to w, x, y, z) and both ankle F/T
wrenches, optionally with the sensor nodes' seeded noise and bias models.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from firmware_py.runtime.state import RobotState
from protocol.robot import urdf_from_description
from sim_bus.plant import Plant
from sim_bus.sensors.noise import FtNoise, ImuNoise, OrientationNoise, VectorNoise

CONTROL_DECIMATION = 5  # physics steps (1 kHz) per control cycle (200 Hz)
DT_S = 0.005
LEG_GAINS = (1000.0, 50.0)  # kp [N m/rad], kd [N m s/rad]
ARM_GAINS = (60.0, 1.5)
LOCAL_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class StandingController:
    """PD + floating-base gravity compensation from the plant's ground truth."""

    def __init__(self, plant: Plant) -> None:
        self.plant = plant
        description = plant.description
        self.model = pin.buildModelFromXML(
            urdf_from_description(description), pin.JointModelFreeFlyer()
        )
        self.data = self.model.createData()
        joints = [self.model.joints[self.model.getJointId(n)] for n in description.joint_names]
        self.q_index = [j.idx_q for j in joints]
        self.v_index = [j.idx_v for j in joints]
        self.soles = [self.model.getFrameId(f.sole_frame) for f in description.feet]
        self.reference = np.array(description.standing_positions())
        legs = np.array(
            [not any(k in n for k in ("arm", "shoulder", "elbow")) for n in description.joint_names]
        )
        self.kp = np.where(legs, LEG_GAINS[0], ARM_GAINS[0])
        self.kd = np.where(legs, LEG_GAINS[1], ARM_GAINS[1])

    def apply(self) -> None:
        """Compute and hold this cycle's joint torques."""
        position, quaternion = self.plant.base_pose()
        angles = np.array([j.position() for j in self.plant.joints])
        rates = np.array([j.velocity() for j in self.plant.joints])
        q = pin.neutral(self.model)
        q[0:3], q[3:7] = position, quaternion
        q[self.q_index] = angles
        gravity = pin.computeGeneralizedGravity(self.model, self.data, q)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        contact = np.vstack(
            [
                pin.getFrameJacobian(self.model, self.data, f, LOCAL_WORLD_ALIGNED)
                for f in self.soles
            ]
        )
        wrenches = np.linalg.lstsq(contact[:, 0:6].T, gravity[0:6], rcond=None)[0]
        torques = (gravity - contact.T @ wrenches)[self.v_index]
        torques += self.kp * (self.reference - angles) - self.kd * rates
        for joint, torque in zip(self.plant.joints, torques, strict=True):
            joint.apply_torque(float(torque))


@dataclass
class SensorNoise:
    """The sensor nodes' error models applied to the plant's ideal readings (seeded)."""

    seed: int = 7
    imu: ImuNoise = field(default_factory=ImuNoise)
    ft: FtNoise = field(default_factory=FtNoise)

    def __post_init__(self) -> None:
        rng = np.random.default_rng(self.seed)
        self.gyro = VectorNoise(
            self.imu.angular_velocity_std_rad_s, self.imu.angular_velocity_bias_std_rad_s, rng
        )
        self.accel = VectorNoise(
            self.imu.specific_force_std_m_s2, self.imu.specific_force_bias_std_m_s2, rng
        )
        self.orientation = OrientationNoise(
            self.imu.orientation_std_rad, self.imu.orientation_bias_std_rad, rng
        )
        self.force = [VectorNoise(self.ft.force_std_n, self.ft.force_bias_std_n, rng) for _ in "lr"]
        self.torque = [
            VectorNoise(self.ft.torque_std_nm, self.ft.torque_bias_std_nm, rng) for _ in "lr"
        ]


def read_sensors(plant: Plant, state: RobotState, noise: SensorNoise | None = None) -> None:
    """Copy the plant's joint state, IMU and F/T wrenches into ``state`` (cycle, time too)."""
    arrays = plant.joint_arrays
    np.copyto(state.joints.position_rad, arrays.position_rad)
    np.copyto(state.joints.velocity_rad_s, arrays.velocity_rad_s)
    reading = plant.imu()
    imu = state.sensors.imu
    imu.gyro_rad_s[:] = reading.angular_velocity_in_imu_rad_s
    imu.accel_m_s2[:] = reading.specific_force_in_imu_m_s2
    x, y, z, w = reading.quaternion_imu_to_world_xyzw
    imu.quaternion_wxyz[:] = (w, x, y, z)
    for i, (side, ft) in enumerate(
        (("left", state.sensors.ft_left), ("right", state.sensors.ft_right))
    ):
        force, torque = plant.ft_wrench(side)
        ft.force_n[:] = force
        ft.torque_nm[:] = torque
        if noise is not None:
            noise.force[i].apply(ft.force_n)
            noise.torque[i].apply(ft.torque_nm)
    if noise is not None:
        noise.gyro.apply(imu.gyro_rad_s)
        noise.accel.apply(imu.accel_m_s2)
        noise.orientation.apply(imu.quaternion_wxyz)
    state.cycle = plant.step_count // CONTROL_DECIMATION
    state.time_ns = plant.step_count * 1_000_000
    imu.last_update_cycle = state.sensors.ft_left.last_update_cycle = state.cycle
    state.sensors.ft_right.last_update_cycle = state.cycle


def run_cycle(plant: Plant, controller: StandingController) -> None:
    """One 5 ms control cycle: torques from the truth, then 5 physics steps."""
    controller.apply()
    for _ in range(CONTROL_DECIMATION):
        plant.step()


def rotation_angle_deg(quaternion_a_xyzw: np.ndarray, quaternion_b_xyzw: np.ndarray) -> float:
    """Angle [deg] of the rotation between two unit quaternions (x, y, z, w)."""
    dot = abs(float(np.dot(quaternion_a_xyzw, quaternion_b_xyzw)))
    return math.degrees(2.0 * math.acos(min(1.0, dot)))
