"""Rigid-body geometry for the robot description: rotations, shape volumes and inertias.

Pure functions on plain tuples and numpy arrays; units SI (m, kg, kg m^2).
"""

from __future__ import annotations

import math

import numpy as np

from protocol.robot.schema import Box, Cylinder, Inertia, Shape, Vector3


def rotation_from_rpy(rpy_rad: Vector3) -> np.ndarray:
    """URDF roll-pitch-yaw (fixed axes x, y, z) -> 3x3 rotation R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll, pitch, yaw = rpy_rad
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def transform_from_origin(xyz_m: Vector3, rpy_rad: Vector3) -> np.ndarray:
    """The 4x4 homogeneous transform of a URDF ``<origin xyz rpy>``."""
    transform = np.eye(4)
    transform[:3, :3] = rotation_from_rpy(rpy_rad)
    transform[:3, 3] = xyz_m
    return transform


def shape_volume_m3(shape: Shape) -> float:
    """Volume of a box or cylinder [m^3]."""
    if isinstance(shape, Box):
        return shape.size_m[0] * shape.size_m[1] * shape.size_m[2]
    return math.pi * shape.radius_m**2 * shape.length_m


def shape_inertia_about_centre(shape: Shape, mass_kg: float) -> np.ndarray:
    """Inertia [kg m^2] of a solid shape of uniform density about its centre, in its own axes."""
    if isinstance(shape, Box):
        x, y, z = shape.size_m
        return np.diag([y * y + z * z, x * x + z * z, x * x + y * y]) * (mass_kg / 12.0)
    assert isinstance(shape, Cylinder)
    r, h = shape.radius_m, shape.length_m
    radial = mass_kg * (3.0 * r * r + h * h) / 12.0
    return np.diag([radial, radial, 0.5 * mass_kg * r * r])


def inertia_from_shapes(shapes: tuple[Shape, ...], mass_kg: float, com_m: Vector3) -> Inertia:
    """Inertia about ``com_m`` of ``mass_kg`` spread over ``shapes`` in proportion to volume.

    Each shape is a uniform solid; its inertia is rotated into link axes and moved to the
    link CoM with the parallel-axis theorem. When ``com_m`` is not the shapes' centroid the
    result is the inertia about that point (still positive definite), which is the usual
    first estimate for a link whose CoM is known but whose mass distribution is not.
    """
    volumes = [shape_volume_m3(s) for s in shapes]
    total_volume = sum(volumes)
    tensor = np.zeros((3, 3))
    com = np.asarray(com_m, dtype=float)
    for shape, volume in zip(shapes, volumes, strict=True):
        mass = mass_kg * volume / total_volume
        rotation = rotation_from_rpy(shape.rpy_rad)
        tensor += rotation @ shape_inertia_about_centre(shape, mass) @ rotation.T
        offset = np.asarray(shape.origin_m, dtype=float) - com
        tensor += mass * (float(offset @ offset) * np.eye(3) - np.outer(offset, offset))
    return Inertia(
        ixx=float(tensor[0, 0]),
        iyy=float(tensor[1, 1]),
        izz=float(tensor[2, 2]),
        ixy=float(tensor[0, 1]),
        ixz=float(tensor[0, 2]),
        iyz=float(tensor[1, 2]),
    )


def principal_moments(inertia: Inertia) -> np.ndarray:
    """Eigenvalues of the inertia tensor [kg m^2], ascending."""
    return np.linalg.eigvalsh(np.array(inertia.matrix()))
