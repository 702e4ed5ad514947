"""The robot stands on the plant under PD + gravity compensation computed here (no bus).

The controller is the test's own: every 5 ms (200 Hz, as on the robot) it computes, with
pinocchio on the plant's ground-truth state, the joint torques that hold the robot's weight
with both feet (floating-base gravity compensation, contact wrenches by least squares) plus a
PD on the joint angles, and holds them for 5 physics steps.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin
import pytest

from protocol.robot import urdf_from_description
from sim_bus.plant import Plant
from sim_bus.plant.frames import rotation_from_quaternion

GRAVITY = 9.81
CONTROL_DECIMATION = 5
LEG_GAINS = (1000.0, 50.0)  # kp [N m/rad], kd [N m s/rad]: the reflected inertia allows them
ARM_GAINS = (60.0, 1.5)
LOCAL_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class StandingController:
    """PD + floating-base gravity compensation (both soles carrying the weight)."""

    def __init__(self, plant: Plant) -> None:
        self.plant = plant
        description = plant.description
        self.model = pin.buildModelFromXML(
            urdf_from_description(description), pin.JointModelFreeFlyer()
        )
        self.data = self.model.createData()
        joints = [self.model.joints[self.model.getJointId(n)] for n in description.joint_names]
        self.q_index = [j.idx_q for j in joints]
        self.v_index = [j.idx_v for j in joints]
        self.soles = [self.model.getFrameId(f.sole_frame) for f in description.feet]
        self.reference = np.array(description.standing_positions())
        legs = np.array(
            [
                "arm" not in n and "shoulder" not in n and "elbow" not in n
                for n in description.joint_names
            ]
        )
        self.kp = np.where(legs, LEG_GAINS[0], ARM_GAINS[0])
        self.kd = np.where(legs, LEG_GAINS[1], ARM_GAINS[1])

    def torques(self) -> np.ndarray:
        position, quaternion = self.plant.base_pose()
        angles = np.array([j.position() for j in self.plant.joints])
        rates = np.array([j.velocity() for j in self.plant.joints])
        q = pin.neutral(self.model)
        q[0:3], q[3:7] = position, quaternion
        q[self.q_index] = angles
        gravity = pin.computeGeneralizedGravity(self.model, self.data, q)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        contact = np.vstack(
            [
                pin.getFrameJacobian(self.model, self.data, f, LOCAL_WORLD_ALIGNED)
                for f in self.soles
            ]
        )
        wrenches = np.linalg.lstsq(contact[:, 0:6].T, gravity[0:6], rcond=None)[0]
        compensation = (gravity - contact.T @ wrenches)[self.v_index]
        return compensation + self.kp * (self.reference - angles) - self.kd * rates

    def run(self, steps: int, on_step: object = None) -> None:
        for _ in range(steps):
            if self.plant.step_count % CONTROL_DECIMATION == 0:
                for joint, torque in zip(self.plant.joints, self.torques(), strict=True):
                    joint.apply_torque(float(torque))
            self.plant.step()
            if callable(on_step):
                on_step()


@pytest.fixture(scope="module")
def plant() -> Iterator[Plant]:
    with Plant() as plant:
        yield plant


def mass_below_sensors_kg(plant: Plant) -> float:
    return sum(plant.description.link(f.link).mass_kg for f in plant.description.feet)


def cop_from_ft_in_world(plant: Plant) -> np.ndarray:
    """Both feet's CoP from the F/T wrenches (foot on leg, at the sensor, sensor axes)."""
    weighted, total = np.zeros(3), 0.0
    for foot in plant.description.feet:
        force, torque = plant.ft_wrench(foot.side)
        sole_position, _ = plant.link_pose_in_world(foot.sole_frame)
        sensor_position, sensor_quaternion = plant.link_pose_in_world(foot.link)
        rotation = rotation_from_quaternion(sensor_quaternion)
        height = float(rotation[:, 2] @ (sensor_position - sole_position))
        # Sole plane z = -height in sensor axes: zero moment about x, y at the CoP.
        cop = np.array(
            [
                (-torque[1] - force[0] * height) / force[2],
                (torque[0] - force[1] * height) / force[2],
                -height,
            ]
        )
        weighted += force[2] * (sensor_position + rotation @ cop)
        total += force[2]
    return weighted / total


