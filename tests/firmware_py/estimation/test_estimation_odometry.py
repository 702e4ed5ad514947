"""Leg odometry on synthetic motions of the pinocchio model: placement, support switches."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.estimation.config import ContactConfig, OdometryConfig
from firmware_py.estimation.contact import LEFT, RIGHT, FootContacts
from firmware_py.estimation.odometry import LegOdometry
from firmware_py.model import RobotModel


@pytest.fixture(scope="module")
def models() -> tuple[RobotModel, RobotModel]:
    """One model for the odometry, one for the truth."""
    return RobotModel(), RobotModel()


class Truth:
    """A robot whose stance foot never moves: the base is placed from the stance sole."""

    def __init__(self, model: RobotModel) -> None:
        self.model = model
        self.joints = np.array(model.description.standing_positions())
        self.quaternion_wxyz = np.array([1.0, 0.0, 0.0, 0.0])
        self.base = np.zeros(3)
        self.names = model.description.joint_names

    def set_joint(self, name: str, angle: float) -> None:
        self.joints[self.names.index(name)] = angle

    def q(self, base: np.ndarray) -> np.ndarray:
        q = self.model.neutral_configuration()
        q[0:3] = base
        w, x, y, z = self.quaternion_wxyz
        q[3:7] = (x, y, z, w)
        self.model.index.joints_into_q(self.joints, q)
        return q

    def sole(self, side: str, base: np.ndarray | None = None) -> np.ndarray:
        self.model.update_kinematics(self.q(self.base if base is None else base))
        return self.model.data.oMf[self.model.sole_frame_id[side]].translation.copy()

    def place_on(self, side: str, sole_in_world: np.ndarray) -> None:
        """Move the base so that the sole of ``side`` is at ``sole_in_world``."""
        self.base = sole_in_world - self.sole(side, np.zeros(3))


def update(odometry: LegOdometry, truth: Truth, contacts: FootContacts) -> None:
    odometry.update(truth.joints, np.zeros(len(truth.joints)), truth.quaternion_wxyz,
                    np.zeros(3), contacts)  # fmt: skip


def test_first_update_stands_both_soles_on_the_ground_around_the_midpoint(models) -> None:
    model, truth_model = models
    config = OdometryConfig(initial_feet_midpoint_xy_m=(1.0, -2.0), ground_height_m=0.1)
    odometry = LegOdometry(model, config)
    truth = Truth(truth_model)
    contacts = FootContacts(ContactConfig())
    contacts.update(220.0, 220.0)
    update(odometry, truth, contacts)
    soles = odometry.sole_in_world_m
    assert np.allclose(soles[:, 2], 0.1, atol=1e-12)
    assert np.allclose(soles[:, :2].mean(axis=0), [1.0, -2.0], atol=1e-12)
    assert np.allclose(odometry.anchor_in_world_m, soles)
    # The pelvis stands 0.7413 m above the soles in the standing posture (strider.toml).
    assert odometry.base_position_in_world_m[2] - 0.1 == pytest.approx(0.7413, abs=5e-4)
    assert np.allclose(odometry.q[0:3], odometry.base_position_in_world_m)
    # The kinematic CoM is pinocchio's CoM of the estimated configuration.
    model.update_kinematics(odometry.q)
    assert np.allclose(odometry.com_in_world_m, model.data.com[0])


def test_walks_two_steps_through_support_switches(models) -> None:
    """Double support, right swing, right touch-down somewhere new, left swing: the base
    follows the truth and the landed foot's anchor is where it truly landed."""
    model, truth_model = models
    odometry = LegOdometry(model, OdometryConfig())
    truth = Truth(truth_model)
    contacts = FootContacts(ContactConfig(lift_off_cycles=1))  # lift-offs at once
    contacts.update(220.0, 220.0)
    update(odometry, truth, contacts)
    truth.place_on("left", odometry.anchor_in_world_m[LEFT])
    assert np.allclose(odometry.base_position_in_world_m, truth.base, atol=1e-12)
    left_sole = truth.sole("left")

    # Right swing: the right leg folds, the stance leg leans, the pelvis tilts and yaws.
    contacts.update(440.0, 0.0)
    assert contacts.lifted_off[RIGHT]
    truth.quaternion_wxyz[:] = pin.Quaternion(pin.rpy.rpyToMatrix(0.03, -0.05, 0.1)).coeffs()[
        [3, 0, 1, 2]
    ]
    for name, angle in [("right_hip_pitch", -0.6), ("right_knee", 1.0), ("left_ankle_pitch", -0.3),
                        ("left_hip_roll", 0.05), ("left_ankle_roll", -0.05)]:  # fmt: skip
        truth.set_joint(name, angle)
    truth.place_on("left", left_sole)
    update(odometry, truth, contacts)
    assert np.allclose(odometry.base_position_in_world_m, truth.base, atol=1e-12)
    assert np.allclose(odometry.sole_in_world_m[RIGHT], truth.sole("right"), atol=1e-12)

    # Right touch-down where the swing put it: latched from the estimate, which is the truth.
    truth.set_joint("right_hip_pitch", -0.45)
    truth.set_joint("right_knee", 0.55)
    truth.place_on("left", left_sole)
    landed = truth.sole("right")
    contacts.update(300.0, 140.0)
    assert contacts.touched_down[RIGHT]
    update(odometry, truth, contacts)
    assert np.allclose(odometry.anchor_in_world_m[RIGHT], landed, atol=1e-12)

    # Left swing: now the right foot carries the base.
    contacts.update(0.0, 440.0)
    for name, angle in [("left_hip_pitch", -0.7), ("left_knee", 1.1), ("right_ankle_pitch", 0.1)]:
        truth.set_joint(name, angle)
    truth.place_on("right", landed)
    update(odometry, truth, contacts)
    assert np.allclose(odometry.base_position_in_world_m, truth.base, atol=1e-12)
    assert np.allclose(odometry.sole_in_world_m[LEFT], truth.sole("left"), atol=1e-12)
    assert np.linalg.norm(odometry.sole_in_world_m[LEFT] - left_sole) > 0.01  # it did move


