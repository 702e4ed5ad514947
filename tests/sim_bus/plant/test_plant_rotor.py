"""The rotor momentum correction: the lumped rotors' fake angular momentum, given back."""

from __future__ import annotations

import math

import numpy as np
import pybullet
import pytest

from sim_bus.plant import Plant, PlantConfig
from sim_bus.plant.rotor import lumped_momentum_in_world


def test_lumped_momentum_known_answer() -> None:
    half = math.sqrt(0.5)
    quarter_turn_z = (0.0, 0.0, half, half)
    quaternions = np.array([(0.0, 0.0, 0.0, 1.0), quarter_turn_z])
    omegas = np.array([[2.0, 5.0, 0.0], [0.0, 3.0, 7.0]])  # world
    axes_local = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])  # the second: world y
    inertias = np.array([0.5, 0.25])
    h = lumped_momentum_in_world(quaternions, omegas, axes_local, inertias)
    # 0.5 * 2 about x, 0.25 * 3 about y; the other rates are off the axes.
    assert h == pytest.approx([1.0, 0.75, 0.0])


def test_the_axes_turn_as_the_rotation_matrix_says() -> None:
    rng = np.random.default_rng(3)
    quaternions = rng.normal(size=(6, 4))
    quaternions /= np.linalg.norm(quaternions, axis=1, keepdims=True)
    omegas, axes = rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    inertias = rng.uniform(0.1, 3.0, size=6)
    expected = np.zeros(3)
    for q, omega, axis, inertia in zip(quaternions, omegas, axes, inertias, strict=True):
        a = np.reshape(pybullet.getMatrixFromQuaternion(q.tolist()), (3, 3)) @ axis
        expected += inertia * float(omega @ a) * a
    assert lumped_momentum_in_world(quaternions, omegas, axes, inertias) == pytest.approx(
        expected, abs=1e-12)


def body_angular_momentum(plant: Plant) -> np.ndarray:
    """The multibody's angular momentum about the world origin [N m s], with the inertias
    PyBullet integrates (the driven links' include the lumped rotors)."""
    body, cid = plant.body, plant.body.client_id
    total = np.zeros(3)
    position, orientation = pybullet.getBasePositionAndOrientation(body.body_id,
                                                                    physicsClientId=cid)
    velocity, omega = pybullet.getBaseVelocity(body.body_id, physicsClientId=cid)
    frames = [(position, orientation, velocity, omega)]
    for s in pybullet.getLinkStates(body.body_id, body.link_indices, computeLinkVelocity=1,
                                    physicsClientId=cid):
        frames.append((s[0], s[1], s[6], s[7]))
    for index, (p, q, v, w) in enumerate(frames):
        mass, diagonal = pybullet.getDynamicsInfo(body.body_id, index - 1,
                                                  physicsClientId=cid)[0:3:2]
        r = np.reshape(pybullet.getMatrixFromQuaternion(q), (3, 3))
        inertia = r @ np.diag(diagonal) @ r.T
        total += mass * np.cross(p, v) + inertia @ np.asarray(w)
    return total


def swing_in_the_air(correction: bool) -> tuple[Plant, np.ndarray]:
    """The robot lifted in zero gravity, one hip pitch driven for 0.1 s; the plant and its
    body's angular momentum less the rotors' lumped part [N m s]."""
    plant = Plant(config=PlantConfig(gravity_m_s2=0.0, joint_friction=False,
                                     rotor_momentum_correction=correction))
    plant.set_configuration(np.array([0.0, 0.0, 2.0]), np.array([0.0, 0.0, 0.0, 1.0]),
                            np.array(plant.description.standing_positions()))
    hip = plant.joint("right_hip_pitch")
    for _ in range(100):
        hip.apply_torque(20.0)
        plant.step()
    rotor = plant.rotor_correction
    fake = rotor.momentum_in_world if rotor is not None else _fake_momentum(plant)
    return plant, body_angular_momentum(plant) - fake


def _fake_momentum(plant: Plant) -> np.ndarray:
    from sim_bus.plant.rotor import RotorMomentumCorrection

    return RotorMomentumCorrection(plant.body, plant.description, 0.001).momentum_in_world


def test_without_the_correction_the_links_carry_the_rotors_reaction() -> None:
    plant, links_only = swing_in_the_air(False)
    with plant:
        assert plant.rotor_correction is None  # off by default
        # Bullet conserves its own (lumped) momentum: the links alone carry minus the fake one.
        assert abs(links_only[1]) > 0.5


def test_with_the_correction_the_links_momentum_stays_as_without_rotors() -> None:
    plant, links_only = swing_in_the_air(True)
    with plant:
        hip = plant.joint("right_hip_pitch")
        assert hip.velocity() > 1.0  # it did swing
        # What is left is the correction's one-step lag (0.014 N m s of the 1.4 the rotors
        # gained): under 2 % of the reaction the links carry without it (1.8 N m s).
        assert np.linalg.norm(links_only) < 0.03


def test_a_teleport_is_no_motion_to_give_back() -> None:
    with Plant(config=PlantConfig(gravity_m_s2=0.0, rotor_momentum_correction=True)) as plant:
        q = np.array(plant.description.standing_positions())
        plant.set_configuration(np.array([0.0, 0.0, 2.0]), np.array([0.0, 0.0, 0.0, 1.0]), q,
                                np.full(len(q), 3.0))
        assert not np.any(plant.rotor_correction.torque_in_world_nm)
        plant.set_configuration(np.array([0.0, 0.0, 2.0]), np.array([0.0, 0.0, 0.0, 1.0]), q)
        plant.step()
        assert np.linalg.norm(plant.rotor_correction.torque_in_world_nm) < 1e-6