def test_stands_two_seconds_with_steady_height_and_weight_on_the_sensors(plant: Plant) -> None:
    plant.reset()
    controller = StandingController(plant)
    heights, vertical_forces = [], []

    def record() -> None:
        if plant.step_count % 10 == 0:
            heights.append(plant.base_pose()[0][2])
            vertical_forces.append(sum(plant.ft_wrench(side)[0][2] for side in ("right", "left")))

    controller.run(2000, record)
    settled = np.array(heights[20:])  # after the first 0.2 s
    assert np.ptp(settled) < 1e-3
    assert heights[-1] == pytest.approx(heights[0], abs=2e-3)
    weight = plant.body.total_mass_kg * GRAVITY
    supported = (plant.body.total_mass_kg - mass_below_sensors_kg(plant)) * GRAVITY
    forces = np.array(vertical_forces[20:])
    assert np.all(np.abs(forces - weight) < 0.02 * weight)
    assert np.all(np.abs(forces - supported) < 0.002 * supported)
    assert plant.foot_in_contact("right") and plant.foot_in_contact("left")
    # Standing still, the IMU reads +g along the up axis.
    reading = plant.imu()
    rotation = rotation_from_quaternion(reading.quaternion_imu_to_world_xyzw)
    assert np.allclose(rotation @ reading.specific_force_in_imu_m_s2, [0, 0, GRAVITY], atol=0.05)


def test_cop_from_ft_matches_the_contact_cop(plant: Plant) -> None:
    """The robot leans forward and back on its ankles; the CoP computed from the F/T wrenches
    and the sensor height above the sole follows the plant's contact CoP within 5 mm."""
    plant.reset()
    controller = StandingController(plant)
    ankles = [plant.description.joint_names.index(f"{s}_ankle_pitch") for s in ("right", "left")]
    base = controller.reference.copy()
    errors, cops = [], []

    def record() -> None:
        time = plant.time_s
        controller.reference[ankles] = base[ankles] + 0.03 * np.sin(2 * np.pi * 0.5 * time)
        if plant.step_count % 10 == 0 and time > 0.1:
            contact_cop = plant.contact_cop_in_world()
            assert contact_cop is not None
            errors.append(np.linalg.norm((cop_from_ft_in_world(plant) - contact_cop)[:2]))
            cops.append(contact_cop[0])

    controller.run(2000, record)
    assert np.ptp(cops) > 0.05  # a real excursion of the CoP, not only the centre
    assert max(errors) < 0.005


def test_push_is_recorded_and_changes_the_base_velocity_by_about_j_over_m(plant: Plant) -> None:
    plant.reset()
    controller = StandingController(plant)
    controller.run(500)
    mass = plant.body.total_mass_kg
    momentum_before = mass * plant.com_velocity_in_world()
    base_before = plant.base_twist()[0]
    record = plant.push((50.0, 0.0, 0.0), 0.1)
    contact_impulse = np.zeros(3)

    def integrate_contacts() -> None:
        nonlocal contact_impulse
        for point in plant.contacts():
            contact_impulse = contact_impulse + np.asarray(point.force_on_robot_in_world_n) * 1e-3

    controller.run(100, integrate_contacts)
    assert plant.pushes == (record,)
    assert record.start_s == pytest.approx(0.5) and record.applied_duration_s == pytest.approx(0.1)
    assert np.allclose(record.impulse_in_world_n_s, [5.0, 0.0, 0.0])
    # Momentum balance: push + contact forces + gravity over the push.
    change = mass * plant.com_velocity_in_world() - momentum_before
    expected = record.impulse_in_world_n_s + contact_impulse + [0.0, 0.0, -mass * GRAVITY * 0.1]
    assert np.allclose(change, expected, atol=1e-3)
    # The feet hold, so friction takes back part of it: about J/m at the pelvis.
    base_change = plant.base_twist()[0] - base_before
    j_over_m = 5.0 / mass
    print(f"base velocity change {base_change[0]:.4f} m/s, J/m {j_over_m:.4f} m/s")
    assert 0.5 * j_over_m < base_change[0] < 1.2 * j_over_m
    assert abs(base_change[1]) < 0.01 * j_over_m