def test_double_support_weights_the_feet_by_force_and_keeps_those_shares_without_contact(
    models,
) -> None:
    model, truth_model = models
    odometry = LegOdometry(model, OdometryConfig())
    truth = Truth(truth_model)
    contacts = FootContacts(ContactConfig(on_force_n=50.0, off_force_n=25.0, lift_off_cycles=1))
    contacts.update(220.0, 220.0)
    update(odometry, truth, contacts)
    base = odometry.base_position_in_world_m.copy()
    odometry.anchor_in_world_m[LEFT, 0] += 0.01  # the left foot's anchor 1 cm ahead
    contacts.update(325.0, 125.0)  # weights 300 : 100
    update(odometry, truth, contacts)
    assert odometry.base_position_in_world_m[0] - base[0] == pytest.approx(0.0075, abs=1e-12)
    # In the air (a bounce): the feet that stood last, with their shares 3 : 1, still carry
    # the base; the left knee bends, which moves the base relative to the left sole only.
    anchors = odometry.anchor_in_world_m.copy()
    contacts.update(0.0, 0.0)
    truth.set_joint("left_knee", 1.0)
    update(odometry, truth, contacts)
    relative = odometry.sole_in_world_m - odometry.base_position_in_world_m
    expected = 0.75 * (anchors[LEFT] - relative[LEFT]) + 0.25 * (anchors[RIGHT] - relative[RIGHT])
    assert np.allclose(odometry.base_position_in_world_m, expected, atol=1e-12)
    assert np.allclose(odometry.anchor_in_world_m, anchors)  # no foot's anchor moved
    assert abs(odometry.base_position_in_world_m[2] - base[2]) > 0.01  # the knee did lower it


def test_the_base_is_held_in_the_air_before_any_foot_has_stood(models) -> None:
    model, truth_model = models
    odometry = LegOdometry(model, OdometryConfig())
    truth = Truth(truth_model)
    contacts = FootContacts(ContactConfig(lift_off_cycles=1))
    update(odometry, truth, contacts)  # started in the air: the soles put on the ground
    base = odometry.base_position_in_world_m.copy()
    truth.set_joint("left_knee", 1.0)
    update(odometry, truth, contacts)
    assert np.array_equal(odometry.base_position_in_world_m, base)


def test_a_landing_bounce_that_unloads_both_feet_keeps_the_base_on_the_stance_foot(
    models,
) -> None:
    """Left stance, the right foot lands and bounces: both F/T read nothing for three cycles
    while the body moves on over the left sole; the base follows it, so the right foot's
    second touchdown latches its anchor where it truly is (a held base put it back by the
    distance the body moved)."""
    model, truth_model = models
    odometry = LegOdometry(model, OdometryConfig())
    truth = Truth(truth_model)
    contacts = FootContacts(ContactConfig(lift_off_cycles=1))
    contacts.update(220.0, 220.0)
    update(odometry, truth, contacts)
    truth.place_on("left", odometry.anchor_in_world_m[LEFT])
    left_sole = truth.sole("left")
    contacts.update(440.0, 0.0)  # right swing
    truth.set_joint("right_hip_pitch", -0.45)
    truth.set_joint("right_knee", 0.55)
    truth.place_on("left", left_sole)
    update(odometry, truth, contacts)
    contacts.update(300.0, 140.0)  # right touchdown
    update(odometry, truth, contacts)
    for pitch in (-0.05, -0.1, -0.15):  # the bounce: the body leans on over the left ankle
        contacts.update(0.0, 0.0)
        truth.set_joint("left_ankle_pitch", pitch)
        truth.place_on("left", left_sole)
        update(odometry, truth, contacts)
        assert np.allclose(odometry.base_position_in_world_m, truth.base, atol=1e-12)
    contacts.update(300.0, 140.0)
    update(odometry, truth, contacts)
    assert contacts.touched_down[LEFT] and contacts.touched_down[RIGHT]
    assert np.allclose(odometry.anchor_in_world_m[RIGHT], truth.sole("right"), atol=1e-12)
    assert np.allclose(odometry.anchor_in_world_m[LEFT], left_sole, atol=1e-12)


