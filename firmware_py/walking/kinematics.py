"""Where the body is, in world: the pelvis and the soles from the CoM estimate and the encoders.

The estimator gives the whole-body CoM in world; the model's kinematics of the measured posture
(pelvis attitude from the IMU) give every frame relative to that CoM. So the pelvis origin is
``com_estimate - (com - pelvis)_model`` and a sole ``com_estimate + (sole - com)_model``: the
same world frame as the CoM estimate and the footholds, with no base position needed.
Also the pelvis pose the swing leg's IK uses, blended from the reference to the measured one (or
to the measured heading alone).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from firmware_py.estimation.quaternion import rotation_from_quaternion
from firmware_py.model import RobotModel

SIDES = ("right", "left")


class MeasuredKinematics:
    """Pelvis and sole positions in world from the CoM estimate (own pinocchio data)."""

    def __init__(self, model: RobotModel) -> None:
        self.model = model
        self.data = model.model.createData()
        self.q = model.neutral_configuration()
        self.com_model_m = np.zeros(3)  # the model CoM with the pelvis at the origin

    def _posture(self, joint_position_rad: np.ndarray, quaternion_xyzw: np.ndarray) -> None:
        q = self.q
        q[0:3] = 0.0
        q[3:7] = quaternion_xyzw
        self.model.index.joints_into_q(joint_position_rad, q)
        np.copyto(self.com_model_m, pin.centerOfMass(self.model.model, self.data, q))

    def pelvis_in_world(self, joint_position_rad: np.ndarray, quaternion_xyzw: np.ndarray,
                        com_in_world_m: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Pelvis origin [m] into ``out`` (one model CoM evaluation)."""
        self._posture(joint_position_rad, quaternion_xyzw)
        return np.subtract(com_in_world_m, self.com_model_m, out=out)

    def soles_in_world(self, joint_position_rad: np.ndarray, quaternion_xyzw: np.ndarray,
                       com_in_world_m: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Sole centres [m], rows right and left, into ``out`` (2 x 3)."""
        self._posture(joint_position_rad, quaternion_xyzw)
        pin.updateFramePlacements(self.model.model, self.data)
        for i, side in enumerate(SIDES):
            np.subtract(self.data.oMf[self.model.sole_frame_id[side]].translation,
                        self.com_model_m, out=out[i])
            out[i] += com_in_world_m
        return out


def blend_pelvis_pose(weight: float, reference_m: np.ndarray, measured_m: np.ndarray,
                      measured_xyzw: np.ndarray, position_out: np.ndarray,
                      rotation_out: np.ndarray) -> None:
    """``weight`` in [0, 1] of the way from the upright reference pelvis to the measured pose.

    The position is interpolated linearly; the attitude by the normalised interpolation of the
    identity quaternion and the measured one (close to a slerp for the few degrees of tilt).
    """
    np.subtract(measured_m, reference_m, out=position_out)
    position_out *= weight
    position_out += reference_m
    x, y, z = weight * measured_xyzw[0], weight * measured_xyzw[1], weight * measured_xyzw[2]
    w = 1.0 - weight + weight * measured_xyzw[3]
    n = (x * x + y * y + z * z + w * w) ** 0.5
    rotation_from_quaternion(w / n, x / n, y / n, z / n, rotation_out)


def heading_quaternion(xyzw: np.ndarray, out: np.ndarray) -> np.ndarray:
    """The heading of attitude ``xyzw``: the rotation about the world vertical alone (the yaw
    of a z-y-x decomposition), as a quaternion ``(0, 0, sin(psi / 2), cos(psi / 2))`` with
    ``w >= 0``, into ``out``. It holds none of the attitude's roll and pitch."""
    x, y, z, w = float(xyzw[0]), float(xyzw[1]), float(xyzw[2]), float(xyzw[3])
    half = 0.5 * math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    out[0] = 0.0
    out[1] = 0.0
    out[2] = math.sin(half)
    out[3] = math.cos(half)
    return out
