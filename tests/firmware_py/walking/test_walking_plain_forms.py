"""The controller's cheap forms against the plain numpy forms they replace, bit for bit.

:class:`DynamicsFeedforward` (views made once, the split in Python floats, the unloaded foot's
zero J^T F left out) and :meth:`MeasuredState.update` (Python floats) must give exactly the
numbers of the straightforward code kept here, on random configurations, rates, accelerations
and every support.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.estimation.quaternion import rotation_from_quaternion
from firmware_py.model import RobotModel
from firmware_py.walking.config import AnkleConfig
from firmware_py.walking.dynamics import (
    LOCAL_WORLD_ALIGNED,
    DynamicsFeedforward,
    cop_distance_share,
)
from firmware_py.walking.measured import MeasuredState

HALF_FOOT = (0.1, 0.055)


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def plain_feedforward(model: RobotModel, q: np.ndarray, v: np.ndarray, rotation: np.ndarray,
                      base_acc: np.ndarray, joint_acc: np.ndarray, support: int) -> dict:
    """The feed-forward written plainly: new arrays, numpy scalars, both feet subtracted."""
    m, data = model.model, model.model.createData()
    pin.computeJointJacobians(m, data, q)
    pin.updateFramePlacements(m, data)
    ids = [model.sole_frame_id[s] for s in ("right", "left")]
    jac = np.array([pin.getFrameJacobian(m, data, f, LOCAL_WORLD_ALIGNED) for f in ids])
    soles = np.array([data.oMf[f].translation for f in ids])
    a = np.zeros(model.nv)
    a[0:3] = base_acc @ rotation
    a[model.index.v_index] = joint_acc
    tau = pin.rnea(m, data, q, v, a).copy()
    stance = 1 if support == 1 else 0
    other = 1 - stance
    wrench = np.zeros((2, 6))
    wrench[stance] = np.linalg.solve(jac[stance][:, 0:6].T, tau[0:6])
    share = np.zeros(2)
    share[stance] = 1.0
    fz = wrench[stance, 2]
    cop = soles[stance, 0:2] + np.array([-wrench[stance, 4], wrench[stance, 3]]) / fz
    targets = np.zeros((2, 2))
    if support == 2:
        total = wrench[stance].copy()
        pa, pb = soles[stance], soles[other]
        share_b = cop_distance_share(cop, pa, pb)
        share[stance], share[other] = 1.0 - share_b, share_b
        off = cop - (pa[0:2] + share_b * (pb[0:2] - pa[0:2]))
        d = np.clip(off, -np.array(HALF_FOOT), np.array(HALF_FOOT))
        yaw_feet = 0.0
        for side, p in ((stance, pa), (other, pb)):
            targets[side] = p[0:2] + d
            w = share[side] * total[0:3]
            wrench[side] = [w[0], w[1], w[2], d[1] * w[2], -d[0] * w[2],
                            d[0] * w[1] - d[1] * w[0]]
            r = p - pa
            yaw_feet += wrench[side, 5] + r[0] * w[1] - r[1] * w[0]
        wrench[:, 5] += share * (total[5] - yaw_feet)
    else:
        targets[stance], targets[other] = cop, soles[other, 0:2]
    tau -= wrench[0] @ jac[0]
    tau -= wrench[1] @ jac[1]
    return {"tau": tau[model.index.v_index], "wrench": wrench, "share": share, "cop": cop,
            "targets": targets, "jacobians": jac, "soles": soles}


def random_state(rng: np.random.Generator, model: RobotModel) -> tuple:
    posture = np.array(model.description.standing_positions())
    joints = posture + rng.normal(scale=0.2, size=posture.size)
    quaternion = rng.normal(scale=(0.05, 0.05, 0.05, 1.0))
    quaternion /= np.linalg.norm(quaternion)
    pelvis = rng.normal(scale=(0.2, 0.2, 0.05)) + np.array([0.0, 0.0, 0.74])
    return (pelvis, joints,
            rng.normal(scale=0.5, size=posture.size), quaternion, rng.normal(size=3),
            rng.normal(scale=0.3, size=3), rng.normal(size=3), rng.normal(size=posture.size))


@pytest.mark.parametrize("support", [0, 1, 2])
def test_feedforward_is_the_plain_form_bit_for_bit(model: RobotModel, support: int) -> None:
    dyn = DynamicsFeedforward(model, AnkleConfig(), HALF_FOOT)
    rng = np.random.default_rng(20 + support)
    tau = np.zeros(20)
    for _ in range(40):
        pelvis, joints, rates, quat, omega, velocity, base_acc, joint_acc = random_state(rng, model)
        dyn.set_state(pelvis, joints, rates, quat, omega, velocity)
        x, y, z, w = quat
        rotation = rotation_from_quaternion(w, x, y, z, np.zeros((3, 3)))
        v = np.zeros(model.nv)
        v[0:3], v[3:6] = velocity @ rotation, omega @ rotation
        v[model.index.v_index] = rates
        assert np.array_equal(dyn.v, v)
        dyn.compute(base_acc, joint_acc, support, tau)
        plain = plain_feedforward(model, dyn.q.copy(), v, rotation, base_acc, joint_acc, support)
        assert np.array_equal(tau, plain["tau"])
        assert np.array_equal(dyn.wrench, plain["wrench"])
        assert np.array_equal(dyn.force_share, plain["share"])
        assert np.array_equal(dyn.cop_dynamics_in_world, plain["cop"])
        assert np.array_equal(dyn.cop_target_in_world, plain["targets"])
        assert np.array_equal(dyn.jacobians, plain["jacobians"])
        assert np.array_equal(dyn.sole_position, plain["soles"])


def test_feedforward_keeps_no_state_between_supports(model: RobotModel) -> None:
    """A single-support cycle after a double-support one (the other foot's wrench was not
    zero, its J^T F is no longer subtracted) gives what a fresh instance gives."""
    rng = np.random.default_rng(5)
    state = random_state(rng, model)
    warm, fresh = (DynamicsFeedforward(model, AnkleConfig(), HALF_FOOT) for _ in range(2))
    out_warm, out_fresh = np.zeros(20), np.zeros(20)
    for dyn in (warm, fresh):
        dyn.set_state(*state[0:6])
    warm.compute(state[6], state[7], 2, out_warm)
    for side in (0, 1):
        warm.compute(state[6], state[7], side, out_warm)
        fresh.compute(state[6], state[7], side, out_fresh)
        assert np.array_equal(out_warm, out_fresh)
        assert np.array_equal(warm.wrench, fresh.wrench)


def plain_measured(quaternion_wxyz: np.ndarray, gyro: np.ndarray) -> tuple:
    """Quaternion (x, y, z, w), rotation and world rate the plain numpy way."""
    w, x, y, z = (np.float64(c) for c in quaternion_wxyz)
    norm = float(np.sqrt(w * w + x * x + y * y + z * z))
    if norm < 1e-9:
        w, x, y, z, norm = 1.0, 0.0, 0.0, 0.0, 1.0
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    rotation = rotation_from_quaternion(w, x, y, z, np.zeros((3, 3)))
    return np.array([x, y, z, w]), rotation, rotation @ gyro


def test_measured_state_is_the_plain_form_bit_for_bit() -> None:
    rng = np.random.default_rng(9)
    cases = [rng.normal(size=4) for _ in range(200)]
    cases += [np.zeros(4), np.array([-0.0, 0.0, -0.0, 0.0]), np.array([1e300, 0, 0, 1e300]),
              np.array([1e-12, 0, 0, 0]), np.array([1.0, -0.0, 0.0, -0.0])]
    for attitude_source in (False, True):
        for quaternion in cases:
            gyro = rng.normal(size=3)
            forces = rng.normal(scale=200.0, size=2)
            cops = rng.normal(size=(2, 2))
            state = SimpleNamespace(
                sensors=SimpleNamespace(
                    imu=SimpleNamespace(quaternion_wxyz=quaternion, gyro_rad_s=gyro),
                    ft_right=SimpleNamespace(force_n=np.array([0.0, 0.0, forces[0]])),
                    ft_left=SimpleNamespace(force_n=np.array([0.0, 0.0, forces[1]]))),
                estimate=SimpleNamespace(cop_right_in_world_m=cops[0],
                                         cop_left_in_world_m=cops[1]),
                time_ns=int(rng.integers(0, 10**12)))
            source = (SimpleNamespace(pelvis_quaternion_wxyz=quaternion,
                                      pelvis_angular_velocity_rad_s=gyro)
                      if attitude_source else None)
            if attitude_source:
                state.sensors.imu = None  # read from the source only
            measured = MeasuredState(source)
            with np.errstate(over="ignore", invalid="ignore"):
                measured.update(state, 30.0)  # type: ignore[arg-type]
                q, rotation, rate = plain_measured(quaternion, gyro)
            assert np.array_equal(measured.quaternion_xyzw, q, equal_nan=True)
            assert np.array_equal(measured.rotation_pelvis_to_world, rotation, equal_nan=True)
            assert np.array_equal(measured.angular_velocity_in_world_rad_s, rate, equal_nan=True)
            assert np.array_equal(measured.cop_feet_in_world_m, cops)
            assert np.array_equal(measured.foot_force_z_n, forces)
            assert np.array_equal(measured.foot_loaded, forces > 30.0)
            assert measured.time_s == state.time_ns * 1e-9
            assert not math.isnan(measured.time_s)
