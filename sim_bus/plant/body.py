"""The robot as a PyBullet multibody: loading, names -> indices, and PyBullet's conventions.

PyBullet conventions handled here, once:

- ``getBasePositionAndOrientation`` / ``resetBasePositionAndOrientation`` and link state
  outputs [0]/[1] are the INERTIAL (CoM) frame; the URDF link frame is
  inertial * inverse(local inertial frame) (``getDynamicsInfo`` [3], [4]), composed in double
  precision by :mod:`.frames` (``getLinkState`` [4]/[5] give it only in single precision).
- Link index i is the child link of joint i; the base is link -1; fixed joints are links too.
- Joint motors start enabled (velocity control to 0 with a large force): they are disabled
  (VELOCITY_CONTROL, force 0) so the joints are torque-driven.
- Link damping (0.04 by default) is set to 0: dissipation comes from the modelled friction;
  the joint speed cap (100 rad/s by default) is raised to 1000 rad/s so it never acts.
- ``URDF_USE_INERTIA_FROM_FILE``: without it PyBullet recomputes inertia from the collision
  shapes.
- Self-collision is off (no ``URDF_USE_SELF_COLLISION``): PyBullet still puts every pair of
  robot links whose boxes overlap into the broadphase pair cache and rejects it only in the
  narrowphase. The robot's links get a collision group of their own that their mask leaves
  out (:data:`ROBOT_COLLISION_GROUP`), so those pairs are never made: the same contacts, the
  same trajectory, a few per cent less work per step.

Reflected rotor inertia: PyBullet has no armature parameter, so N^2 J_rotor of each motor
is added to the driven (child) link's principal moment about the joint axis with
``changeDynamics(localInertiaDiagonal=...)`` after loading. It is an approximation: the real
rotor adds N^2 J only to its own joint's diagonal of the mass matrix, whereas a heavier link
also weighs on every parent joint with a parallel axis and on the floating base's rotation.
Standing, it raises the whole body's pitch inertia about its CoM from 4.4 to 9.0 kg m^2 and
about the soles from 23.5 to 28.1 kg m^2 (+20 %): the plant tips over somewhat more slowly
than the real robot would. ``PlantConfig.rotor_momentum_correction`` cancels that fake
momentum with a torque on the pelvis (:mod:`.rotor`). (An exact alternative, a rotor link
geared to each joint by a JOINT_GEAR constraint, makes a step 4x as expensive.)
It is done after loading rather than in the URDF because the URDF importer zeroes any
inertia tensor that breaks the triangle inequality, which this one does.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from protocol.robot import RobotDescription
from sim_bus.errors import SimBusError
from sim_bus.plant.config import PlantConfig
from sim_bus.plant.frames import (
    com_frame_from_link_frame,
    cross,
    link_frame_from_com_frame,
    rotation_from_quaternion,
)

BASE = -1
#: The robot links' broadphase collision group (a bit no other body uses); their mask is every
#: group but this one.
ROBOT_COLLISION_GROUP = 1 << 5
Vector = tuple[float, ...]


class RobotBody:
    """The loaded robot: body id, link and joint indices by name, masses, CoM offsets."""

    def __init__(
        self,
        client: BulletClient,
        description: RobotDescription,
        urdf_text: str,
        config: PlantConfig,
    ) -> None:
        self.client = client
        self.description = description
        self.body_id = _load_urdf_text(client, urdf_text)
        count = client.getNumJoints(self.body_id)
        self.link_index: dict[str, int] = {description.root_link: BASE}
        self.joint_index: dict[str, int] = {}
        for index in range(count):
            info = client.getJointInfo(self.body_id, index)
            self.joint_index[info[1].decode()] = index
            self.link_index[info[12].decode()] = index
        self.actuated_indices = [self.joint_index[name] for name in description.joint_names]
        self.link_indices = list(range(count))
        dynamics = [client.getDynamicsInfo(self.body_id, i) for i in [BASE, *self.link_indices]]
        # Masses and local inertial frames, indexed by link index + 1 (base first).
        self.masses_kg = np.array([d[0] for d in dynamics])
        self.local_inertial_pos = [d[3] for d in dynamics]
        self.local_inertial_orn = [d[4] for d in dynamics]
        self._identity_inertial = [
            tuple(pos) == (0.0, 0.0, 0.0) and tuple(orn) == (0.0, 0.0, 0.0, 1.0)
            for pos, orn in zip(self.local_inertial_pos, self.local_inertial_orn, strict=True)
        ]
        self.total_mass_kg = float(self.masses_kg.sum())
        #: PyBullet's client id (hot-path calls go to ``pybullet`` directly, without the
        #: BulletClient wrapper's per-call ``functools.partial``).
        self.client_id: int = client._client
        self._configure(config)

    def _configure(self, config: PlantConfig) -> None:
        client, body = self.client, self.body_id
        client.setJointMotorControlArray(
            body,
            self.link_indices,
            pybullet.VELOCITY_CONTROL,
            forces=[0.0] * len(self.link_indices),
        )
        for index in [BASE, *self.link_indices]:
            client.setCollisionFilterGroupMask(
                body, index, ROBOT_COLLISION_GROUP, ~ROBOT_COLLISION_GROUP
            )
            client.changeDynamics(
                body,
                index,
                linearDamping=0.0,
                angularDamping=0.0,
                lateralFriction=config.lateral_friction,
                spinningFriction=config.spinning_friction,
                rollingFriction=config.rolling_friction,
                restitution=config.restitution,
                maxJointVelocity=1000.0,
            )
        if config.reflected_inertia:
            for joint in self.description.actuated_joints:
                assert joint.motor is not None
                self._add_inertia_about_axis(
                    self.joint_index[joint.name],
                    joint.axis,
                    joint.motor.model.reflected_inertia_kgm2,
                )
        for sensor in self.description.ft_sensors:
            client.enableJointForceTorqueSensor(body, self.joint_index[sensor.joint], True)
            # The reading is in the child's inertial axes; they must be its link axes.
            orientation = self.local_inertial_orn[self.link_index[sensor.frame] + 1]
            if abs(abs(orientation[3]) - 1.0) > 1e-12:
                raise SimBusError(
                    f"F/T sensor {sensor.name}: the inertia of {sensor.frame} must be diagonal "
                    "in its link axes (PyBullet reports the wrench in the inertial axes)"
                )

    def _add_inertia_about_axis(
        self, link: int, axis_in_link: tuple[float, float, float], inertia_kgm2: float
    ) -> None:
        info = self.client.getDynamicsInfo(self.body_id, link)
        diagonal = list(info[2])
        rotation = rotation_from_quaternion(info[4])
        axis_in_inertial = rotation.T @ np.asarray(axis_in_link)
        principal = int(np.argmax(np.abs(axis_in_inertial)))
        if abs(abs(axis_in_inertial[principal]) - 1.0) > 1e-9:
            raise SimBusError(
                f"link index {link}: joint axis {axis_in_link} is not a principal axis of "
                "the link's inertia; reflected inertia cannot be lumped into it"
            )
        diagonal[principal] += inertia_kgm2
        self.client.changeDynamics(self.body_id, link, localInertiaDiagonal=diagonal)

    # Base frame <-> PyBullet's base inertial frame ----------------------------------------

    def base_link_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Pelvis link frame (origin [m], quaternion x, y, z, w) in world."""
        pos, orn = self.client.getBasePositionAndOrientation(self.body_id)
        return link_frame_from_com_frame(
            pos, orn, self.local_inertial_pos[0], self.local_inertial_orn[0]
        )

    def reset_base_link_pose(self, position_m: np.ndarray, quaternion_xyzw: np.ndarray) -> None:
        """Place the pelvis link frame (not its CoM) at the given pose."""
        pos, orn = com_frame_from_link_frame(
            position_m, quaternion_xyzw, self.local_inertial_pos[0], self.local_inertial_orn[0]
        )
        self.client.resetBasePositionAndOrientation(self.body_id, pos.tolist(), orn.tolist())

    def link_com(self, index: int) -> tuple[float, ...]:
        """World position [m] of the CoM of link ``index``."""
        if index == BASE:
            return self.client.getBasePositionAndOrientation(self.body_id)[0]
        return self.client.getLinkState(self.body_id, index, computeForwardKinematics=1)[0]

    def frame_state_tuple(self, index: int) -> tuple[Vector, Vector, Vector, Vector]:
        """:meth:`frame_state` as tuples of floats (hot path). A link whose CoM frame is its
        link frame (identity local inertial frame, e.g. the IMU) is read in one PyBullet call;
        the values are those :meth:`frame_state` computes (the offsets it applies are zero)."""
        if index != BASE and self._identity_inertial[index + 1]:
            state = pybullet.getLinkState(
                self.body_id,
                index,
                computeLinkVelocity=1,
                computeForwardKinematics=1,
                physicsClientId=self.client_id,
            )
            return state[0], state[1], state[6], state[7]
        origin, quaternion, velocity, omega = self.frame_state(index)
        return tuple(origin), tuple(quaternion), tuple(velocity), tuple(omega)

    def frame_state(self, index: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Link frame origin [m], quaternion, origin velocity [m/s], angular velocity [rad/s]."""
        client, body_id = self.client, self.body_id
        if index == BASE:
            com, _ = client.getBasePositionAndOrientation(body_id)
            origin, quaternion = self.base_link_pose()
            linear, angular = client.getBaseVelocity(body_id)
        else:
            state = client.getLinkState(
                body_id, index, computeLinkVelocity=1, computeForwardKinematics=1
            )
            com, linear, angular = state[0], state[6], state[7]
            origin, quaternion = link_frame_from_com_frame(
                com,
                state[1],
                self.local_inertial_pos[index + 1],
                self.local_inertial_orn[index + 1],
            )
        omega = np.asarray(angular)
        # Velocity of the frame origin from that of the CoM: v_o = v_c + w x (p_o - p_c).
        velocity = np.asarray(linear) + cross(omega, np.asarray(origin) - np.asarray(com))
        return np.asarray(origin), np.asarray(quaternion), velocity, omega


def _load_urdf_text(client: BulletClient, urdf_text: str) -> int:
    """Load URDF text (PyBullet reads only files: a temporary one, removed at once)."""
    handle, path = tempfile.mkstemp(suffix=".urdf", prefix="strider_")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as file:
            file.write(urdf_text)
        return client.loadURDF(
            path, flags=pybullet.URDF_USE_INERTIA_FROM_FILE | pybullet.URDF_MAINTAIN_LINK_ORDER
        )
    finally:
        os.unlink(path)


def whole_body_com(body: RobotBody) -> tuple[np.ndarray, np.ndarray]:
    """Whole-body CoM [m] and its velocity [m/s] in world: mass-weighted link CoMs."""
    client, body_id = body.client, body.body_id
    positions = np.empty((len(body.masses_kg), 3))
    velocities = np.empty((len(body.masses_kg), 3))
    positions[0] = client.getBasePositionAndOrientation(body_id)[0]
    velocities[0] = client.getBaseVelocity(body_id)[0]
    states = client.getLinkStates(
        body_id, body.link_indices, computeLinkVelocity=1, computeForwardKinematics=1
    )
    for row, state in enumerate(states, start=1):
        positions[row] = state[0]
        velocities[row] = state[6]
    weights = body.masses_kg / body.total_mass_kg
    return weights @ positions, weights @ velocities
