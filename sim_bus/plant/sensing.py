"""Ground-truth sensing from PyBullet: contacts, the ankle F/T wrench, the IMU.

Contacts. ``getContactPoints`` with a body filter flips the normal when it swaps A and B but
not the lateral friction forces, so the sign of friction would depend on the order in which
bodies were created. The plant therefore reads the unfiltered list (the solver's own A/B
order, where normal force * normalOnB + friction forces is the force on A) and negates it
when the robot is B. Positions are taken on the environment's surface.

F/T. For a fixed joint with a sensor, ``getJointState(...)[2]`` is the wrench the PARENT
exerts on the CHILD, about the child's CENTRE OF MASS, in the child's inertial-frame axes
(measured; Bullet's link frames are at the CoM). A real ankle sensor between leg (parent) and
foot (child) reports the wrench the foot exerts on the leg at the sensor origin, so the
plant negates it and moves the moment to the child link's frame origin (the sensor frame):
standing, force z is positive, about +m g / 2 per foot.

IMU. Angular velocity and specific force in IMU axes, orientation imu -> world (x, y, z, w).
The specific force is f = R^T (a - g) with a the finite difference of the IMU origin's world
velocity over one physics step and g = (0, 0, -9.81): at rest f = (0, 0, +9.81) in a level
IMU, as an accelerometer reads.

Both are computed on plain floats (the sensor nodes sample them every 2 ms): the F/T wrench
with exactly the operations of :func:`foot_on_leg_wrench`, the IMU's R^T products as sums in
a fixed order (within an ulp of a BLAS matrix product).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sim_bus.plant.frames import cross

Vector3 = tuple[float, float, float]


@dataclass(frozen=True)
class ContactPoint:
    """One contact between a robot link and the environment (world frame, SI)."""

    link: str
    other_body_id: int
    position_in_world_m: Vector3
    normal_in_world: Vector3
    normal_force_n: float
    force_on_robot_in_world_n: Vector3


def contact_points(
    raw_points: tuple, robot_id: int, link_names: dict[int, str]
) -> list[ContactPoint]:
    """Robot-environment contacts from an unfiltered ``getContactPoints()`` tuple."""
    out = []
    for point in raw_points:
        a, b = point[1], point[2]
        if a == b or robot_id not in (a, b):
            continue
        normal_on_b = np.asarray(point[7])
        force_on_a = (
            point[9] * normal_on_b
            + point[10] * np.asarray(point[11])
            + point[12] * np.asarray(point[13])
        )
        if a == robot_id:
            link, other, position, normal, force = point[3], b, point[6], normal_on_b, force_on_a
        else:
            link, other, position, normal, force = point[4], a, point[5], -normal_on_b, -force_on_a
        out.append(
            ContactPoint(
                link=link_names[link],
                other_body_id=other,
                position_in_world_m=tuple(position),
                normal_in_world=(float(normal[0]), float(normal[1]), float(normal[2])),
                normal_force_n=float(point[9]),
                force_on_robot_in_world_n=(float(force[0]), float(force[1]), float(force[2])),
            )
        )
    return out


def center_of_pressure(points: list[ContactPoint], links: tuple[str, ...]) -> np.ndarray | None:
    """Normal-force-weighted mean of the contact points on ``links`` [m], or None."""
    total = 0.0
    weighted = np.zeros(3)
    for point in points:
        if point.link in links and point.normal_force_n > 0.0:
            total += point.normal_force_n
            weighted += point.normal_force_n * np.asarray(point.position_in_world_m)
    return weighted / total if total > 0.0 else None


def foot_on_leg_wrench(
    reading: tuple[float, ...],
    child_com_in_link_m: np.ndarray,
    force_out: np.ndarray,
    torque_out: np.ndarray,
) -> None:
    """PyBullet's fixed-joint reading -> the wrench the foot exerts on the leg [N, N m],
    about the sensor (child link frame) origin, in sensor axes.

    Assumes the child's inertial axes are its link axes (diagonal URDF inertia).
    """
    force_on_child = np.asarray(reading[0:3])
    moment_about_com = np.asarray(reading[3:6])
    # Moment of the parent's force about the link origin: M_o = M_c + (c - o) x F.
    moment_about_origin = moment_about_com + cross(child_com_in_link_m, force_on_child)
    np.negative(force_on_child, out=force_out)
    np.negative(moment_about_origin, out=torque_out)


def foot_on_leg_wrench_floats(
    reading: Sequence[float], child_com_in_link_m: Sequence[float]
) -> tuple[Vector3, Vector3]:
    """:func:`foot_on_leg_wrench` on floats: ``(force, torque)`` as tuples, the same values."""
    fx, fy, fz, mx, my, mz = reading[0:6]
    cx, cy, cz = child_com_in_link_m
    moment = (mx + (cy * fz - cz * fy), my + (cz * fx - cx * fz), mz + (cx * fy - cy * fx))
    return (-fx, -fy, -fz), (-moment[0], -moment[1], -moment[2])


@dataclass(frozen=True)
class ImuReading:
    """Ideal IMU output (no noise, no bias)."""

    angular_velocity_in_imu_rad_s: np.ndarray
    specific_force_in_imu_m_s2: np.ndarray
    quaternion_imu_to_world_xyzw: np.ndarray


class ImuDifferentiator:
    """Keeps the IMU origin's previous world velocity to differentiate it every step.

    Plain floats (three per vector): the same IEEE operations as the element-wise array
    arithmetic, without building small arrays every physics step.
    """

    def __init__(self, gravity_m_s2: float, time_step_s: float) -> None:
        self.gravity_in_world = (0.0, 0.0, -gravity_m_s2)
        self.time_step_s = time_step_s
        self.previous_velocity: Vector3 = (0.0, 0.0, 0.0)
        self.acceleration_in_world: Vector3 = (0.0, 0.0, 0.0)

    def reset(self, velocity_in_world_m_s: Sequence[float]) -> None:
        """Start from rest-relative state: no acceleration, this velocity as the last one."""
        vx, vy, vz = velocity_in_world_m_s
        self.previous_velocity = (float(vx), float(vy), float(vz))
        self.acceleration_in_world = (0.0, 0.0, 0.0)

    def update(self, velocity_in_world_m_s: Sequence[float]) -> None:
        """One physics step later: a = (v - v_prev) / dt."""
        vx, vy, vz = velocity_in_world_m_s
        px, py, pz = self.previous_velocity
        dt = self.time_step_s
        self.acceleration_in_world = ((vx - px) / dt, (vy - py) / dt, (vz - pz) / dt)
        self.previous_velocity = (float(vx), float(vy), float(vz))

    def reading_floats(
        self, quaternion_xyzw: Sequence[float], angular_velocity_in_world: Sequence[float]
    ) -> tuple[Vector3, Vector3]:
        """``(angular velocity, specific force)`` in IMU axes for the current state."""
        x, y, z, w = quaternion_xyzw
        # Columns of R (imu -> world), as frames.rotation_from_quaternion writes its rows.
        c0 = (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + z * w), 2.0 * (x * z - y * w))
        c1 = (2.0 * (x * y - z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + x * w))
        c2 = (2.0 * (x * z + y * w), 2.0 * (y * z - x * w), 1.0 - 2.0 * (x * x + y * y))
        (ax, ay, az), (gx, gy, gz) = self.acceleration_in_world, self.gravity_in_world
        dx, dy, dz = ax - gx, ay - gy, az - gz
        wx, wy, wz = angular_velocity_in_world
        omega = (
            c0[0] * wx + c0[1] * wy + c0[2] * wz,
            c1[0] * wx + c1[1] * wy + c1[2] * wz,
            c2[0] * wx + c2[1] * wy + c2[2] * wz,
        )
        force = (
            c0[0] * dx + c0[1] * dy + c0[2] * dz,
            c1[0] * dx + c1[1] * dy + c1[2] * dz,
            c2[0] * dx + c2[1] * dy + c2[2] * dz,
        )
        return omega, force

    def reading(
        self, quaternion_xyzw: Sequence[float], angular_velocity_in_world: Sequence[float]
    ) -> ImuReading:
        """The IMU reading for the current state (:meth:`reading_floats` as arrays)."""
        omega, force = self.reading_floats(quaternion_xyzw, angular_velocity_in_world)
        return ImuReading(
            angular_velocity_in_imu_rad_s=np.array(omega),
            specific_force_in_imu_m_s2=np.array(force),
            quaternion_imu_to_world_xyzw=np.array(quaternion_xyzw, dtype=float),
        )
