"""Between Strider's joint order and pinocchio's q / v vectors, and the free-flyer base.

pinocchio orders joints by its own traversal of the URDF tree (not the description's order),
so every exchange goes through index arrays built by name.

Free-flyer conventions (pinocchio's):

- ``q = [x, y, z, qx, qy, qz, qw, joints...]``: position of the pelvis link frame origin in
  world [m] and the unit quaternion (x, y, z, w; Hamilton) rotating pelvis axes into world
  axes (p_world = R p_pelvis + t). PyBullet uses the same (x, y, z, w) order.
- ``v = [v_lin, omega, joint rates...]``: linear velocity of the pelvis origin and angular
  velocity, both expressed in the PELVIS frame (pinocchio's LOCAL), then joint rates [rad/s].
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from firmware_py.errors import FirmwareError


class JointIndexMap:
    """Index arrays from the description's actuated-joint order into pinocchio's vectors."""

    def __init__(self, model: pin.Model, joint_names: tuple[str, ...]) -> None:
        q_index, v_index = [], []
        for name in joint_names:
            if not model.existJointName(name):
                raise FirmwareError(f"joint {name!r} of the description is not in the model")
            joint = model.joints[model.getJointId(name)]
            if joint.nq != 1 or joint.nv != 1:
                raise FirmwareError(f"joint {name!r} is not a 1-DOF joint in the model")
            q_index.append(joint.idx_q)
            v_index.append(joint.idx_v)
        self.joint_names = joint_names
        self.q_index = np.array(q_index, dtype=np.intp)
        self.v_index = np.array(v_index, dtype=np.intp)

    def joints_into_q(self, joint_positions_rad: np.ndarray, q: np.ndarray) -> None:
        """Write joint angles [rad] (description order) into configuration ``q``."""
        q[self.q_index] = joint_positions_rad

    def joints_into_v(self, joint_velocities_rad_s: np.ndarray, v: np.ndarray) -> None:
        """Write joint rates [rad/s] (description order) into velocity ``v``."""
        v[self.v_index] = joint_velocities_rad_s

    def joints_from_v(self, v_like: np.ndarray, out: np.ndarray) -> np.ndarray:
        """The joint entries of a v-sized vector (rates, torques) in description order."""
        v_like.take(self.v_index, out=out)  # np.take's method: the same, without its wrapper
        return out

    def joints_from_q(self, q: np.ndarray, out: np.ndarray) -> np.ndarray:
        """The joint angles [rad] of configuration ``q`` in description order."""
        q.take(self.q_index, out=out)
        return out


def base_into_q(
    position_in_world_m: np.ndarray, quaternion_xyzw: np.ndarray, q: np.ndarray
) -> None:
    """Write the pelvis pose (origin [m], unit quaternion x, y, z, w) into ``q[0:7]``."""
    q[0:3] = position_in_world_m
    q[3:7] = quaternion_xyzw


def base_twist_into_v(
    rotation_pelvis_to_world: np.ndarray,
    linear_velocity_in_world_m_s: np.ndarray,
    angular_velocity_in_world_rad_s: np.ndarray,
    v: np.ndarray,
) -> None:
    """Write the pelvis twist given in WORLD axes into ``v[0:6]`` (pinocchio's pelvis axes).

    ``linear_velocity_in_world_m_s`` is the velocity of the pelvis frame origin.
    """
    np.matmul(linear_velocity_in_world_m_s, rotation_pelvis_to_world, out=v[0:3])
    np.matmul(angular_velocity_in_world_rad_s, rotation_pelvis_to_world, out=v[3:6])
