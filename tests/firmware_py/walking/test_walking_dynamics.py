"""Dynamics feed-forward: gravity on both feet, single-support wrench, the split, ankle feedback."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.model import RobotModel
from firmware_py.walking.config import AnkleConfig
from firmware_py.walking.dynamics import DynamicsFeedforward, cop_distance_share, solve_into

UPRIGHT = np.array([0.0, 0.0, 0.0, 1.0])


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def standing(model: RobotModel, ankle: AnkleConfig | None = None) -> DynamicsFeedforward:
    dyn = DynamicsFeedforward(model, ankle or AnkleConfig(), (0.1, 0.055))
    posture = np.array(model.description.standing_positions())
    dyn.set_state(np.array([0.3, 0.1, 0.74]), posture, np.zeros(20), UPRIGHT, np.zeros(3),
                  np.zeros(3))
    return dyn


def test_standing_still_the_feet_carry_the_weight_at_the_com(model: RobotModel) -> None:
    dyn = standing(model)
    tau = np.zeros(20)
    dyn.compute(np.zeros(3), np.zeros(20), 2, tau)
    weight = model.total_mass_kg * 9.81
    assert dyn.wrench[:, 2].sum() == pytest.approx(weight, rel=1e-9)
    com = pin.centerOfMass(model.model, model.model.createData(), dyn.q)
    assert np.allclose(dyn.cop_dynamics_in_world, com[0:2], atol=1e-9)
    # The static balance of the whole robot: gravity torques minus J^T F are the joint torques.
    g = pin.computeGeneralizedGravity(model.model, model.data, dyn.q)
    jt_f = dyn.wrench[0] @ dyn.jacobians[0] + dyn.wrench[1] @ dyn.jacobians[1]
    assert np.allclose((g - jt_f)[0:6], 0.0, atol=1e-6)
    assert np.allclose(model.index.joints_from_v(g - jt_f, np.zeros(20)), tau, atol=1e-9)
    assert dyn.force_share == pytest.approx([0.5, 0.5], abs=0.02)


def test_single_support_wrench_balances_the_base_exactly(model: RobotModel) -> None:
    dyn = standing(model)
    tau = np.zeros(20)
    acceleration = np.array([0.8, -0.3, 0.0])
    dyn.compute(acceleration, np.zeros(20), 1, tau)
    assert np.all(dyn.wrench[0] == 0.0)
    residual = dyn.tau[0:6]  # RNEA minus J^T F, base rows
    assert np.allclose(residual, 0.0, atol=1e-6)
    # A forward CoM acceleration needs a CoP behind the CoM: x_cop ~ x_com - z a / g.
    com = pin.centerOfMass(model.model, model.model.createData(), dyn.q)
    expected = com[0] - (com[2] - dyn.sole_position[1, 2]) * 0.8 / 9.81
    assert dyn.cop_dynamics_in_world[0] == pytest.approx(expected, abs=3e-3)
    assert dyn.wrench[1, 0] == pytest.approx(model.total_mass_kg * 0.8, rel=1e-6)


def test_double_support_split_follows_the_cop_between_the_feet(model: RobotModel) -> None:
    dyn = standing(model)
    tau = np.zeros(20)
    dyn.compute(np.array([0.0, 2.0, 0.0]), np.zeros(20), 2, tau)  # the CoP moves right
    right, left = dyn.force_share
    assert right > 0.7 and right + left == pytest.approx(1.0)
    share = cop_distance_share(dyn.cop_dynamics_in_world, dyn.sole_position[0],
                               dyn.sole_position[1])
    assert left == pytest.approx(share)
    total = dyn.wrench[0, 0:3] + dyn.wrench[1, 0:3]
    assert total[2] == pytest.approx(model.total_mass_kg * 9.81, rel=1e-9)
    for side in (0, 1):
        offset = dyn.cop_target_in_world[side] - dyn.sole_position[side, 0:2]
        assert np.all(np.abs(offset) <= [0.1 + 1e-12, 0.055 + 1e-12])


def test_cop_distance_share_is_clamped_and_safe() -> None:
    a, b = np.array([0.0, -0.08]), np.array([0.15, 0.08])
    assert cop_distance_share(a, a, b) == 0.0 and cop_distance_share(b, a, b) == 1.0
    assert cop_distance_share(np.array([1.0, 1.0]), a, b) == 1.0
    assert cop_distance_share(a, a, a) == 0.5


def test_ankle_feedback_adds_pitch_and_roll_torque_against_the_cop_error(model) -> None:
    dyn = standing(model, AnkleConfig(cop_gain=0.5, cop_error_limit_m=0.04, min_force_n=50.0))
    tau = np.zeros(20)
    dyn.compute(np.zeros(3), np.zeros(20), 2, tau)
    before = tau.copy()
    measured = dyn.cop_target_in_world.copy()
    measured[0] += (-0.01, 0.02)  # right foot: CoP behind and to the left of its target
    dyn.ankle_cop_feedback(measured, np.array([True, False]), tau)
    fz = dyn.wrench[0, 2]
    pitch, roll = dyn.ankle_pitch_index[0], dyn.ankle_roll_index[0]
    assert tau[pitch] - before[pitch] == pytest.approx(0.5 * fz * 0.01, rel=1e-6)
    assert tau[roll] - before[roll] == pytest.approx(0.5 * fz * 0.02, rel=1e-6)
    others = np.delete(np.arange(20), [pitch, roll])
    assert np.array_equal(tau[others], before[others])  # the unloaded left foot: nothing


def test_solve_into_is_numpy_solve_and_raises_on_a_singular_system() -> None:
    rng = np.random.default_rng(3)
    out = np.empty(6)
    for _ in range(20):
        a, b = rng.normal(size=(6, 6)), rng.normal(size=6)
        solve_into(a, b, out)
        assert np.array_equal(out, np.linalg.solve(a, b))  # the same LAPACK call
    singular = np.ones((6, 6))
    with pytest.raises(np.linalg.LinAlgError):
        solve_into(singular, np.ones(6), out)
