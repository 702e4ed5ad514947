"""The PyBullet plant: lockstep, joints, reflected inertia, friction, pushes, sensing, terrain."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin
import pytest

from protocol.robot import load_robot_description, urdf_from_description
from sim_bus.errors import SimBusError
from sim_bus.joint import Joint
from sim_bus.plant import Plant, PlantConfig, brick_terrain, paper_footholds
from sim_bus.plant.frames import rotation_from_quaternion
from sim_bus.plant.joints import JointArrays

ZERO_G = PlantConfig(gravity_m_s2=0.0)
UP = np.array([0.0, 0.0, 1.0, 0.0])


@pytest.fixture(scope="module")
def floating() -> Iterator[Plant]:
    """A plant without gravity, the robot lifted into the air."""
    with Plant(config=ZERO_G) as plant:
        yield plant


def lift(plant: Plant, joints: np.ndarray | None = None, height_m: float = 2.0) -> None:
    plant.reset()
    positions = np.array(plant.description.standing_positions()) if joints is None else joints
    plant.set_configuration(np.array([0.0, 0.0, height_m]), np.array([0, 0, 0, 1.0]), positions)


def joint_state(plant: Plant) -> np.ndarray:
    return np.array([[j.position(), j.velocity()] for j in plant.joints])


def test_joints_implement_the_joint_interface(floating: Plant) -> None:
    assert tuple(j.name for j in floating.joints) == floating.description.joint_names
    joint: Joint = floating.joint("right_knee")
    assert joint.position() == pytest.approx(0.5)
    with pytest.raises(SimBusError, match="no actuated joint 'right_wrist'"):
        floating.joint("right_wrist")


def test_lockstep_time_and_no_motion_without_step(floating: Plant) -> None:
    lift(floating)
    floating.joint("left_elbow").apply_torque(0.5)
    before = joint_state(floating)
    assert floating.time_s == 0.0 and np.array_equal(joint_state(floating), before)
    for _ in range(5):
        floating.step()
    assert floating.step_count == 5 and floating.time_s == pytest.approx(0.005)


def test_torque_is_held_and_reapplied_every_step(floating: Plant) -> None:
    """A torque set once keeps accelerating the joint over every following step."""
    lift(floating)
    elbow = floating.joint("right_elbow")
    elbow.apply_torque(-0.2)
    speeds = []
    for _ in range(20):
        floating.step()
        speeds.append(elbow.velocity())
    increments = np.diff(speeds)
    assert np.all(increments < 0) and increments[-1] == pytest.approx(increments[0], rel=0.3)
    assert elbow.torque_command() == -0.2


def plant_dynamics_model() -> pin.Model:
    """pinocchio model of what the plant simulates: N^2 J lumped into each driven link."""
    description = load_robot_description()
    model = pin.buildModelFromXML(urdf_from_description(description), pin.JointModelFreeFlyer())
    for joint in description.actuated_joints:
        assert joint.motor is not None
        jid = model.getJointId(joint.name)
        body = model.inertias[jid]
        axis = np.asarray(joint.axis)
        extra = joint.motor.model.reflected_inertia_kgm2 * np.outer(axis, axis)
        model.inertias[jid] = pin.Inertia(body.mass, body.lever, body.inertia + extra)
    return model


def test_reflected_inertia_is_lumped_into_the_driven_links(floating: Plant) -> None:
    """One step from rest under random torques: PyBullet's joint accelerations equal
    pinocchio's forward dynamics of the lumped model."""
    rng = np.random.default_rng(5)
    lift(floating)
    torques = rng.uniform(-2.0, 2.0, len(floating.joints))
    for joint, torque in zip(floating.joints, torques, strict=True):
        joint.apply_torque(torque)
    floating.step()
    accelerations = np.array([j.velocity() for j in floating.joints]) / floating.config.time_step_s
    model = plant_dynamics_model()
    data = model.createData()
    q = pin.neutral(model)
    q[2] = 2.0
    tau = np.zeros(model.nv)
    names = floating.description.joint_names
    for name, angle, torque in zip(
        names, floating.description.standing_positions(), torques, strict=True
    ):
        joint = model.joints[model.getJointId(name)]
        q[joint.idx_q] = angle
        tau[joint.idx_v] = torque
    expected = pin.aba(model, data, q, np.zeros(model.nv), tau)
    expected_joints = [expected[model.joints[model.getJointId(n)].idx_v] for n in names]
    assert np.allclose(accelerations, expected_joints, rtol=1e-3, atol=1e-3)


