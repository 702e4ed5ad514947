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

from collections.abc import Sequence

import numpy as np
import pybullet

from protocol.robot import RobotDescription
from sim_bus.errors import SimBusError
from sim_bus.plant.body import RobotBody
from sim_bus.plant.frames import rotation_from_quaternion
from sim_bus.plant.sensing import Vector3


def lumped_momentum_in_world(quaternions_xyzw: Sequence[Sequence[float]],
                             omegas: Sequence[Sequence[float]],
                             axes_local: Sequence[Sequence[float]],
                             inertias_kgm2: Sequence[float]) -> Vector3:
    """``h_fake`` [N m s, world] (module docstring).

    Args:
        quaternions_xyzw: per link, its inertial frame in world (unit, x y z w).
        omegas: per link, its angular velocity in world [rad/s].
        axes_local: per link, its joint axis in the link's inertial frame (unit).
        inertias_kgm2: per motor, the reflected inertia ``N^2 J``.

    On plain floats, as PyBullet returns them: for 20 links this loop takes about 12 us, where
    the same sums as numpy rows (array conversions, row-wise cross products) took about 43,
    every 1 ms physics step.
    """
    hx = hy = hz = 0.0
    for (x, y, z, w), (ox, oy, oz), (vx, vy, vz), inertia in zip(
            quaternions_xyzw, omegas, axes_local, inertias_kgm2, strict=True):
        # The axis in world: v + w t + u x t with t = 2 u x v, q = (u, w).
        tx = 2.0 * (y * vz - z * vy)
        ty = 2.0 * (z * vx - x * vz)
        tz = 2.0 * (x * vy - y * vx)
        ax = vx + w * tx + (y * tz - z * ty)
        ay = vy + w * ty + (z * tx - x * tz)
        az = vz + w * tz + (x * ty - y * tx)
        k = inertia * (ox * ax + oy * ay + oz * az)
        hx += k * ax
        hy += k * ay
        hz += k * az
    return (hx, hy, hz)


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
        # Plain floats for the per-step sum (see lumped_momentum_in_world).
        self._axes = [tuple(float(v) for v in axis) for axis in self.axes_local]
        self._inertias = [float(v) for v in self.inertias_kgm2]
        #: The torque on the pelvis during the next step [N m, world].
        self.torque_in_world_nm = np.zeros(3)
        self.restart()

    def restart(self) -> None:
        """After the state was set from outside: read the momentum afresh, no torque (a reset
        is no motion to give back)."""
        self.momentum_in_world = self._read()
        self.torque_in_world_nm.fill(0.0)

    def _read(self) -> Vector3:
        states = pybullet.getLinkStates(self.body.body_id, self.link_indices,
                                        computeLinkVelocity=1,
                                        physicsClientId=self.body.client_id)
        return lumped_momentum_in_world([s[1] for s in states], [s[7] for s in states],
                                        self._axes, self._inertias)

    def apply(self) -> None:
        """Before a step: the held torque on the pelvis (PyBullet clears it after the step)."""
        pybullet.applyExternalTorque(self.body.body_id, -1, self.torque_in_world_nm.tolist(),
                                     pybullet.WORLD_FRAME, physicsClientId=self.body.client_id)

    def update(self) -> None:
        """After a step: the new momentum and the torque that cancels its change."""
        momentum, last, torque = self._read(), self.momentum_in_world, self.torque_in_world_nm
        for k in range(3):
            torque[k] = (momentum[k] - last[k]) / self.time_step_s
        self.momentum_in_world = momentum
