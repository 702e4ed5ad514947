"""The lumped rotor inertia's fake whole-body angular momentum, and its correction.

The plant lumps each motor's reflected rotor inertia ``N^2 J`` into the driven link, about the
joint axis (:mod:`.body`). Each joint then feels ``N^2 J`` on its own diagonal of the mass
matrix, as the real robot does, but the whole body also carries the lumped inertia's angular
momentum::

    h_fake = sum_i N_i^2 J_i (omega_i . a_i) a_i     [N m s, world]

with ``omega_i`` link ``i``'s angular velocity and ``a_i`` its joint axis in world. A real rotor's
momentum is ``N J`` times its joint rate, ``N`` (about 500) times smaller. Standing, the lumped
inertia doubles the body's pitch inertia about its CoM (4.4 -> 9.0 kg m^2), and a swinging leg
pushes its rotor inertia against the trunk, which the ankles' F/T then measure as a CoP shift.

With ``PlantConfig.rotor_momentum_correction`` the plant gives the pelvis, at every step, the
torque ``(h_fake(k) - h_fake(k - 1)) / dt``, one step late (the momentum is read after the
step): the reaction the rest of the body got when the lumped inertia gained that momentum is
given back, so the whole body moves as if the fake momentum were not there (a leg swung
forward no longer pitches the trunk back by its rotors; a tipping body tips as fast as its
links alone let it). On the pelvis the one-step-late loop converges (its gain is the rotors'
share of the inertia, ``F / (I + F) < 1``), where the same torque on each link's parent is
unstable on the light links between two motors. Each joint's own reflected inertia stays: the
joints still feel ``N^2 J``, which is what the firmware's armature model (the real robot's)
assumes.
"""

from __future__ import annotations

import numpy as np
import pybullet

from protocol.robot import RobotDescription
from sim_bus.errors import SimBusError
from sim_bus.plant.body import RobotBody
from sim_bus.plant.frames import rotation_from_quaternion


def lumped_momentum_in_world(quaternions_xyzw: np.ndarray, omegas: np.ndarray,
                             axes_local: np.ndarray, inertias_kgm2: np.ndarray) -> np.ndarray:
    """``h_fake`` [N m s, world] (module docstring).

    Args:
        quaternions_xyzw: (n, 4) each link's inertial frame in world (unit, x y z w).
        omegas: (n, 3) each link's angular velocity in world [rad/s].
        axes_local: (n, 3) each joint axis in its link's inertial frame (unit).
        inertias_kgm2: (n,) each motor's reflected inertia ``N^2 J``.
    """
    # The axes in world, all links at once: v + 2 w (u x v) + 2 u x (u x v), q = (u, w).
    u, w = quaternions_xyzw[:, :3], quaternions_xyzw[:, 3:]
    t = 2.0 * _cross(u, axes_local)
    axes = axes_local + w * t + _cross(u, t)
    rates = np.einsum("ni,ni->n", omegas, axes)
    return (inertias_kgm2 * rates) @ axes


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise ``a x b`` of (n, 3) arrays (``np.cross``: about 20 us on 20 rows; this: 7)."""
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=1)


class RotorMomentumCorrection:
    """Reads ``h_fake`` after each step and holds the pelvis torque for the next one."""

    def __init__(self, body: RobotBody, description: RobotDescription, time_step_s: float) -> None:
        self.body = body
        self.time_step_s = time_step_s
        joints = description.actuated_joints
        self.link_indices = [body.joint_index[joint.name] for joint in joints]
        axes = []
        for joint, index in zip(joints, self.link_indices, strict=True):
            inertial = rotation_from_quaternion(body.local_inertial_orn[index + 1])
            axes.append(inertial.T @ np.asarray(joint.axis, dtype=float))
        self.axes_local = np.array(axes)
        self.inertias_kgm2 = np.array([joint.motor.model.reflected_inertia_kgm2
                                       for joint in joints if joint.motor is not None])
        if len(self.inertias_kgm2) != len(joints):
            raise SimBusError("rotor_momentum_correction: every actuated joint needs a motor")
        #: The torque on the pelvis during the next step [N m, world].
        self.torque_in_world_nm = np.zeros(3)
        self.restart()

    def restart(self) -> None:
        """After the state was set from outside: read the momentum afresh, no torque (a reset
        is no motion to give back)."""
        self.momentum_in_world = self._read()
        self.torque_in_world_nm.fill(0.0)

    def _read(self) -> np.ndarray:
        states = pybullet.getLinkStates(self.body.body_id, self.link_indices,
                                        computeLinkVelocity=1,
                                        physicsClientId=self.body.client_id)
        quaternions = np.array([s[1] for s in states])
        omegas = np.array([s[7] for s in states])
        return lumped_momentum_in_world(quaternions, omegas, self.axes_local, self.inertias_kgm2)

    def apply(self) -> None:
        """Before a step: the held torque on the pelvis (PyBullet clears it after the step)."""
        pybullet.applyExternalTorque(self.body.body_id, -1, self.torque_in_world_nm.tolist(),
                                     pybullet.WORLD_FRAME, physicsClientId=self.body.client_id)

    def update(self) -> None:
        """After a step: the new momentum and the torque that cancels its change."""
        momentum = self._read()
        np.subtract(momentum, self.momentum_in_world, out=self.torque_in_world_nm)
        self.torque_in_world_nm /= self.time_step_s
        self.momentum_in_world = momentum