def test_joint_friction_opposes_motion() -> None:
    speeds = {}
    for friction in (True, False):
        with Plant(config=PlantConfig(gravity_m_s2=0.0, joint_friction=friction)) as plant:
            positions = np.array(plant.description.standing_positions())
            velocities = np.zeros(len(plant.joints))
            velocities[plant.description.joint_names.index("left_shoulder_yaw")] = 1.0
            plant.set_configuration(
                np.array([0, 0, 2.0]), np.array([0, 0, 0, 1.0]), positions, velocities
            )
            for _ in range(100):
                plant.step()
            speeds[friction] = plant.joint("left_shoulder_yaw").velocity()
    assert speeds[False] == pytest.approx(1.0, abs=0.02)
    assert speeds[True] < speeds[False] - 0.15


def test_friction_torque_law() -> None:
    """Applied torque = command - b qdot - F_c tanh(qdot / v_s)."""
    arrays = JointArrays(("a", "b", "c"))
    arrays.torque_command_nm[:] = [1.0, -2.0, 0.5]
    arrays.velocity_rad_s[:] = [0.5, -0.001, 0.0]
    arrays.viscous_nms_per_rad[:] = [0.5, 0.3, 0.1]
    arrays.coulomb_nm[:] = [0.9, 0.5, 0.2]
    expected = (
        arrays.torque_command_nm
        - arrays.viscous_nms_per_rad * arrays.velocity_rad_s
        - arrays.coulomb_nm * np.tanh(arrays.velocity_rad_s / 0.01)
    )
    assert np.allclose(arrays.applied_torques(0.01), expected)
    assert arrays.applied_torques(0.01)[2] == 0.5


def test_same_seed_same_trajectory_and_reset_reproduces() -> None:
    config = PlantConfig(initial_joint_noise_rad=0.01, seed=3)

    def run(plant: Plant) -> np.ndarray:
        for k in range(300):
            if k == 100:
                plant.push((30.0, 10.0, 0.0), 0.05)
            plant.step()
        return np.concatenate([joint_state(plant).ravel(), *plant.base_pose()])

    with Plant(config=config) as first, Plant(config=config) as second:
        start = joint_state(first)
        assert np.array_equal(start, joint_state(second))
        assert not np.allclose(start[:, 0], first.description.standing_positions())
        result = run(first)
        assert np.array_equal(result, run(second))
        first.reset(3)
        assert first.time_s == 0.0 and first.pushes == ()
        assert np.array_equal(result, run(first))
        first.reset(4)
        assert not np.array_equal(joint_state(first), start)


def test_push_changes_momentum_by_its_impulse(floating: Plant) -> None:
    lift(floating)
    floating.step()
    record = floating.push((50.0, -20.0, 10.0), 0.1, link="torso", start_s=0.01)
    before = floating.com_velocity_in_world()
    for _ in range(150):
        floating.step()
    assert floating.pushes == (record,)
    assert (record.start_s, record.applied_duration_s) == (pytest.approx(0.01), pytest.approx(0.1))
    expected = record.impulse_in_world_n_s / floating.body.total_mass_kg
    # Exact up to the O(dt^2) per step of integrating momentum A(q) v semi-implicitly.
    assert np.allclose(floating.com_velocity_in_world() - before, expected, atol=1e-5)
    with pytest.raises(SimBusError, match="in the past"):
        floating.push((1.0, 0.0, 0.0), 0.1, start_s=0.0)
    with pytest.raises(SimBusError, match="no link"):
        floating.push((1.0, 0.0, 0.0), 0.1, link="tail")


