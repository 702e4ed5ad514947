"""Rigid transforms in double precision for the plant (quaternions x, y, z, w; Hamilton).

PyBullet's ``multiplyTransforms``/``invertTransform`` and the link-frame outputs [4]/[5] of
``getLinkState`` are single precision (errors ~1e-7 m); the CoM-frame outputs [0]/[1] and
``getDynamicsInfo`` are double. The plant composes link frames from the latter here.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def cross(a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    """a x b for 3-vectors (numpy's cross is ~50x slower on single vectors)."""
    return np.array(
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    )


def quaternion_multiply(a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    """Hamilton product a * b of (x, y, z, w) quaternions."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def quaternion_conjugate(q: Sequence[float]) -> np.ndarray:
    """The inverse rotation of a unit quaternion (x, y, z, w)."""
    return np.array([-q[0], -q[1], -q[2], q[3]])


def rotation_from_quaternion(q: Sequence[float]) -> np.ndarray:
    """3x3 rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array(
        [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
            [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
            [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
        ]
    )


def link_frame_from_com_frame(
    com_position: Sequence[float],
    com_quaternion: Sequence[float],
    local_position: Sequence[float],
    local_quaternion: Sequence[float],
) -> tuple[np.ndarray, np.ndarray]:
    """Link frame from its CoM frame: T_link = T_com * inverse(T_local) (T_local = CoM in link)."""
    quaternion = quaternion_multiply(com_quaternion, quaternion_conjugate(local_quaternion))
    position = np.asarray(com_position) - rotation_from_quaternion(quaternion) @ np.asarray(
        local_position
    )
    return position, quaternion


def com_frame_from_link_frame(
    link_position: Sequence[float],
    link_quaternion: Sequence[float],
    local_position: Sequence[float],
    local_quaternion: Sequence[float],
) -> tuple[np.ndarray, np.ndarray]:
    """CoM frame from the link frame: T_com = T_link * T_local."""
    position = np.asarray(link_position) + rotation_from_quaternion(link_quaternion) @ np.asarray(
        local_position
    )
    return position, quaternion_multiply(link_quaternion, local_quaternion)
