"""The joint loop: PD + feed-forward, torque constants, current limits."""

from __future__ import annotations

import numpy as np
import pytest

from firmware_py.errors import FirmwareError
from firmware_py.walking.config import JointGains, JointLoopConfig
from firmware_py.walking.joint import JointLoop, motor_current_limits_a, torque_constants_nm_per_a
from protocol import tables
from protocol.robot import load_robot_description


@pytest.fixture(scope="module")
def loop() -> JointLoop:
    return JointLoop(load_robot_description(), JointLoopConfig(current_limit_scale=1.0))


def test_torque_constants_and_limits_come_from_the_control_tables() -> None:
    d = load_robot_description()
    kt = torque_constants_nm_per_a(d)
    limits = motor_current_limits_a(d)
    knee = d.joint_names.index("right_knee")
    roll = d.joint_names.index("left_hip_roll")
    elbow = d.joint_names.index("left_elbow")
    assert kt[knee] == tables.model("H54-200-S500-R").torque_constant() == 4.81
    assert limits[knee] == pytest.approx(620 * 0.01611328125)  # Torque Limit initial 620
    assert limits[roll] == pytest.approx(341 * 0.01611328125)  # documented assumed 341
    assert limits[elbow] == pytest.approx(300 * 0.0040283203125)
    assert np.allclose(motor_current_limits_a(d, 2.0), 2.0 * limits)


def test_pd_plus_feedforward_divided_by_the_torque_constant(loop: JointLoop) -> None:
    n = loop.kp.shape[0]
    ref, q = np.full(n, 0.01), np.zeros(n)
    vel_ref, vel = np.zeros(n), np.full(n, 0.1)
    ff = np.full(n, 0.5)
    out = np.zeros(n)
    loop.compute(ref, vel_ref, ff, q, vel, out)
    expected = (loop.kp * 0.01 - loop.kd * 0.1 + 0.5) / loop.torque_constant_nm_per_a
    expected = np.clip(expected, -loop.current_limit_a, loop.current_limit_a)
    assert np.allclose(out, expected)
    assert np.allclose(loop.torque_nm, expected * loop.torque_constant_nm_per_a)
    back = np.zeros(n)
    assert np.allclose(loop.currents_to_torques(out, back), loop.torque_nm)


def test_currents_are_clamped_to_the_motor_limits(loop: JointLoop) -> None:
    n = loop.kp.shape[0]
    out = np.zeros(n)
    loop.compute(np.zeros(n), np.zeros(n), np.full(n, 1e4), np.zeros(n), np.zeros(n), out)
    assert np.allclose(out, loop.current_limit_a)
    loop.compute(np.zeros(n), np.zeros(n), np.full(n, -1e4), np.zeros(n), np.zeros(n), out)
    assert np.allclose(out, -loop.current_limit_a)


def test_gains_follow_the_motor_model_and_a_missing_model_is_named() -> None:
    d = load_robot_description()
    loop = JointLoop(d, JointLoopConfig())
    knee, elbow = d.joint_names.index("right_knee"), d.joint_names.index("right_elbow")
    assert loop.kp[knee] > 10 * loop.kp[elbow]
    config = JointLoopConfig(gains=(JointGains("H54-200-S500-R", 1.0, 0.1),))
    with pytest.raises(FirmwareError, match="H54-100-S500-R"):
        JointLoop(d, config)