def test_frame_velocities_match_finite_differences(floating: Plant) -> None:
    """Frame velocities are those of the link frame origin (not of the link CoM)."""
    rng = np.random.default_rng(8)
    positions = np.array(floating.description.standing_positions())
    floating.reset()
    floating.set_configuration(
        np.array([0.0, 0.0, 2.0]),
        np.array([0, 0, 0, 1.0]),
        positions,
        rng.normal(0.0, 0.3, len(positions)),
    )
    floating.step()
    for name in ("pelvis", "right_foot", "imu"):
        index = floating.body.link_index[name]
        previous = floating.body.frame_state(index)[0]
        floating.step()
        origin, _, velocity, omega = floating.body.frame_state(index)
        # Semi-implicit Euler: the position moved with the velocity after the step.
        forward = (origin - previous) / floating.config.time_step_s
        error = float(np.abs(forward - velocity).max())
        com_offset = np.asarray(floating.body.link_com(index)) - origin
        assert error < 3e-4
        if name == "right_foot":
            # The CoM's velocity would be off by w x (c - o), much more than that.
            assert np.abs(np.cross(omega, com_offset)).max() > 0.01


def test_imu_in_free_fall_and_rotating() -> None:
    with Plant() as plant:
        positions = np.array(plant.description.standing_positions())
        tilted = np.array([np.sin(0.15), 0.0, 0.0, np.cos(0.15)])
        plant.set_configuration(np.array([0.0, 0.0, 3.0]), tilted, positions)
        for _ in range(20):
            plant.step()
        # Free fall without rotation: an accelerometer reads nothing.
        assert np.allclose(plant.imu().specific_force_in_imu_m_s2, 0.0, atol=1e-6)
        plant.set_configuration(
            np.array([0.0, 0.0, 3.0]), tilted, positions, np.linspace(-0.5, 0.5, len(positions))
        )
        for _ in range(20):
            plant.step()
        reading = plant.imu()
        _, quaternion = plant.link_pose_in_world("imu")
        rotation = rotation_from_quaternion(quaternion)
        assert np.allclose(
            rotation @ reading.angular_velocity_in_imu_rad_s, plant.base_twist()[1], atol=1e-12
        )
        assert np.linalg.norm(reading.angular_velocity_in_imu_rad_s) > 0.05
        assert np.allclose(reading.quaternion_imu_to_world_xyzw, quaternion)


def test_standing_on_bricks() -> None:
    footholds = paper_footholds()
    assert len(footholds) == 13 and footholds[2] == (0.15, 0.08) and footholds[-1][0] == 1.65
    terrain = brick_terrain(footholds, brick_height_m=0.05)
    # The left foot's half step (0.15 m < 0.20 m sole) shares its starting brick.
    assert len(terrain.bricks) == 12
    assert terrain.bricks[1].size_m == pytest.approx((0.35, 0.11, 0.05))
    assert all(brick.size_m == pytest.approx((0.20, 0.11, 0.05)) for brick in terrain.bricks[2:])
    with Plant(terrain=terrain) as plant:
        for side in ("right", "left"):
            assert plant.link_pose_in_world(f"{side}_sole")[0][2] == pytest.approx(0.05, abs=1e-3)
        for _ in range(20):
            plant.step()
        contacts = plant.contacts()
        assert contacts and {c.other_body_id for c in contacts} <= set(plant.terrain_body_ids[1:3])
        assert {c.link for c in contacts} == {"right_foot", "left_foot"}
        assert plant.foot_in_contact("right") and plant.foot_in_contact("left")
        assert all(c.normal_in_world[2] > 0.99 for c in contacts)


def test_no_contact_in_the_air(floating: Plant) -> None:
    lift(floating)
    floating.step()
    assert floating.contacts() == []
    assert not floating.foot_in_contact("left")
    assert floating.contact_cop_in_world() is None
    with pytest.raises(SimBusError, match="no foot 'middle'"):
        floating.foot_in_contact("middle")
