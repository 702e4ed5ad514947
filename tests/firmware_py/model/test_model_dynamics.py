"""The firmware's dynamics: RNEA, gravity torques, mass matrix and the motors' armature."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.errors import FirmwareError
from firmware_py.model import RobotModel


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def random_q(model: RobotModel, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = model.neutral_configuration()
    q[0:3] = rng.uniform(-1.0, 1.0, 3)
    quaternion = rng.normal(size=4)
    q[3:7] = quaternion / np.linalg.norm(quaternion)
    model.index.joints_into_q(rng.uniform(-0.5, 0.5, 20), q)
    return q


def potential_energy_j(model: RobotModel, q: np.ndarray) -> float:
    com = np.zeros(3)
    model.update_kinematics(q)
    return model.total_mass_kg * 9.81 * float(model.com_in_world(com)[2])


def test_total_mass(model: RobotModel) -> None:
    assert model.total_mass_kg == pytest.approx(45.0)
    assert model.nq == 27 and model.nv == 26


def test_gravity_torques_are_the_gradient_of_potential_energy(model: RobotModel) -> None:
    q = random_q(model, 1)
    g = model.gravity_torques(q, np.zeros(model.nv))
    eps = 1e-6
    numeric = np.zeros(model.nv)
    for i in range(model.nv):
        step = np.zeros(model.nv)
        step[i] = eps
        numeric[i] = (
            potential_energy_j(model, pin.integrate(model.model, q, step))
            - potential_energy_j(model, pin.integrate(model.model, q, -step))
        ) / (2 * eps)
    assert np.allclose(g, numeric, atol=1e-6)
    # Standing still needs the weight from outside: the base force is m g upward.
    assert np.linalg.norm(g[0:3]) == pytest.approx(model.total_mass_kg * 9.81)


def test_rnea_is_mass_matrix_times_acceleration_plus_nonlinear_effects(model: RobotModel) -> None:
    rng = np.random.default_rng(2)
    q = random_q(model, 2)
    v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
    tau = model.inverse_dynamics(q, v, a, np.zeros(model.nv))
    mass = model.mass_matrix(q, np.zeros((model.nv, model.nv)))
    h = model.nonlinear_effects(q, v, np.zeros(model.nv))
    assert np.allclose(tau, mass @ a + h, atol=1e-9)
    assert np.allclose(mass, mass.T) and np.all(np.linalg.eigvalsh(mass) > 0)
    zero = np.zeros(model.nv)
    assert np.allclose(
        model.inverse_dynamics(q, zero, zero, np.zeros(model.nv)),
        model.gravity_torques(q, np.zeros(model.nv)),
    )
    # Forward dynamics undoes inverse dynamics.
    assert np.allclose(pin.aba(model.model, model.data, q, v, tau), a, atol=1e-8)


def test_armature_is_the_reflected_rotor_inertia_on_the_diagonal(model: RobotModel) -> None:
    plain = RobotModel(model.description, include_armature=False)
    q = random_q(model, 3)
    difference = model.mass_matrix(q, np.zeros((model.nv, model.nv))) - plain.mass_matrix(
        q, np.zeros((model.nv, model.nv))
    )
    expected = np.zeros(model.nv)
    for joint, index in zip(model.description.actuated_joints, model.index.v_index, strict=True):
        assert joint.motor is not None
        expected[index] = joint.motor.model.gear_ratio**2 * joint.motor.model.rotor_inertia_kgm2
    assert np.allclose(difference, np.diag(expected), atol=1e-12)
    knee = model.index.v_index[model.description.joint_names.index("right_knee")]
    assert expected[knee] == pytest.approx(0.7558, abs=1e-4)


def test_unknown_frame_is_named() -> None:
    with pytest.raises(FirmwareError, match="no frame 'right_hand'"):
        RobotModel().frame_id("right_hand")


def test_package_boundaries() -> None:
    """firmware_py.model never pulls in PyBullet or sim_bus; sim_bus.plant never firmware_py."""
    for package, forbidden in (
        ("firmware_py.model", ("pybullet", "sim_bus")),
        ("sim_bus.plant", ("firmware_py",)),
    ):
        code = (
            f"import sys, {package}; "
            f"print(sorted(m for m in sys.modules if m.split('.')[0] in {forbidden!r}))"
        )
        result = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        )
        assert result.stdout.strip().splitlines()[-1] == "[]", package
