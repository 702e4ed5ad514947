"""The closed-form leg IK against pinocchio's forward kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_py.model import RobotModel
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.controller import WalkingController
from firmware_py.walking.ik import LegGeometry, LegIk
from firmware_py.walking.planner import WalkingPlanner

SIDES = ("right", "left")


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def leg_of(model: RobotModel, side: str):
    return next(leg for leg in model.description.legs if leg.side == side)


def random_leg_configuration(model: RobotModel, side: str, rng: np.random.Generator) -> np.ndarray:
    """A random pelvis pose and leg angles inside the limits (knee bent, ankle roll < pi/2)."""
    d = model.description
    q = model.neutral_configuration()
    quaternion = rng.normal(size=4)
    q[0:3] = rng.uniform(-1.0, 1.0, 3)
    q[3:7] = quaternion / np.linalg.norm(quaternion)
    joints = np.zeros(len(d.joint_names))
    for name in leg_of(model, side).joints:
        limits = d.joint(name).limits
        joints[d.joint_names.index(name)] = rng.uniform(max(limits.lower_rad, -1.2),
                                                       min(limits.upper_rad, 1.2))
    joints[d.joint_names.index(f"{side}_knee")] = rng.uniform(0.05, 2.3)
    model.index.joints_into_q(joints, q)
    return q


@pytest.mark.parametrize("side", SIDES)
def test_ik_recovers_the_joint_angles_and_fk_matches_to_1e9(model: RobotModel, side: str) -> None:
    rng = np.random.default_rng(1)
    leg = leg_of(model, side)
    ik = LegIk(LegGeometry.from_leg(leg))
    index = [model.description.joint_names.index(n) for n in leg.joints]
    pelvis, sole = model.pelvis_frame_id, model.sole_frame_id[side]
    out = np.zeros(6)
    for _ in range(500):
        q = random_leg_configuration(model, side, rng)
        model.update_kinematics(q)
        p, s = model.data.oMf[pelvis], model.data.oMf[sole]
        assert not ik.solve(p.translation, p.rotation, s.translation, s.rotation, out)
        assert np.max(np.abs(out - q[model.index.q_index[index]])) < 1e-9
        # Forward kinematics of the solution puts the sole back on its target.
        q2 = q.copy()
        q2[model.index.q_index[index]] = out
        model.update_kinematics(q2)
        s2 = model.data.oMf[sole]
        assert np.max(np.abs(s2.translation - s.translation)) < 1e-9
        assert np.max(np.abs(s2.rotation - s.rotation)) < 1e-9


def test_standing_posture_is_what_the_ik_returns_for_the_standing_soles(model: RobotModel) -> None:
    q = model.neutral_configuration()
    standing = np.array(model.description.standing_positions())
    model.index.joints_into_q(standing, q)
    model.update_kinematics(q)
    out = np.zeros(6)
    for side in SIDES:
        leg = leg_of(model, side)
        p, s = model.data.oMf[model.pelvis_frame_id], model.data.oMf[model.sole_frame_id[side]]
        LegIk(LegGeometry.from_leg(leg)).solve(p.translation, p.rotation, s.translation,
                                               s.rotation, out)
        expected = [standing[model.description.joint_names.index(n)] for n in leg.joints]
        assert np.allclose(out, expected, atol=1e-12)


@pytest.mark.parametrize("distance_m", [0.0, 0.01, 0.59999, 0.7, 5.0])
def test_unreachable_targets_clamp_the_reach_and_never_give_nan(distance_m: float) -> None:
    model = RobotModel()
    leg = leg_of(model, "right")
    geometry = LegGeometry.from_leg(leg)
    ik = LegIk(geometry)
    hip = np.array(leg.hip_in_pelvis_m)
    ankle_target = hip - np.array([0.0, 0.0, distance_m])
    sole = ankle_target - np.array([0.0, 0.0, geometry.ankle_height_m])
    out = np.zeros(6)
    clamped = ik.solve(np.zeros(3), np.eye(3), sole, np.eye(3), out)
    assert np.all(np.isfinite(out))
    reachable = geometry.min_reach_m <= distance_m <= geometry.max_reach_m
    assert clamped == (not reachable)
    knee = out[3]
    assert geometry.knee_min_rad - 1e-12 <= knee <= 2.4 + 1e-9
    if distance_m > geometry.max_reach_m:
        assert knee == pytest.approx(geometry.knee_min_rad)


def test_clamped_target_keeps_the_direction_of_the_hip_ankle_line() -> None:
    model = RobotModel()
    leg = leg_of(model, "left")
    geometry = LegGeometry.from_leg(leg)
    ik = LegIk(geometry)
    direction = np.array([0.3, 0.1, -1.0]) / np.linalg.norm([0.3, 0.1, -1.0])
    hip = np.array(leg.hip_in_pelvis_m)
    sole = hip + 2.0 * direction - np.array([0.0, 0.0, geometry.ankle_height_m])
    out = np.zeros(6)
    assert ik.solve(np.zeros(3), np.eye(3), sole, np.eye(3), out)
    q = model.neutral_configuration()
    joints = np.zeros(len(model.description.joint_names))
    for value, name in zip(out, leg.joints, strict=True):
        joints[model.description.joint_names.index(name)] = value
    model.index.joints_into_q(joints, q)
    model.update_kinematics(q)
    ankle = model.data.oMf[model.frame_id("left_ankle_roll")].translation
    reached = (ankle - hip) / np.linalg.norm(ankle - hip)
    assert np.allclose(reached, direction, atol=1e-9)
    assert math.isclose(np.linalg.norm(ankle - hip), geometry.max_reach_m, rel_tol=1e-9)


def test_the_walking_controller_bends_the_knee_at_least_knee_min(model: RobotModel) -> None:
    """WalkingConfig.knee_min_rad reaches the controller's IK: a target just out of reach
    gets the configured knee bend, the leg a few mm shorter (2 l cos(k/2))."""
    controller = WalkingController(WalkingPlanner(WalkingConfig(knee_min_rad=0.3)), model)
    for ik in controller.leg_ik:
        g = ik.geometry
        assert g.knee_min_rad == 0.3
        assert g.thigh_length_m == g.shank_length_m == pytest.approx(0.30)
        assert g.max_reach_m == pytest.approx(2 * 0.30 * math.cos(0.15))
        out = np.zeros(6)
        ik.solve(np.array([0.0, 0.0, 0.76]), np.eye(3), np.array([0.0, -0.08, 0.0]), np.eye(3),
                 out)
        assert out[3] == pytest.approx(0.3)


def test_the_controller_counts_the_legs_out_of_reach_and_those_swinging(model: RobotModel) -> None:
    """``ik_clamped`` counts every leg-cycle whose sole target was out of reach,
    ``ik_clamped_swing`` those of the swing leg (the walk's summary reports both)."""
    controller = WalkingController(WalkingPlanner(WalkingConfig()), model)
    controller.pelvis_position_m[:] = (0.0, 0.0, 0.70)
    reachable = np.array([[0.0, -0.09, 0.0], [0.0, 0.09, 0.0]])
    far = np.array([0.40, 0.09, 0.0])  # 0.4 m ahead of the left hip: beyond the leg's reach
    controller.leg_references(reachable, 1)
    assert (controller.ik_clamped, controller.ik_clamped_swing) == (0, 0)
    controller.leg_references(np.array([reachable[0], far]), 1)  # the left leg swinging
    assert (controller.ik_clamped, controller.ik_clamped_swing) == (1, 1)
    controller.leg_references(np.array([reachable[0], far]), 0)  # the left leg supporting
    assert (controller.ik_clamped, controller.ik_clamped_swing) == (2, 1)
    controller.leg_references(np.array([reachable[0], far]), -1)  # double support
    assert (controller.ik_clamped, controller.ik_clamped_swing) == (3, 1)
