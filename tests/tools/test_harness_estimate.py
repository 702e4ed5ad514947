"""The harness's ground-truth estimate: F/T CoP, DCM, momentum push detection; the plant model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.model import RobotModel
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.walking import StandingController
from tools.harness.estimate import GroundTruthEstimator
from tools.harness.loop import HarnessConfig, make_plant
from tools.harness.plant_model import plant_matched_model


def test_cop_dcm_and_a_push_from_the_plant_while_standing() -> None:
    config = HarnessConfig(seed=2)
    with make_plant(config) as plant:
        model = plant_matched_model(plant.description)
        controller = StandingController(config.walking, model)
        estimator = GroundTruthEstimator(plant, config.walking.omega)
        state, command = RobotState.create(), JointCommand.create(20)
        torque = np.zeros(20)
        push_cycles, detected, forces = range(101, 120), [], []
        for n in range(200):
            state.cycle, state.time_ns = n, n * 5_000_000
            estimator.update(state)
            if n == 100:
                cop = plant.contact_cop_in_world()
                assert np.allclose(state.estimate.cop_measured_in_world_m, cop[0:2], atol=5e-3)
                com = plant.com_in_world()
                assert np.allclose(state.estimate.com_position_in_world_m, com)
                assert np.allclose(state.estimate.dcm_in_world_m, com[0:2], atol=2e-3)
                assert state.estimate.push_count == 0
                plant.push((60.0, 0.0, 0.0), 0.1)
            if n in push_cycles:
                forces.append(estimator.external_force_n[0])
                detected.append(state.estimate.replan_requested)
            state.estimate.replan_requested = False
            controller.compute(state, command, 0.005)
            controller.joint_loop.currents_to_torques(command.goal_current_a, torque)
            for joint, value in zip(plant.joints, torque, strict=True):
                joint.apply_torque(float(value))
            for _ in range(5):
                plant.step()
    assert np.median(forces) == pytest.approx(60.0, abs=3.0)
    assert not any(detected[:5]) and all(detected[6:])  # confirmed after 6 cycles, then each
    assert state.estimate.push_count >= 10


def test_plant_matched_model_lumps_the_rotor_inertia_into_the_driven_bodies() -> None:
    firmware = RobotModel()
    matched = plant_matched_model(firmware.description)
    assert np.all(matched.model.armature == 0.0)
    assert matched.total_mass_kg == pytest.approx(firmware.total_mass_kg)
    knee = firmware.description.joint("right_knee")
    joint_id = matched.model.getJointId("right_knee")
    added = matched.model.inertias[joint_id].inertia - firmware.model.inertias[joint_id].inertia
    expected = knee.motor.model.reflected_inertia_kgm2
    assert added[1, 1] == pytest.approx(expected) and abs(added).sum() == pytest.approx(expected)
    # The knee now drives its own rotor and, lumped in the link below, the ankle pitch rotor;
    # and the hip pitch carries both as well (the plant's coupling the armature does not have).
    plain = RobotModel(include_armature=False)
    q = firmware.neutral_configuration()
    m_plain = pin.crba(plain.model, plain.data, q).copy()
    m_matched = pin.crba(matched.model, matched.data, q).copy()
    m_plain = np.triu(m_plain) + np.triu(m_plain, 1).T
    m_matched = np.triu(m_matched) + np.triu(m_matched, 1).T
    ankle = firmware.description.joint("right_ankle_pitch").motor.model.reflected_inertia_kgm2
    v_knee = firmware.model.joints[joint_id].idx_v
    v_hip = firmware.model.joints[firmware.model.getJointId("right_hip_pitch")].idx_v
    assert m_matched[v_knee, v_knee] - m_plain[v_knee, v_knee] == pytest.approx(expected + ankle)
    assert m_matched[v_hip, v_knee] - m_plain[v_hip, v_knee] == pytest.approx(expected + ankle)
