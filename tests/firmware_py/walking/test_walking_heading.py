"""The swing leg's IK turned to the measured heading (SwingConfig.measured_heading)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from firmware_py.model import RobotModel
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.controller import WalkingController
from firmware_py.walking.kinematics import heading_quaternion
from firmware_py.walking.planner import WalkingPlanner

LEFT, RIGHT = 1, 0


def quaternion_about(axis: tuple[float, float, float], angle_rad: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.array([*(math.sin(0.5 * angle_rad) * a), math.cos(0.5 * angle_rad)])


def multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product of quaternions (x, y, z, w)."""
    px, py, pz, pw = p
    qx, qy, qz, qw = q
    return np.array([pw * qx + px * qw + py * qz - pz * qy,
                     pw * qy - px * qz + py * qw + pz * qx,
                     pw * qz + px * qy - py * qx + pz * qw,
                     pw * qw - px * qx - py * qy - pz * qz])


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@pytest.mark.parametrize("yaw_deg", [0.0, 3.0, -40.0, 120.0, 179.0])
def test_the_heading_of_a_yaw_roll_pitch_attitude_is_its_yaw(yaw_deg: float) -> None:
    """Yaw then pitch then roll (z-y-x): the heading is the yaw alone, w >= 0."""
    yaw = quaternion_about((0, 0, 1), math.radians(yaw_deg))
    attitude = multiply(multiply(yaw, quaternion_about((0, 1, 0), 0.05)),
                        quaternion_about((1, 0, 0), -0.03))
    out = np.full(4, np.nan)
    heading_quaternion(attitude, out)
    assert out == pytest.approx(yaw, abs=1e-12)
    heading_quaternion(-attitude, out)  # the same rotation
    assert out == pytest.approx(yaw, abs=1e-12)
    assert out[3] >= 0.0


def test_a_pitch_and_roll_attitude_has_no_heading() -> None:
    out = np.zeros(4)
    tilt = multiply(quaternion_about((0, 1, 0), 0.2), quaternion_about((1, 0, 0), -0.1))
    heading_quaternion(tilt, out)
    assert out == pytest.approx([0.0, 0.0, 0.0, 1.0], abs=1e-12)


def swing_sole_from_the_references(model: RobotModel, measured_heading: bool,
                                   yaw_rad: float, swing_phase: float) -> tuple[np.ndarray, ...]:
    """The controller's leg references for a left swing with the pelvis measured at
    ``yaw_rad``; the soles where those joint angles put them under the measured (yawed)
    pelvis, the left sole's rotation, and the targets."""
    config = WalkingConfig()
    config = dataclasses.replace(config, swing=dataclasses.replace(
        config.swing, measured_pelvis=False, measured_heading=measured_heading))
    controller = WalkingController(WalkingPlanner(config), model)
    quaternion = quaternion_about((0, 0, 1), yaw_rad)
    controller.measured.quaternion_xyzw[:] = quaternion
    controller.feet.swing_phase = swing_phase
    controller.pelvis_position_m[:] = (0.0, 0.0, 0.70)
    soles = np.array([[-0.05, -0.09, 0.0], [0.15, 0.09, 0.03]])
    controller.leg_references(soles, LEFT)
    q = model.neutral_configuration()
    q[0:3] = controller.pelvis_position_m
    q[3:7] = quaternion
    model.index.joints_into_q(controller.position_ref_rad, q)
    model.update_kinematics(q)
    assert model.data.oMf[model.pelvis_frame_id].translation == pytest.approx(q[0:3], abs=1e-12)
    left = model.data.oMf[model.sole_frame_id["left"]]
    right = model.data.oMf[model.sole_frame_id["right"]].translation.copy()
    return left.translation.copy(), left.rotation.copy(), right, soles


def test_the_swing_sole_lands_on_its_target_under_a_turned_pelvis(model: RobotModel) -> None:
    """Late in the swing the measured heading is fully in: the sole lands on its target and
    square to the world although the pelvis has turned by 3 deg."""
    left, rotation, _, soles = swing_sole_from_the_references(model, True, math.radians(3.0), 0.9)
    assert left == pytest.approx(soles[LEFT], abs=1e-9)
    assert rotation == pytest.approx(np.eye(3), abs=1e-9)


def test_without_the_heading_the_turned_pelvis_takes_the_sole_off_its_target(
        model: RobotModel) -> None:
    """The upright reference alone: the sole turns with the pelvis, ~9 mm off at 3 deg."""
    left, _, _, soles = swing_sole_from_the_references(model, False, math.radians(3.0), 0.9)
    assert np.linalg.norm(left - soles[LEFT]) > 0.005


def test_the_heading_blends_in_from_the_upright_reference_at_lift_off(model: RobotModel) -> None:
    """At lift-off the swing leg's references are the upright ones (no jump from the stance
    posture); the stance leg never takes the heading."""
    yaw = math.radians(3.0)
    with_heading = swing_sole_from_the_references(model, True, yaw, 0.0)
    without = swing_sole_from_the_references(model, False, yaw, 0.0)
    assert with_heading[0] == pytest.approx(without[0], abs=1e-12)
    late_with = swing_sole_from_the_references(model, True, yaw, 0.9)
    late_without = swing_sole_from_the_references(model, False, yaw, 0.9)
    assert late_with[2] == pytest.approx(late_without[2], abs=1e-12)
