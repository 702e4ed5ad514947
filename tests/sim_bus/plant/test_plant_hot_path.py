"""The plant's per-step shortcuts give what the general frame computation gives."""

from __future__ import annotations

import numpy as np
import pytest

from sim_bus.errors import SimBusError
from sim_bus.plant import Plant, brick_terrain, paper_footholds
from sim_bus.plant.body import BASE
from sim_bus.plant.frames import rotation_from_quaternion
from sim_bus.plant.sensing import foot_on_leg_wrench


def moving(plant: Plant) -> None:
    """The robot tumbling in the air with every joint moving."""
    rng = np.random.default_rng(3)
    positions = np.array(plant.description.standing_positions())
    tilted = np.array([np.sin(0.2), 0.1, 0.0, np.cos(0.2)])
    tilted /= np.linalg.norm(tilted)
    velocities = rng.normal(0.0, 0.5, len(positions))
    plant.set_configuration(np.array([0.0, 0.0, 3.0]), tilted, positions, velocities)
    for _ in range(5):
        plant.step()


def test_frame_state_tuples_equal_frame_state() -> None:
    with Plant() as plant:
        moving(plant)
        identity = 0
        for name, index in plant.body.link_index.items():
            fast = plant.body.frame_state_tuple(index)
            general = plant.body.frame_state(index)
            for got, expected in zip(fast, general, strict=True):
                assert np.array_equal(np.asarray(got), expected), name
            identity += plant.body._identity_inertial[index + 1]
        assert identity > 0  # the IMU link, among others, takes the one-call path


def test_imu_reading_is_the_frame_state_after_the_step() -> None:
    with Plant() as plant:
        moving(plant)
        index = plant.body.link_index[plant.description.imu.frame]
        before = plant.body.frame_state(index)[2]
        plant.step()
        _, quaternion, velocity, omega = plant.body.frame_state(index)
        reading = plant.imu()
        rotation = rotation_from_quaternion(quaternion)
        gravity = np.array([0.0, 0.0, -plant.config.gravity_m_s2])
        acceleration = (velocity - before) / plant.config.time_step_s
        # The R^T products are float sums: within an ulp or so of numpy's matrix product.
        exact = {"rtol": 1e-14, "atol": 1e-14}
        assert np.allclose(reading.angular_velocity_in_imu_rad_s, rotation.T @ omega, **exact)
        assert np.allclose(
            reading.specific_force_in_imu_m_s2, rotation.T @ (acceleration - gravity), **exact
        )
        assert np.array_equal(reading.quaternion_imu_to_world_xyzw, quaternion)
        gyro, force, xyzw = plant.imu_floats()
        assert gyro == tuple(reading.angular_velocity_in_imu_rad_s.tolist())
        assert force == tuple(reading.specific_force_in_imu_m_s2.tolist())
        assert xyzw == tuple(quaternion.tolist())


def test_ft_wrench_floats_equal_the_array_computation() -> None:
    with Plant() as plant:
        moving(plant)
        for side in ("left", "right"):
            sensor = plant.description.ft_sensor(plant.description.foot(side).ft_sensor)
            joint = plant.body.joint_index[sensor.joint]
            reading = plant.client.getJointState(plant.body.body_id, joint)[2]
            com = np.asarray(plant.body.local_inertial_pos[plant.body.link_index[sensor.frame] + 1])
            force, torque = np.empty(3), np.empty(3)
            foot_on_leg_wrench(reading, com, force, torque)
            got_force, got_torque = plant.ft_wrench(side)
            assert np.array_equal(got_force, force) and np.array_equal(got_torque, torque)
            assert np.abs(force).max() > 0.0


def test_ft_wrench_of_an_unknown_foot_names_the_feet() -> None:
    with Plant() as plant, pytest.raises(SimBusError, match=r"middle.*left"):
        plant.ft_wrench("middle")


def test_robot_collision_group_changes_no_contact() -> None:
    """Robot-link pairs are kept out of the broadphase: the same trajectory as without."""

    def trajectory(keep_filter: bool) -> bytes:
        with Plant(terrain=brick_terrain(paper_footholds())) as plant:
            body = plant.body
            if not keep_filter:  # PyBullet's default: every group, every mask
                for index in [BASE, *body.link_indices]:
                    plant.client.setCollisionFilterGroupMask(body.body_id, index, 1, -1)
            rng = np.random.default_rng(5)
            positions = np.array(plant.description.standing_positions())
            positions += rng.normal(0.0, 0.3, len(positions))
            tilted = np.array([0.1, 0.2, 0.0, 1.0]) / np.linalg.norm([0.1, 0.2, 0.0, 1.0])
            velocities = rng.normal(0.0, 2.0, len(positions))
            plant.set_configuration(np.array([0.3, 0.0, 1.0]), tilted, positions, velocities)
            out = []
            for step in range(800):  # tumbling onto the bricks, legs and arms flailing
                if step % 50 == 0:
                    plant.joint_arrays.torque_command_nm[:] = rng.normal(0.0, 20.0, len(positions))
                plant.step()
                out.append(plant.joint_arrays.position_rad.tobytes())
            assert plant.contacts()
            return b"".join(out)

    assert trajectory(True) == trajectory(False)
