"""The CoP formula against known wrenches, its transform to world, the force weighting."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_py.estimation.cop import (
    combine_cops_xy,
    cop_in_sensor_frame,
    point_in_world,
    sensor_height_above_sole_m,
    vertical_force_in_world_n,
)

HEIGHT = 0.03  # sensor origin above the sole [m]


def wrench_at_sensor(point: np.ndarray, force: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The wrench at the sensor origin of a force applied at ``point`` (sensor frame)."""
    return force.copy(), np.cross(point, force)


@pytest.mark.parametrize(
    ("px", "py", "force"),
    [
        (0.0, 0.0, (0.0, 0.0, 220.0)),
        (0.07, -0.03, (0.0, 0.0, 300.0)),
        (-0.09, 0.045, (15.0, -20.0, 150.0)),  # with friction at the sole
        (0.05, 0.02, (-40.0, 30.0, 90.0)),
    ],
)
def test_recovers_the_point_of_a_known_wrench(px: float, py: float, force: tuple) -> None:
    """A force through (px, py) on the sole plane, seen at a sensor HEIGHT above it."""
    point = np.array([px, py, -HEIGHT])
    f, tau = wrench_at_sensor(point, np.array(force, dtype=float))
    cop = cop_in_sensor_frame(f, tau, HEIGHT, np.zeros(3))
    assert np.allclose(cop, point, atol=1e-12)
    # The formula as written in the docstring, for the record.
    assert cop[0] == pytest.approx(-(tau[1] + f[0] * HEIGHT) / f[2])
    assert cop[1] == pytest.approx((tau[0] - f[1] * HEIGHT) / f[2])


def test_a_vertical_moment_does_not_move_the_cop() -> None:
    f, tau = wrench_at_sensor(np.array([0.02, 0.01, -HEIGHT]), np.array([0.0, 0.0, 200.0]))
    tau[2] += 3.0  # yaw friction moment
    assert np.allclose(cop_in_sensor_frame(f, tau, HEIGHT, np.zeros(3))[:2], [0.02, 0.01])


def test_transform_to_world_and_vertical_force() -> None:
    angle = math.radians(10.0)  # the foot pitched 10 deg (toe down), sensor at (1, 2, 0.05)
    rotation = np.array(
        [[math.cos(angle), 0, math.sin(angle)], [0, 1, 0], [-math.sin(angle), 0, math.cos(angle)]]
    )
    position = np.array([1.0, 2.0, 0.05])
    cop = point_in_world(position, rotation, np.array([0.1, 0.0, -HEIGHT]), np.zeros(3))
    assert np.allclose(cop, position + rotation @ [0.1, 0.0, -HEIGHT])
    force = np.array([0.0, 0.0, 100.0])
    assert vertical_force_in_world_n(rotation, force) == pytest.approx(100.0 * math.cos(angle))
    sole = position + rotation @ [0.0, 0.0, -HEIGHT]
    assert sensor_height_above_sole_m(position, rotation, sole) == pytest.approx(HEIGHT)


def test_combined_cop_is_weighted_by_vertical_force() -> None:
    out = np.zeros(2)
    combine_cops_xy(np.array([0.0, 0.08]), 100.0, np.array([0.1, -0.08]), 300.0, out)
    assert np.allclose(out, [0.075, -0.04])
    combine_cops_xy(np.array([0.0, 0.08]), 0.0, np.array([0.1, -0.08]), 300.0, out)
    assert np.allclose(out, [0.1, -0.08])