def test_relative_rates_are_the_kinematic_derivatives(models) -> None:
    """vcom with the base origin held + the origin's velocity = pinocchio's vcom; the rate of
    (CoM - IMU) is the finite difference along the motion."""
    model, truth_model = models
    rng = np.random.default_rng(4)
    odometry = LegOdometry(model, OdometryConfig())
    truth = Truth(truth_model)
    truth.joints += rng.uniform(-0.2, 0.2, truth.joints.shape)
    truth.quaternion_wxyz[:] = pin.Quaternion(pin.rpy.rpyToMatrix(0.1, -0.2, 0.3)).coeffs()[
        [3, 0, 1, 2]
    ]
    rates = rng.uniform(-1.0, 1.0, truth.joints.shape)
    omega_pelvis, v_base_local = rng.uniform(-0.5, 0.5, 3), rng.uniform(-0.5, 0.5, 3)
    contacts = FootContacts(ContactConfig())
    odometry.update(truth.joints, rates, truth.quaternion_wxyz, omega_pelvis, contacts)
    q = truth.q(np.zeros(3))
    v = np.zeros(model.nv)
    v[0:3], v[3:6] = v_base_local, omega_pelvis
    truth_model.index.joints_into_v(rates, v)
    pin.centerOfMass(truth_model.model, truth_model.data, q, v, False)
    rotation = pin.Quaternion(q[3:7]).toRotationMatrix()
    assert np.allclose(
        odometry.com_velocity_relative_m_s + rotation @ v_base_local,
        truth_model.data.vcom[0],
        atol=1e-12,
    )

    def com_minus_imu(q_at: np.ndarray) -> np.ndarray:
        truth_model.update_kinematics(q_at)
        return truth_model.data.com[0] - truth_model.data.oMf[truth_model.imu_frame_id].translation

    h = 1e-6
    numeric = (
        com_minus_imu(pin.integrate(truth_model.model, q, v * h))
        - com_minus_imu(pin.integrate(truth_model.model, q, -v * h))
    ) / (2 * h)
    assert np.allclose(odometry.com_minus_imu_rate_m_s, numeric, atol=1e-7)


def test_a_barely_loaded_foot_that_skids_does_not_move_the_base_when_it_takes_the_weight(
    models,
) -> None:
    """Double support, the right foot barely loaded skids 5 mm (a landing): its anchor follows
    the kinematics from the loaded left foot, so when the weight moves over to it the base
    stays on the truth (with the anchor latched at touchdown it would jump by the skid)."""
    model, truth_model = models
    odometry = LegOdometry(model, OdometryConfig())
    truth = Truth(truth_model)
    contacts = FootContacts(ContactConfig(on_force_n=50.0, off_force_n=25.0))
    contacts.update(220.0, 220.0)
    update(odometry, truth, contacts)
    truth.place_on("left", odometry.anchor_in_world_m[LEFT])
    left_sole = truth.sole("left")
    landed = odometry.anchor_in_world_m[RIGHT].copy()
    contacts.update(425.0, 40.0)  # weights 400 : 15
    truth.set_joint("right_hip_pitch", truth.joints[truth.names.index("right_hip_pitch")] - 0.008)
    truth.place_on("left", left_sole)
    skidded = truth.sole("right")
    assert 0.004 < np.linalg.norm(skidded - landed) < 0.006
    update(odometry, truth, contacts)  # the light foot pulls the mean by 15/415 of the skid
    assert np.linalg.norm(odometry.base_position_in_world_m - truth.base) > 1e-4
    for _ in range(6):
        update(odometry, truth, contacts)
    assert np.allclose(odometry.base_position_in_world_m, truth.base, atol=1e-9)
    assert np.allclose(odometry.anchor_in_world_m[RIGHT], skidded, atol=1e-7)
    assert np.allclose(odometry.anchor_in_world_m[LEFT], left_sole, atol=1e-12)
    contacts.update(40.0, 425.0)  # the weight moves over to the right foot
    update(odometry, truth, contacts)
    assert np.allclose(odometry.base_position_in_world_m, truth.base, atol=1e-7)
