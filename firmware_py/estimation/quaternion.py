"""Unit quaternions (w, x, y, z), Hamilton convention, as small functions writing into ``out``.

``q`` rotates frame vectors into world: ``v_world = R(q) v_frame``. Scalar maths on Python
floats (4 and 9 numbers): nothing survives a call. pinocchio and PyBullet order the same
quaternion (x, y, z, w).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def rotation_from_quaternion(w: float, x: float, y: float, z: float,
                             out: np.ndarray) -> np.ndarray:
    """3x3 rotation matrix of the unit quaternion ``w + x i + y j + z k`` into ``out``."""
    # Python floats (numpy scalars given are converted once): the same IEEE arithmetic as
    # numpy scalars', at a fraction of their cost per operation.
    w, x, y, z = float(w), float(x), float(y), float(z)
    out[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    out[0, 1] = 2.0 * (x * y - z * w)
    out[0, 2] = 2.0 * (x * z + y * w)
    out[1, 0] = 2.0 * (x * y + z * w)
    out[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    out[1, 2] = 2.0 * (y * z - x * w)
    out[2, 0] = 2.0 * (x * z - y * w)
    out[2, 1] = 2.0 * (y * z + x * w)
    out[2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return out


def rotation_from_quaternion_wxyz(q: np.ndarray, out: np.ndarray) -> np.ndarray:
    """3x3 rotation matrix of the unit quaternion ``q`` (w, x, y, z), written into ``out``."""
    return rotation_from_quaternion(float(q[0]), float(q[1]), float(q[2]), float(q[3]), out)


def quaternion_multiply_wxyz(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Hamilton product ``a * b`` of (w, x, y, z) quaternions into ``out`` (may alias a or b)."""
    # Python floats: the same values as float(a[i]), cheaper
    out[0], out[1], out[2], out[3] = quaternion_product(a.tolist(), b.tolist())
    return out


def quaternion_product(
    a: Sequence[float], b: Sequence[float]
) -> tuple[float, float, float, float]:
    """Hamilton product ``a * b`` of (w, x, y, z) quaternions given as Python floats."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def quaternion_from_tilt_wxyz(
    specific_force_m_s2: np.ndarray, yaw_rad: float, out: np.ndarray
) -> np.ndarray:
    """Orientation with the roll and pitch a resting accelerometer reads, and ``yaw_rad``.

    Roll = atan2(f_y, f_z), pitch = atan2(-f_x, hypot(f_y, f_z)); q = Rz(yaw) Ry(pitch) Rx(roll).
    """
    fx, fy, fz = (float(v) for v in specific_force_m_s2)
    roll = math.atan2(fy, fz)
    pitch = math.atan2(-fx, math.hypot(fy, fz))
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw_rad), math.sin(0.5 * yaw_rad)
    out[0] = cy * cp * cr + sy * sp * sr
    out[1] = cy * cp * sr - sy * sp * cr
    out[2] = cy * sp * cr + sy * cp * sr
    out[3] = sy * cp * cr - cy * sp * sr
    return out


def integrate_quaternion_wxyz(
    q: np.ndarray, wx: float, wy: float, wz: float, dt_s: float
) -> np.ndarray:
    """``q <- q * exp(omega dt / 2)`` in place (body rate [rad/s], exact for constant rate)."""
    angle = math.sqrt(wx * wx + wy * wy + wz * wz) * dt_s
    half = 0.5 * angle
    # sin(half) / |omega|, with its limit dt / 2 for a vanishing rate.
    scale = math.sin(half) / angle * dt_s if angle > 1e-12 else 0.5 * dt_s
    dw, dx, dy, dz = math.cos(half), wx * scale, wy * scale, wz * scale
    w, x, y, z = q.tolist()
    nw = w * dw - x * dx - y * dy - z * dz
    nx = w * dx + x * dw + y * dz - z * dy
    ny = w * dy - x * dz + y * dw + z * dx
    nz = w * dz + x * dy - y * dx + z * dw
    norm = math.sqrt(nw * nw + nx * nx + ny * ny + nz * nz)
    q[0], q[1], q[2], q[3] = nw / norm, nx / norm, ny / norm, nz / norm
    return q


def align_up_wxyz(q: np.ndarray, up_in_frame: np.ndarray) -> np.ndarray:
    """Turn ``q`` in place by the least rotation after which the world's up, seen in the
    frame, is ``up_in_frame`` (unit); yaw about that axis is kept.

    With ``b = R(q)^T e_z`` the believed up, ``q <- q * d`` where ``d`` turns ``up_in_frame``
    onto ``b`` (axis ``u x b``), so that ``R(q d)^T e_z = up_in_frame``.
    """
    w, x, y, z = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    # Third row of R(q): the world z axis in frame axes.
    bx, by, bz = 2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)
    ux, uy, uz = float(up_in_frame[0]), float(up_in_frame[1]), float(up_in_frame[2])
    ax, ay, az = uy * bz - uz * by, uz * bx - ux * bz, ux * by - uy * bx
    s = math.sqrt(ax * ax + ay * ay + az * az)
    if s < 1e-12:
        return q
    half = 0.5 * math.atan2(s, ux * bx + uy * by + uz * bz)
    k = math.sin(half) / s
    d = np.array([math.cos(half), ax * k, ay * k, az * k])
    quaternion_multiply_wxyz(q, d, q)
    q /= math.sqrt(float(q @ q))
    return q


def align_yaw_wxyz(q: np.ndarray, forward_in_frame: np.ndarray) -> float:
    """Turn ``q`` in place about the world's vertical so that ``forward_in_frame`` points
    along world +x in the horizontal plane; returns the heading removed [rad].

    ``q <- Rz(-psi) q`` with ``psi`` the world heading of ``R(q) forward``: roll and pitch
    (the up seen in the frame) are unchanged. A vertical ``forward`` has no heading: ``q``
    is left as it is and 0 returned.
    """
    w, x, y, z = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    f = forward_in_frame
    fx, fy, fz = float(f[0]), float(f[1]), float(f[2])
    # First two rows of R(q) times forward: its world x and y.
    wx = (1.0 - 2.0 * (y * y + z * z)) * fx + 2.0 * (x * y - z * w) * fy
    wx += 2.0 * (x * z + y * w) * fz
    wy = 2.0 * (x * y + z * w) * fx + (1.0 - 2.0 * (x * x + z * z)) * fy
    wy += 2.0 * (y * z - x * w) * fz
    if math.hypot(wx, wy) < 1e-9:
        return 0.0
    psi = math.atan2(wy, wx)
    c, s = math.cos(-0.5 * psi), math.sin(-0.5 * psi)
    # (c, 0, 0, s) * (w, x, y, z)
    q[0], q[1], q[2], q[3] = c * w - s * z, c * x - s * y, c * y + s * x, c * z + s * w
    q /= math.sqrt(float(q @ q))
    return psi
