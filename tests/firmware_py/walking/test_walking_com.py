"""CoP loop and CoM integrator; pelvis placement by the model CoM offset."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.lip.dynamics import LipState, step_lip
from firmware_py.model import RobotModel
from firmware_py.walking.com import ComIntegrator, PelvisPlacement, effective_cop
from firmware_py.walking.config import ComConfig

OMEGA = math.sqrt(9.8 / 0.65)


def test_effective_cop_moves_against_the_measured_error_and_clamps() -> None:
    assert effective_cop((0.1, 0.0), (0.1, 0.0), OMEGA, 5.0, 0.05) == (0.1, 0.0)
    x, y = effective_cop((0.0, 0.0), (0.02, -0.01), OMEGA, 5.0, 0.05)
    assert x == pytest.approx(-5.0 * 0.02 / OMEGA**2) and y == pytest.approx(5.0 * 0.01 / OMEGA**2)
    x, _ = effective_cop((0.0, 0.0), (1.0, 0.0), OMEGA, 5.0, 0.05)
    assert x == pytest.approx(-5.0 * 0.05 / OMEGA**2)


def test_without_anchoring_the_reference_is_the_exact_lip() -> None:
    config = ComConfig(cop_gain=0.0, anchor_time_s=0.0, anchor_velocity_time_s=0.0)
    integrator = ComIntegrator(config, OMEGA, 45.0)
    integrator.reset(np.array([0.01, 0.02, 0.7]), np.array([0.1, -0.05, 0.0]), 0.7)
    lip = LipState((0.01, 0.02), (0.01 + 0.1 / OMEGA, 0.02 - 0.05 / OMEGA))
    for _ in range(40):
        integrator.step((0.05, 0.0), (0.0, 0.0), np.zeros(3), np.zeros(3), 0.7, 0.005)
        lip = step_lip(lip, (0.05, 0.0), (0.0, 0.0), 0.005, OMEGA, 45.0)
    assert integrator.position[0:2] == pytest.approx(lip.com_in_world, abs=1e-12)
    assert integrator.velocity[0:2] == pytest.approx(lip.com_velocity_in_world(OMEGA), abs=1e-12)
    assert integrator.position[2] == 0.7 and integrator.velocity[2] == 0.0


def test_anchoring_pulls_the_reference_to_the_estimate() -> None:
    integrator = ComIntegrator(ComConfig(anchor_time_s=0.05, anchor_velocity_time_s=0.05),
                               OMEGA, 45.0)
    integrator.reset(np.zeros(3), np.zeros(3), 0.7)
    measured = np.array([0.03, -0.02, 0.7])
    for _ in range(200):
        # The CoP under the reference CoM keeps it at rest; the estimate sits elsewhere.
        cop = (float(integrator.position[0]), float(integrator.position[1]))
        integrator.step(cop, cop, measured, np.zeros(3), 0.7, 0.005)
    assert integrator.position[0:2] == pytest.approx(measured[0:2], abs=1e-4)


def test_cop_loop_accelerates_the_reference_away_from_a_measured_cop_ahead() -> None:
    integrator = ComIntegrator(ComConfig(cop_gain=5.0, anchor_time_s=0.0,
                                         anchor_velocity_time_s=0.0), OMEGA, 45.0)
    integrator.reset(np.zeros(3), np.zeros(3), 0.7)
    integrator.step((0.0, 0.0), (0.02, 0.0), np.zeros(3), np.zeros(3), 0.7, 0.005)
    assert integrator.acceleration[0] == pytest.approx(5.0 * 0.02)
    assert integrator.velocity[0] > 0.0
    integrator.add_acceleration(np.array([-0.1, 0.2, 0.0]), 0.005)
    assert integrator.acceleration[0] == pytest.approx(0.0) and integrator.acceleration[1] == 0.2


def test_pelvis_placement_converges_to_the_com_reference() -> None:
    model = RobotModel()
    placement = PelvisPlacement(model)
    posture = np.array(model.description.standing_positions())
    target = np.array([0.2, -0.03, 0.7])
    pelvis = np.zeros(3)
    upright = np.array([0.0, 0.0, 0.0, 1.0])
    for _ in range(3):
        placement.place(target, pelvis)
        placement.update_offset(pelvis, upright, posture)
    q = model.neutral_configuration()
    q[0:3] = pelvis
    model.index.joints_into_q(posture, q)
    com = pin.centerOfMass(model.model, model.model.createData(), q)
    assert np.allclose(com, target, atol=1e-12)
