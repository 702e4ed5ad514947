"""The firmware's rigid-body model of Strider: pinocchio, built from the generated URDF.

Kinematics (frame poses, frame Jacobians, whole-body CoM and its Jacobian) and dynamics
(inverse dynamics by RNEA, gravity torques, mass matrix) for the floating-base robot.

Conventions (see also :mod:`firmware_py.model.indexing`):

- World frame x forward, y left, z up; gravity (0, 0, -9.81) m/s^2 (pinocchio's default).
- ``q`` (nq = 27) and ``v`` (nv = 26) are pinocchio's vectors with a free-flyer pelvis:
  quaternions (x, y, z, w), base velocity in pelvis axes. Joint entries are in pinocchio's
  order; :attr:`RobotModel.index` converts from and to Strider's joint order.
- Frames by name: every link (``pelvis``, ``right_foot`` = the right F/T sensor frame, ...),
  every joint, and the description's frames (``right_sole``, ``left_sole``, ``imu``); the
  ones used every cycle are ready as ``sole_frame_id`` / ``ft_frame_id`` (by side),
  ``imu_frame_id`` and ``pelvis_frame_id``.
- Jacobians are 6 x nv, rows (linear, angular), in LOCAL_WORLD_ALIGNED: the frame origin's
  velocity and the frame's angular velocity, in world axes.
- Reflected rotor inertia: with ``include_armature`` (default) each actuated joint gets
  ``model.armature = N^2 J_rotor`` from the description, so the mass matrix and RNEA contain
  it on the diagonal (the physical rotor model). The PyBullet plant cannot do that and lumps
  the same inertia into the driven link instead (which also couples it to parent joints with
  parallel axes); CoM and kinematics are identical in both.

Results are written into preallocated arrays (``out=``); the per-call temporaries pinocchio's
bindings create do not survive the call.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from firmware_py.errors import FirmwareError
from firmware_py.model.indexing import JointIndexMap
from protocol.robot import RobotDescription, load_robot_description, urdf_from_description

LOCAL_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class RobotModel:
    """pinocchio model + data of one robot description, with preallocated outputs."""

    def __init__(
        self, description: RobotDescription | None = None, *, include_armature: bool = True
    ) -> None:
        self.description = description if description is not None else load_robot_description()
        urdf = urdf_from_description(self.description)
        self.model = pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        self.index = JointIndexMap(self.model, self.description.joint_names)
        if include_armature:
            for joint, v_index in zip(
                self.description.actuated_joints, self.index.v_index, strict=True
            ):
                assert joint.motor is not None
                self.model.armature[v_index] = joint.motor.model.reflected_inertia_kgm2
        self.nq = self.model.nq
        self.nv = self.model.nv
        self.total_mass_kg = float(pin.computeTotalMass(self.model))
        self._lower = np.tril_indices(self.nv, -1)
        d = self.description
        # The frames the controller uses every cycle, by side ("right", "left").
        self.sole_frame_id = {foot.side: self.frame_id(foot.sole_frame) for foot in d.feet}
        self.ft_frame_id = {
            foot.side: self.frame_id(d.ft_sensor(foot.ft_sensor).frame) for foot in d.feet
        }
        self.imu_frame_id = self.frame_id(d.imu.frame)
        self.pelvis_frame_id = self.frame_id(d.root_link)

    # Names -------------------------------------------------------------------------------

    def frame_id(self, name: str) -> int:
        """pinocchio's index of the frame ``name`` (a link, joint or description frame)."""
        if not self.model.existFrame(name):
            raise FirmwareError(f"no frame {name!r} in the model of {self.description.name}")
        return int(self.model.getFrameId(name))

    def neutral_configuration(self) -> np.ndarray:
        """A new q: pelvis at the origin, identity orientation, all joints 0."""
        return pin.neutral(self.model)

    # Kinematics --------------------------------------------------------------------------

    def update_kinematics(self, q: np.ndarray) -> None:
        """Placements of every joint and frame, and the whole-body CoM, for configuration q."""
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        # The CoM from the placements just computed (no second forward pass).
        pin.centerOfMass(self.model, self.data, pin.KinematicLevel.POSITION, False)

    def update_jacobians(self, q: np.ndarray) -> None:
        """Everything :meth:`update_kinematics` does, plus joint Jacobians and the CoM Jacobian."""
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        pin.jacobianCenterOfMass(self.model, self.data, q, False)

    def frame_position_in_world(self, frame_id: int, out: np.ndarray) -> np.ndarray:
        """Origin of the frame in world [m] (after an update)."""
        np.copyto(out, self.data.oMf[frame_id].translation)
        return out

    def frame_rotation_to_world(self, frame_id: int, out: np.ndarray) -> np.ndarray:
        """Rotation matrix frame axes -> world axes (after an update)."""
        np.copyto(out, self.data.oMf[frame_id].rotation)
        return out

    def transform_frame_to_world(self, frame_id: int, out: np.ndarray) -> np.ndarray:
        """4x4 homogeneous transform frame -> world (after an update)."""
        np.copyto(out, self.data.oMf[frame_id].homogeneous)
        return out

    def placement_views(self, frame_id: int) -> tuple[np.ndarray, np.ndarray]:
        """Read-only views of the frame's placement in ``data``: origin in world [m] (3) and
        rotation frame axes -> world (3 x 3, column-major as pinocchio keeps it).

        They are pinocchio's own memory: every kinematics update on ``data`` changes them, and
        reading them costs no binding call (``data.oMf[i].translation`` makes a new array
        object each time, a microsecond). Valid while this model lives.
        """
        placement = self.data.oMf[frame_id]
        return _read_only(placement.translation), _read_only(placement.rotation)

    def com_views(self) -> tuple[np.ndarray, np.ndarray]:
        """Read-only views of the whole-body CoM [m] and its velocity [m/s] in ``data`` (as
        :meth:`placement_views`: the last update's values, whenever read)."""
        return _read_only(self.data.com[0]), _read_only(self.data.vcom[0])

    def com_in_world(self, out: np.ndarray) -> np.ndarray:
        """Whole-body centre of mass in world [m] (after an update)."""
        np.copyto(out, self.data.com[0])
        return out

    def frame_jacobian(self, frame_id: int, out: np.ndarray) -> np.ndarray:
        """6 x nv Jacobian of the frame, LOCAL_WORLD_ALIGNED (after :meth:`update_jacobians`)."""
        np.copyto(out, pin.getFrameJacobian(self.model, self.data, frame_id, LOCAL_WORLD_ALIGNED))
        return out

    def com_jacobian(self, out: np.ndarray) -> np.ndarray:
        """3 x nv Jacobian of the CoM, world axes (after :meth:`update_jacobians`)."""
        np.copyto(out, self.data.Jcom)
        return out

    # Dynamics ----------------------------------------------------------------------------

    def inverse_dynamics(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray, out: np.ndarray
    ) -> np.ndarray:
        """RNEA: generalized forces [N, N m] giving accelerations ``a`` at (q, v).

        ``out[0:6]`` is the wrench the base would need (zero only if external forces
        such as contacts supply it); ``out`` at the joint indices are joint torques.
        """
        np.copyto(out, pin.rnea(self.model, self.data, q, v, a))
        return out

    def gravity_torques(self, q: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Generalized gravity vector g(q) = dV/dq (in v coordinates)."""
        np.copyto(out, pin.computeGeneralizedGravity(self.model, self.data, q))
        return out

    def nonlinear_effects(self, q: np.ndarray, v: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Coriolis, centrifugal and gravity terms h(q, v) = C(q, v) v + g(q)."""
        np.copyto(out, pin.nonLinearEffects(self.model, self.data, q, v))
        return out

    def mass_matrix(self, q: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Joint-space inertia M(q) (nv x nv, symmetric, armature included if set)."""
        pin.crba(self.model, self.data, q)
        np.copyto(out, self.data.M)
        # crba fills the upper triangle only.
        out[self._lower] = out.T[self._lower]
        return out


def _read_only(view: np.ndarray) -> np.ndarray:
    """``view`` (an array over pinocchio's memory) made read-only: a write would change the
    model's data behind pinocchio's back."""
    view.flags.writeable = False
    return view
