"""Measured centre of pressure from the ankle F/T wrenches.

Each sensor reports the wrench ``(f, tau)`` the foot exerts on the leg, at the sensor origin and
in sensor axes (z up the leg); the sole plane is ``z = -d`` in those axes, ``d`` the sensor's
height above the sole. The ground's force acts through the CoP ``p = (p_x, p_y, -d)``, where
it has no moment about x and y, so ``tau = p x f`` there:

    tau_x = p_y f_z + d f_y   ->   p_x = -(tau_y + f_x d) / f_z
    tau_y = -d f_x - p_x f_z  ->   p_y =  (tau_x - f_y d) / f_z

(the foot's own weight and inertia below the sensor are neglected: 0.3 kg here). The point is
moved to world with the sensor frame's pose, and the feet's CoPs are combined weighted by their
vertical forces. Callers use only feet in contact (``f_z`` well above zero).
"""

from __future__ import annotations

import numpy as np


def cop_in_sensor_frame(
    force_n: np.ndarray, torque_nm: np.ndarray, sensor_height_m: float, out: np.ndarray
) -> np.ndarray:
    """The CoP [m] of one foot in its sensor frame (3 entries, z = -height) into ``out``.

    ``force_n`` [N] and ``torque_nm`` [N m]: foot on leg, at the sensor origin, sensor axes;
    ``force_n[2]`` must be non-zero.
    """
    out[0], out[1] = cop_xy_in_sensor_frame(
        float(force_n[0]), float(force_n[1]), float(force_n[2]),
        float(torque_nm[0]), float(torque_nm[1]), sensor_height_m,
    )  # fmt: skip
    out[2] = -sensor_height_m
    return out


def cop_xy_in_sensor_frame(
    fx: float, fy: float, fz: float, tx: float, ty: float, sensor_height_m: float
) -> tuple[float, float]:
    """:func:`cop_in_sensor_frame`'s x and y [m] from the force [N] and the torque's x and y
    [N m] as Python floats (the estimator has them as floats already; ``fz`` non-zero)."""
    d = sensor_height_m
    return -(ty + fx * d) / fz, (tx - fy * d) / fz


def point_in_world(
    frame_position_in_world_m: np.ndarray,
    rotation_frame_to_world: np.ndarray,
    point_in_frame_m: np.ndarray,
    out: np.ndarray,
) -> np.ndarray:
    """``p_world = t + R p_frame`` [m] into ``out`` (3 entries)."""
    np.matmul(rotation_frame_to_world, point_in_frame_m, out=out)
    out += frame_position_in_world_m
    return out


def vertical_force_in_world_n(rotation_sensor_to_world: np.ndarray, force_n: np.ndarray) -> float:
    """World z component [N] of a force given in sensor axes."""
    r = rotation_sensor_to_world
    return float(r[2, 0] * force_n[0] + r[2, 1] * force_n[1] + r[2, 2] * force_n[2])


def sensor_height_above_sole_m(
    sensor_position_in_world_m: np.ndarray,
    rotation_sensor_to_world: np.ndarray,
    sole_position_in_world_m: np.ndarray,
) -> float:
    """``d`` [m]: the sole frame origin's depth below the sensor origin along the sensor z."""
    offset = sensor_position_in_world_m - sole_position_in_world_m
    return float(rotation_sensor_to_world[:, 2] @ offset)


def combine_cops_xy(
    cop_a_xy_m: np.ndarray,
    weight_a: float,
    cop_b_xy_m: np.ndarray,
    weight_b: float,
    out: np.ndarray,
) -> np.ndarray:
    """Weighted mean ``(w_a a + w_b b) / (w_a + w_b)`` of two points (x, y) [m] into ``out``.

    Weights are the vertical forces [N] (>= 0, not both zero); ``out`` may alias an input.
    """
    out[0], out[1] = weighted_mean_xy(
        float(cop_a_xy_m[0]), float(cop_a_xy_m[1]), weight_a,
        float(cop_b_xy_m[0]), float(cop_b_xy_m[1]), weight_b,
    )  # fmt: skip
    return out


def weighted_mean_xy(
    ax: float, ay: float, weight_a: float, bx: float, by: float, weight_b: float
) -> tuple[float, float]:
    """:func:`combine_cops_xy` of Python floats: ``(w_a a + w_b b) / (w_a + w_b)`` [m]."""
    total = weight_a + weight_b
    wa, wb = weight_a / total, weight_b / total
    return wa * ax + wb * bx, wa * ay + wb * by
