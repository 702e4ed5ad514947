"""The firmware's kinematics (pinocchio) against PyBullet's, and Jacobians against differences.

This test loads both the firmware model and the plant; the firmware package itself never
imports PyBullet.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.model import RobotModel, base_into_q, base_twist_into_v
from sim_bus.plant import Plant
from sim_bus.plant.frames import rotation_from_quaternion

CONFIGURATIONS = 1000
TOLERANCE_M = 1e-6


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def plant() -> Iterator[Plant]:
    with Plant() as plant:
        yield plant


def random_state(model: RobotModel, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    limits = [j.limits for j in model.description.actuated_joints]
    lower = np.array([lim.lower_rad for lim in limits if lim])
    upper = np.array([lim.upper_rad for lim in limits if lim])
    quaternion = rng.normal(size=4)
    return (
        rng.uniform(-2.0, 2.0, 3),
        quaternion / np.linalg.norm(quaternion),
        rng.uniform(lower, upper),
    )


def test_joint_order_maps_by_name(model: RobotModel) -> None:
    for name, iq, iv in zip(
        model.description.joint_names, model.index.q_index, model.index.v_index, strict=True
    ):
        joint = model.model.joints[model.model.getJointId(name)]
        assert (joint.idx_q, joint.idx_v) == (iq, iv)
    assert model.model.frames[model.sole_frame_id["left"]].name == "left_sole"
    assert model.model.frames[model.ft_frame_id["right"]].name == "right_foot"
    assert model.model.frames[model.imu_frame_id].name == "imu"
    assert model.model.frames[model.pelvis_frame_id].name == "pelvis"
    q = model.neutral_configuration()
    model.index.joints_into_q(np.arange(20.0), q)
    assert np.array_equal(model.index.joints_from_q(q, np.zeros(20)), np.arange(20.0))


def test_fk_and_com_match_pybullet(model: RobotModel, plant: Plant) -> None:
    """Every link origin and frame (soles, F/T, IMU, pelvis...) and the CoM, 1000 random
    configurations and base poses: pinocchio and PyBullet agree within 1e-6 m."""
    rng = np.random.default_rng(7)
    names = list(plant.body.link_index)
    assert {"right_sole", "left_sole", "right_foot", "left_foot", "imu", "pelvis"} <= set(names)
    ids = [model.frame_id(name) for name in names]
    q = model.neutral_configuration()
    position, rotation, com = np.zeros(3), np.zeros((3, 3)), np.zeros(3)
    worst_position = worst_rotation = worst_com = 0.0
    for _ in range(CONFIGURATIONS):
        base_position, base_quaternion, joints = random_state(model, rng)
        plant.set_configuration(base_position, base_quaternion, joints)
        base_into_q(base_position, base_quaternion, q)
        model.index.joints_into_q(joints, q)
        model.update_kinematics(q)
        for name, frame in zip(names, ids, strict=True):
            origin, quaternion = plant.link_pose_in_world(name)
            model.frame_position_in_world(frame, position)
            model.frame_rotation_to_world(frame, rotation)
            worst_position = max(worst_position, float(np.abs(position - origin).max()))
            worst_rotation = max(
                worst_rotation, float(np.abs(rotation - rotation_from_quaternion(quaternion)).max())
            )
        model.com_in_world(com)
        worst_com = max(worst_com, float(np.abs(com - plant.com_in_world()).max()))
    print(
        f"max |FK error| {worst_position:.2e} m, rotation {worst_rotation:.2e}, "
        f"CoM {worst_com:.2e} m over {CONFIGURATIONS} configurations"
    )
    assert worst_position < TOLERANCE_M
    assert worst_rotation < TOLERANCE_M
    assert worst_com < TOLERANCE_M


def test_base_twist_convention(model: RobotModel, plant: Plant) -> None:
    """A pelvis twist given in world axes, converted to pinocchio's v, reproduces the world
    velocity of a foot computed by PyBullet from its own state."""
    rng = np.random.default_rng(3)
    base_position, base_quaternion, joints = random_state(model, rng)
    q = model.neutral_configuration()
    base_into_q(base_position, base_quaternion, q)
    model.index.joints_into_q(joints, q)
    linear, angular = rng.normal(size=3), rng.normal(size=3)
    v = np.zeros(model.nv)
    base_twist_into_v(rotation_from_quaternion(base_quaternion), linear, angular, v)
    plant.set_configuration(base_position, base_quaternion, joints)
    plant.client.resetBaseVelocity(
        plant.body.body_id,
        list(
            linear
            + np.cross(
                angular,
                rotation_from_quaternion(base_quaternion)
                @ np.asarray(plant.body.local_inertial_pos[0]),
            )
        ),
        list(angular),
    )
    model.update_jacobians(q)
    jacobian = np.zeros((6, model.nv))
    frame = model.frame_id("right_foot")
    velocity = model.frame_jacobian(frame, jacobian) @ v
    _, _, foot_velocity, foot_omega = plant.body.frame_state(plant.body.link_index["right_foot"])
    assert np.allclose(velocity[:3], foot_velocity, atol=1e-9)
    assert np.allclose(velocity[3:], foot_omega, atol=1e-9)


def test_jacobians_match_finite_differences(model: RobotModel) -> None:
    rng = np.random.default_rng(11)
    base_position, base_quaternion, joints = random_state(model, rng)
    q = model.neutral_configuration()
    base_into_q(base_position, base_quaternion, q)
    model.index.joints_into_q(joints, q)
    v = rng.normal(size=model.nv)
    eps = 1e-7
    frame = model.frame_id("left_sole")
    model.update_jacobians(q)
    jacobian, com_jacobian = np.zeros((6, model.nv)), np.zeros((3, model.nv))
    predicted = model.frame_jacobian(frame, jacobian) @ v
    predicted_com = model.com_jacobian(com_jacobian) @ v
    before, com_before = np.zeros(3), np.zeros(3)
    model.update_kinematics(q)
    model.frame_position_in_world(frame, before)
    model.com_in_world(com_before)
    rotation_before = model.data.oMf[frame].rotation.copy()
    model.update_kinematics(pin.integrate(model.model, q, v * eps))
    after, com_after = np.zeros(3), np.zeros(3)
    model.frame_position_in_world(frame, after)
    model.com_in_world(com_after)
    omega = pin.log3(model.data.oMf[frame].rotation @ rotation_before.T) / eps
    assert np.allclose((after - before) / eps, predicted[:3], atol=1e-5)
    assert np.allclose(omega, predicted[3:], atol=1e-5)
    assert np.allclose((com_after - com_before) / eps, predicted_com, atol=1e-5)
