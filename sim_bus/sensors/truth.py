"""What the emulated sensors measure: ground-truth sources the physics plant implements.

The sensor nodes ask these every time they sample (at their rate, a decimation of the 1 kHz
physics tick). The PyBullet plant implements them on its pelvis IMU link and its two ankle
sensor joints; :class:`StillImu` and :class:`ConstantWrench` stand in for it before there is a
plant (a robot standing upright and still). Each method returns a fresh sequence or array; the
node copies it at once, so the plant may reuse its own buffer between calls.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

STANDARD_GRAVITY_M_S2 = 9.80665
"""Standard gravity [m/s^2]."""

Vector = Sequence[float] | np.ndarray


class ImuTruth(Protocol):
    """The true motion of the IMU, all in the IMU's own frame except the orientation."""

    def angular_velocity_in_imu_rad_s(self) -> Vector:
        """Angular velocity of the IMU w.r.t. the world, in the IMU frame [rad/s], shape (3,)."""
        ...

    def specific_force_in_imu_m_s2(self) -> Vector:
        """Specific force ``R^T (a - g)`` in the IMU frame [m/s^2], shape (3,).

        What an accelerometer reads: ``(0, 0, +9.81)`` for an IMU at rest with z up.
        """
        ...

    def orientation_imu_in_world_wxyz(self) -> Vector:
        """Unit quaternion ``(w, x, y, z)`` rotating IMU-frame vectors into the world frame."""
        ...


class WrenchSource(Protocol):
    """The true wrench through one ankle force/torque sensor."""

    def force_in_sensor_n(self) -> Vector:
        """Force the foot side exerts on the leg side, in the sensor frame [N], shape (3,).

        Standing still on one foot with the sensor's z axis up: about ``(0, 0, +m g)``.
        """
        ...

    def torque_in_sensor_nm(self) -> Vector:
        """Torque the foot side exerts on the leg side, about the sensor origin [N m], (3,)."""
        ...


@dataclass(frozen=True)
class StillImu:
    """An IMU at rest, level, z up: no rotation, specific force ``+g`` along z."""

    gravity_m_s2: float = STANDARD_GRAVITY_M_S2

    def angular_velocity_in_imu_rad_s(self) -> Vector:
        return (0.0, 0.0, 0.0)

    def specific_force_in_imu_m_s2(self) -> Vector:
        return (0.0, 0.0, self.gravity_m_s2)

    def orientation_imu_in_world_wxyz(self) -> Vector:
        return (1.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class ConstantWrench:
    """A constant wrench; by default half the weight of the 45 kg robot, straight up."""

    force_n: tuple[float, float, float] = (0.0, 0.0, 0.5 * 45.0 * STANDARD_GRAVITY_M_S2)
    torque_nm: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def force_in_sensor_n(self) -> Vector:
        return self.force_n

    def torque_in_sensor_nm(self) -> Vector:
        return self.torque_nm
