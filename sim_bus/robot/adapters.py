"""Adapters between the plant and the emulated hardware: motor joints and sensor truth.

:class:`MotorJoint` is the joint as the motor sees it (its encoder and its output shaft). The
robot description's mounting, ``q = direction * (ticks - zero_offset) * 2 pi / resolution``,
read the other way round gives the motor angle the device reports::

    motor_angle = direction * q + zero_offset_ticks * 2 pi / resolution      [rad]
    motor_velocity = direction * qdot                                         [rad/s]
    torque_on_joint = direction * motor_torque                               [N m]

With quantization on, the motor angle is rounded to whole encoder ticks, so the device's own
position loop and its Present Position both see what a real encoder gives.

:class:`PlantImu` and :class:`PlantWrench` turn the plant's ground truth into the
:class:`sim_bus.sensors.ImuTruth` / :class:`sim_bus.sensors.WrenchSource` the CAN nodes
sample. The plant is read once per physics step (a node asks for 3 or 2 vectors per sample)
and the quaternion is reordered from the plant's (x, y, z, w) to the nodes' (w, x, y, z).
"""

from __future__ import annotations

from protocol import tables
from sim_bus.joint import Joint
from sim_bus.plant import Plant
from sim_bus.plant.joints import PlantJoint

Vector = tuple[float, ...]


class MotorJoint:
    """One plant joint seen from its motor (implements :class:`sim_bus.joint.Joint`).

    ``resolution`` [ticks/rev] of the motor model; ``torque_nm`` is the motor-side torque last
    applied [N m] (the plant joint receives ``direction`` times it).
    """

    def __init__(
        self,
        joint: Joint,
        *,
        direction: int,
        zero_offset_ticks: int,
        resolution: int,
        quantize: bool = True,
    ) -> None:
        self.joint = joint
        self.direction = float(direction)
        self.tick_rad = tables.rad_per_tick(resolution)
        self.zero_offset_rad = zero_offset_ticks * self.tick_rad
        self.quantize = quantize
        self.torque_nm = 0.0
        # A plant joint is read and commanded through its arrays directly (the motors' hot
        # path); the same entries PlantJoint's methods read and write.
        self._plant = isinstance(joint, PlantJoint)
        if isinstance(joint, PlantJoint):
            arrays, self._index = joint.arrays, joint.index
            self._commands = arrays.torque_command_nm
            self._positions, self._velocities = arrays.position_rad, arrays.velocity_rad_s

    def apply_torque(self, torque_nm: float) -> None:
        """Motor output torque [N m]; the joint gets ``direction * torque_nm``."""
        self.torque_nm = torque_nm
        if self._plant:
            self._commands[self._index] = self.direction * torque_nm
        else:
            self.joint.apply_torque(self.direction * torque_nm)

    def position(self) -> float:
        """Motor output angle [rad], encoder-quantised if configured."""
        q = self._positions.item(self._index) if self._plant else self.joint.position()
        angle = self.direction * q + self.zero_offset_rad
        if self.quantize:
            return round(angle / self.tick_rad) * self.tick_rad
        return angle

    def velocity(self) -> float:
        """Motor output angular velocity [rad/s]."""
        w = self._velocities.item(self._index) if self._plant else self.joint.velocity()
        return self.direction * w

    def joint_angle_rad(self, ticks: int) -> float:
        """The joint angle a bus master computes from Present Position ``ticks`` [rad]."""
        return self.direction * (ticks * self.tick_rad - self.zero_offset_rad)


class PlantImu:
    """The plant's ideal IMU as :class:`sim_bus.sensors.ImuTruth` (read once per step, as
    tuples of floats)."""

    def __init__(self, plant: Plant) -> None:
        self._plant = plant
        self._step = -1
        self._gyro: Vector = (0.0, 0.0, 0.0)
        self._accel: Vector = (0.0, 0.0, 0.0)
        self._wxyz: Vector = (1.0, 0.0, 0.0, 0.0)

    def _read(self) -> None:
        step = self._plant.step_count
        if step != self._step:
            self._gyro, self._accel, (x, y, z, w) = self._plant.imu_floats()
            self._step = step
            self._wxyz = (w, x, y, z)

    def angular_velocity_in_imu_rad_s(self) -> Vector:
        """Angular velocity in IMU axes [rad/s]."""
        self._read()
        return self._gyro

    def specific_force_in_imu_m_s2(self) -> Vector:
        """Specific force in IMU axes [m/s^2] (+g up at rest)."""
        self._read()
        return self._accel

    def orientation_imu_in_world_wxyz(self) -> Vector:
        """Quaternion IMU -> world, (w, x, y, z)."""
        self._read()
        return self._wxyz


class PlantWrench:
    """One ankle F/T sensor of the plant as :class:`sim_bus.sensors.WrenchSource` (read once
    per step, as tuples of floats)."""

    def __init__(self, plant: Plant, side: str) -> None:
        self._plant = plant
        self.side = side
        self._step = -1
        self._force: Vector = (0.0, 0.0, 0.0)
        self._torque: Vector = (0.0, 0.0, 0.0)

    def _read(self) -> None:
        step = self._plant.step_count
        if step != self._step:
            self._force, self._torque = self._plant.ft_wrench_floats(self.side)
            self._step = step

    def force_in_sensor_n(self) -> Vector:
        """Force of the foot on the leg, sensor axes [N]."""
        self._read()
        return self._force

    def torque_in_sensor_nm(self) -> Vector:
        """Torque of the foot on the leg about the sensor origin, sensor axes [N m]."""
        self._read()
        return self._torque
