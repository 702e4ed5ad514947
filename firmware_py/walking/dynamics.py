"""Dynamics feed-forward (paper eq. 8) and ankle-torque CoP control with F/T feedback.

Feed-forward, at the measured configuration (joint angles, pelvis attitude from the IMU):

1. inverse dynamics of the whole floating-base body, ``tau = RNEA(q, v, a)``, with the
   reference accelerations: the pelvis moving with the CoM reference acceleration, no pelvis
   rotation, the joints' reference accelerations (stance leg, swing leg, arms), so the swing
   leg's and the upper body's inertia and gravity are in it;
2. the contact wrench(es) that supply the floating base's six rows,
   ``sum_i J_i[:, base]^T F_i = tau[base]`` (``J_i`` the sole frame's Jacobian, world-aligned,
   ``F_i`` the ground's wrench on the foot at the sole centre): one foot in single support,
   two in double support, split by the wrench's centre of pressure along the line between the
   soles (its share of the distance), each foot's CoP offset by the same amount and kept in its
   sole, the yaw moment shared like the force;
3. the joint torques ``tau[joints] - sum_i J_i[:, joints]^T F_i`` (eq. 8, ``tau = J^T F``).

Ankle CoP control (paper III.B): each loaded foot's CoP measured from its ankle F/T is driven to
the foot's share of the desired CoP by an extra ankle torque ``k f_z e`` (pitch) and
``-k f_z e`` (roll), ``e`` the CoP error in sole axes: a positive ankle pitch torque presses
the toe down and moves the CoP forward, a positive roll torque moves it to -y.

Sides are indexed 0 = right, 1 = left throughout.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from firmware_py.estimation.quaternion import rotation_from_quaternion
from firmware_py.model import RobotModel
from firmware_py.walking.config import AnkleConfig

LOCAL_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
SIDES = ("right", "left")


class DynamicsFeedforward:
    """Preallocated feed-forward of one robot (see the module docstring)."""

    def __init__(self, model: RobotModel, ankle: AnkleConfig,
                 foot_half_extent_m: tuple[float, float]) -> None:
        self.model = model
        self.ankle = ankle
        self.foot_half_extent_m = foot_half_extent_m
        nv = model.nv
        self.q = model.neutral_configuration()
        self.v = np.zeros(nv)
        self.a = np.zeros(nv)
        self.tau = np.zeros(nv)
        self.jacobians = np.zeros((2, 6, nv))
        self.sole_position = np.zeros((2, 3))
        self.sole_rotation = np.zeros((2, 3, 3))
        self.wrench = np.zeros((2, 6))  # ground on foot at the sole centre, world axes
        self.cop_target_in_world = np.zeros((2, 2))  # each foot's share of the CoP
        self.force_share = np.zeros(2)
        self.cop_dynamics_in_world = np.zeros(2)  # CoP of the total contact wrench
        self._sole_ids = [model.sole_frame_id[s] for s in SIDES]
        d = model.description
        legs = {leg.side: leg for leg in d.legs}
        names = d.joint_names
        self.ankle_pitch_index = [names.index(legs[s].joints[4]) for s in SIDES]
        self.ankle_roll_index = [names.index(legs[s].joints[5]) for s in SIDES]
        self._v_index = model.index.v_index
        # Views made once (a slice is a new array object each time it is taken).
        self._sole_views = [model.placement_views(frame) for frame in self._sole_ids]
        self._jacobian_rows = [self.jacobians[0], self.jacobians[1]]
        self._jacobian_base_t = [j[:, 0:6].T for j in self._jacobian_rows]
        self._tau_base = self.tau[0:6]
        self._q_position, self._q_quaternion = self.q[0:3], self.q[3:7]
        self._v_linear, self._v_angular, self._a_linear = self.v[0:3], self.v[3:6], self.a[0:3]
        self._rotation = np.zeros((3, 3))
        self._jt_f = np.zeros(nv)

    def set_state(
        self,
        pelvis_position_in_world_m: np.ndarray,
        joint_position_rad: np.ndarray,
        joint_velocity_rad_s: np.ndarray,
        quaternion_pelvis_to_world_xyzw: np.ndarray,
        angular_velocity_in_world_rad_s: np.ndarray,
        linear_velocity_in_world_m_s: np.ndarray,
    ) -> None:
        """The measured configuration. The pelvis position does not change the dynamics
        (uniform gravity); it places the soles and CoPs in world."""
        q, v = self.q, self.v
        np.copyto(self._q_position, pelvis_position_in_world_m)
        np.copyto(self._q_quaternion, quaternion_pelvis_to_world_xyzw)
        index = self.model.index
        index.joints_into_q(joint_position_rad, q)
        index.joints_into_v(joint_velocity_rad_s, v)
        # Scalar maths into a preallocated matrix: a pin.Quaternion per cycle leaves blocks
        # alive (seen by the allocation test).
        x, y, z, w = self._q_quaternion.tolist()
        rotation_from_quaternion(w, x, y, z, self._rotation)
        np.matmul(linear_velocity_in_world_m_s, self._rotation, out=self._v_linear)
        np.matmul(angular_velocity_in_world_rad_s, self._rotation, out=self._v_angular)

    def compute(
        self,
        base_acceleration_in_world_m_s2: np.ndarray,
        joint_acceleration_rad_s2: np.ndarray,
        support: int,
        tau_out_nm: np.ndarray,
    ) -> np.ndarray:
        """Joint feed-forward torques [N m] (Strider order) into ``tau_out_nm``.

        ``support``: 0 right foot only, 1 left foot only, 2 both feet.
        """
        model, data, q = self.model.model, self.model.data, self.q
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        jacobians, tau, wrench = self._jacobian_rows, self.tau, self.wrench
        for i, frame in enumerate(self._sole_ids):
            np.copyto(jacobians[i], pin.getFrameJacobian(model, data, frame, LOCAL_WORLD_ALIGNED))
            translation, rotation = self._sole_views[i]
            np.copyto(self.sole_position[i], translation)
            np.copyto(self.sole_rotation[i], rotation)
        # ``a``: the base's angular rows stay zero (set once); the rest is overwritten here.
        np.matmul(base_acceleration_in_world_m_s2, self._rotation, out=self._a_linear)
        self.a[self._v_index] = joint_acceleration_rad_s2
        np.copyto(tau, pin.rnea(model, data, q, self.v, self.a))
        # The whole base wrench as if carried by one sole: the stance foot, or the right foot
        # in double support before the split.
        stance = 1 if support == 1 else 0
        other = 1 - stance
        solve_into(self._jacobian_base_t[stance], self._tau_base, wrench[stance])
        wrench[other].fill(0.0)
        self.force_share[stance], self.force_share[other] = 1.0, 0.0
        self._cop_of(stance, wrench[stance], self.cop_dynamics_in_world)
        if support == 2:
            self._split(stance, other)
        else:
            self.cop_target_in_world[stance] = self.cop_dynamics_in_world
            self.cop_target_in_world[other] = self.sole_position[other, 0:2]
        # Right foot first, then left. In single support the unloaded foot's zero wrench is
        # left out: its J^T F is zero (the Jacobian is finite) and changes no torque.
        for side in (0, 1) if support == 2 else (stance,):
            np.matmul(wrench[side], jacobians[side], out=self._jt_f)
            np.subtract(tau, self._jt_f, out=tau)
        self.model.index.joints_from_v(tau, tau_out_nm)
        return tau_out_nm

    def _cop_of(self, side: int, wrench: np.ndarray, out: np.ndarray) -> None:
        """CoP [m] on the sole plane of a wrench at sole ``side`` (the sole centre if unloaded)."""
        # Python floats: the same IEEE double arithmetic as numpy scalars, without their cost.
        px, py, _ = self.sole_position[side].tolist()
        _, _, fz, mx, my, _ = wrench.tolist()
        if fz > 1e-6:
            out[0] = px - my / fz
            out[1] = py + mx / fz
        else:
            out[0], out[1] = px, py

    def _split(self, first: int, second: int) -> None:
        """Share the total wrench (now all on ``first``) between both feet by its CoP."""
        # Python floats throughout (bit for bit the numpy scalar arithmetic they replace),
        # each array written once.
        fx, fy, fz, _, _, yaw_total = self.wrench[first].tolist()
        soles = self.sole_position.tolist()
        pa, pb = soles[first], soles[second]
        u = self.cop_dynamics_in_world.tolist()
        share_b = cop_distance_share(u, pa, pb)
        ex, ey = pb[0] - pa[0], pb[1] - pa[1]
        share_a = 1.0 - share_b
        off_x = u[0] - (pa[0] + share_b * ex)
        off_y = u[1] - (pa[1] + share_b * ey)
        hx, hy = self.foot_half_extent_m
        dx, dy = min(max(off_x, -hx), hx), min(max(off_y, -hy), hy)
        rows, targets = [[], []], [[], []]
        yaw_feet = 0.0
        for side, share, p in ((first, share_a, pa), (second, share_b, pb)):
            targets[side] = [p[0] + dx, p[1] + dy]
            w0, w1, w2 = share * fx, share * fy, share * fz
            w5 = dx * w1 - dy * w0
            rows[side] = [w0, w1, w2, dy * w2, -dx * w2, w5]
            # Yaw moment of this foot's force about the first sole (where the total is).
            rx, ry = p[0] - pa[0], p[1] - pa[1]
            yaw_feet += w5 + rx * w1 - ry * w0
        residual = yaw_total - yaw_feet
        rows[first][5] += share_a * residual
        rows[second][5] += share_b * residual
        self.wrench[:] = rows
        self.cop_target_in_world[:] = targets
        self.force_share[first], self.force_share[second] = share_a, share_b

    def ankle_cop_feedback(
        self,
        cop_measured_in_world: np.ndarray,
        foot_loaded: np.ndarray,
        tau_inout_nm: np.ndarray,
    ) -> None:
        """Add the ankle torques that move each loaded foot's measured CoP (rows: right, left;
        world x, y [m]) to its target (see the module docstring) to ``tau_inout_nm``."""
        k, limit = self.ankle.cop_gain, self.ankle.cop_error_limit_m
        if k == 0.0:
            return
        for side in (0, 1):
            fz = self.wrench[side, 2]
            if fz < self.ankle.min_force_n or not foot_loaded[side]:
                continue
            ex = self.cop_target_in_world[side, 0] - cop_measured_in_world[side, 0]
            ey = self.cop_target_in_world[side, 1] - cop_measured_in_world[side, 1]
            r = self.sole_rotation[side]
            # The error in sole axes (the sole is close to level).
            sx = r[0, 0] * ex + r[1, 0] * ey
            sy = r[0, 1] * ex + r[1, 1] * ey
            sx = min(max(sx, -limit), limit)
            sy = min(max(sy, -limit), limit)
            tau_inout_nm[self.ankle_pitch_index[side]] += k * fz * sx
            tau_inout_nm[self.ankle_roll_index[side]] -= k * fz * sy


def cop_distance_share(point: Sequence[float], a: Sequence[float], b: Sequence[float]) -> float:
    """Fraction in [0, 1] of the way from ``a`` to ``b`` (x, y) at which ``point`` projects."""
    ex, ey = b[0] - a[0], b[1] - a[1]
    length2 = ex * ex + ey * ey
    if length2 <= 0.0:
        return 0.5
    share = ((point[0] - a[0]) * ex + (point[1] - a[1]) * ey) / length2
    return min(max(share, 0.0), 1.0) if math.isfinite(share) else 0.5


def solve_into(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> np.ndarray:
    """``x`` with ``a x = b`` (square ``a``, vector ``b``) into ``out``; LinAlgError if ``a``
    is singular.

    The LAPACK solve (``gesv``) of :func:`numpy.linalg.solve` itself, called without that
    function's checks, conversions and new result array (most of its cost for a 6 x 6
    system): the same numbers. A singular system (or a non-finite input) leaves
    a non-finite result and is then solved again by :func:`numpy.linalg.solve`, which
    raises its LinAlgError (or returns what it returns) as before.
    """
    if _SOLVE1 is not None:
        with np.errstate(invalid="ignore"):  # a singular system is judged below, not warned
            _SOLVE1(a, b, out=out)  # float64 in: numpy picks the "dd->d" loop itself
        if math.isfinite(sum(out.tolist())):  # a non-finite entry makes the sum non-finite
            return out
    np.copyto(out, np.linalg.solve(a, b))
    return out


#: numpy.linalg.solve's gufunc for one right-hand side (private: without it, solve itself).
_SOLVE1 = getattr(getattr(np.linalg, "_umath_linalg", None), "solve1", None)
