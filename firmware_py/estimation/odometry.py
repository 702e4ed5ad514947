"""Leg forward kinematics and stance-foot odometry for the floating base.

The pelvis orientation comes from the attitude filter and the joint angles from the encoders;
what is missing is the pelvis position. Forward kinematics with the pelvis at the world origin
(and the estimated orientation) gives every frame relative to it: ``p_f = p_base + r_f``. A
stance foot does not move while it is in contact, so its sole stays where it landed, at its
anchor ``a_i``, and ``p_base = a_i - r_i``; in double support the feet's estimates are averaged
with weights (their vertical forces above the lift-off threshold, so a foot fades out smoothly
as it unloads). When a foot touches down, its anchor is latched from the current estimate (the
base from the feet that were already standing), so the base does not jump at a support switch.
A lightly loaded foot can still slide (a landing foot skids a few millimetres, a bounce unloads
the stance foot for a cycle), and its anchor would then disagree with the loaded foot's; as the
weight moves over, the base would follow that disagreement, a few millimetres lost at every
support switch. So after each update every standing foot's anchor is pulled towards where the
kinematics from the base put it, by ``1 - w_i / w_max`` (``w_max`` the most loaded foot's
weight): the most loaded foot's anchor stays, a barely loaded one follows the base, and equal
loads keep both. With no foot in contact (a landing's bounce unloads both F/T sensors for a few
cycles while the robot moves on at walking speed) the base follows the feet that stood last,
with their last weights: those soles are still on the ground, and holding the base instead
moved the soles' estimates back by the distance walked (7 mm in one 25 ms bounce), which the
next touchdown then latched into its anchor. At the first update both soles are put on the
ground around the configured midpoint (the world frame's definition).

All outputs are preallocated arrays, rewritten in place; foot rows are ``LEFT`` = 0,
``RIGHT`` = 1 (:mod:`firmware_py.estimation.contact`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from firmware_py.estimation.config import OdometryConfig
from firmware_py.estimation.contact import LEFT, RIGHT, SIDES, FootContacts
from firmware_py.model import RobotModel


class LegOdometry:
    """The floating-base configuration from joints, attitude and foot contacts.

    After :meth:`update`: ``q`` (pinocchio configuration with the estimated pelvis pose),
    ``base_position_in_world_m``, ``com_in_world_m`` (kinematic CoM), per foot
    ``sole_in_world_m[i]``, ``ft_in_world_m[i]`` and ``rotation_ft_to_world[i]`` (F/T sensor
    frame), and ``anchor_in_world_m[i]`` (where foot i landed, valid while in contact).
    Rates from the joint velocities and the gyro, which need no base velocity:
    ``com_velocity_relative_m_s`` (the CoM's velocity if the pelvis origin stood still; add
    the pelvis origin's velocity for the true one) and ``com_minus_imu_rate_m_s`` (d/dt of
    CoM - IMU position), world axes.

    Runs pinocchio's kinematics on ``model.data`` (it owns that data during the update).
    """

    def __init__(self, model: RobotModel, config: OdometryConfig) -> None:
        self.model = model
        self.config = config
        self._sole_ids = tuple(model.sole_frame_id[side] for side in SIDES)
        self._ft_ids = tuple(model.ft_frame_id[side] for side in SIDES)
        self.q = model.neutral_configuration()
        self.base_position_in_world_m = np.zeros(3)
        self.com_in_world_m = np.zeros(3)
        self.sole_in_world_m = np.zeros((2, 3))
        self.ft_in_world_m = np.zeros((2, 3))
        self.rotation_ft_to_world = np.zeros((2, 3, 3))
        self.anchor_in_world_m = np.zeros((2, 3))
        self._sole_relative_m = np.zeros((2, 3))
        self._estimate_m = np.zeros(3)
        # The feet that stood last and their shares of the weight (sum 1): the support while
        # no foot is in contact. All zero before any foot has stood.
        self._last_support = [0.0, 0.0]
        self._imu_id = model.imu_frame_id
        self._v_relative = np.zeros(model.nv)
        self._omega_in_world = np.zeros(3)
        self.com_velocity_relative_m_s = np.zeros(3)
        self.com_minus_imu_rate_m_s = np.zeros(3)
        self.initialised = False
        # pinocchio's placements and CoM as views (its memory, no binding call per read) and
        # the outputs as memoryviews (element writes of Python floats, byte copies).
        self._imu_in_base_m = model.placement_views(self._imu_id)[0]
        self._pelvis_rotation = model.placement_views(model.pelvis_frame_id)[1]
        self._sole_views = tuple(model.placement_views(i)[0] for i in self._sole_ids)
        self._ft_views = tuple(model.placement_views(i) for i in self._ft_ids)
        self._com_in_base_m, self._com_velocity = model.com_views()
        self._q_index, self._v_index = model.index.q_index, model.index.v_index
        self._q_out = memoryview(self.q)
        self._v_out = memoryview(self._v_relative)
        self._relative_out = memoryview(self._sole_relative_m.reshape(-1))
        self._sole_bytes = tuple(memoryview(view) for view in self._sole_views)
        self._com_velocity_bytes = memoryview(self._com_velocity)
        self._com_velocity_out = memoryview(self.com_velocity_relative_m_s)
        self._base_out = memoryview(self.base_position_in_world_m)
        self._estimate_out = memoryview(self._estimate_m)
        self._sole_out = memoryview(self.sole_in_world_m.reshape(-1))
        self._ft_out = tuple(memoryview(row) for row in self.ft_in_world_m)
        self._ft_rotation_out = tuple(self.rotation_ft_to_world)  # row views, made once
        self._anchor_rows = tuple(self.anchor_in_world_m)  # row views, made once
        self._anchor_out = tuple(memoryview(row) for row in self._anchor_rows)
        self._com_out = memoryview(self.com_in_world_m)

    def reset(self) -> None:
        """Forget the anchors: the next update places the feet as at start-up."""
        self.initialised = False
        self._last_support[0] = self._last_support[1] = 0.0

    def update(
        self,
        joint_positions_rad: np.ndarray,
        joint_velocities_rad_s: np.ndarray,
        pelvis_quaternion_wxyz: np.ndarray,
        pelvis_angular_velocity_rad_s: np.ndarray,
        contacts: FootContacts,
    ) -> None:
        """Kinematics of this cycle; ``contacts`` must already hold this cycle's states.

        ``pelvis_angular_velocity_rad_s`` is in pelvis axes (the IMU's, bias removed).
        """
        q, v = self._q_out, self._v_out
        # pinocchio's free-flyer quaternion is (x, y, z, w).
        w, x, y, z = pelvis_quaternion_wxyz.tolist()
        q[0] = q[1] = q[2] = 0.0
        q[3], q[4], q[5], q[6] = x, y, z, w
        self.q[self._q_index] = joint_positions_rad  # model.index.joints_into_q, inlined
        # The base origin held still (linear velocity 0), rotating at the measured rate.
        wx, wy, wz = pelvis_angular_velocity_rad_s.tolist()
        v[0] = v[1] = v[2] = 0.0
        v[3], v[4], v[5] = wx, wy, wz
        self._v_relative[self._v_index] = joint_velocities_rad_s  # joints_into_v, inlined
        model, data = self.model.model, self.model.data
        pin.centerOfMass(model, data, self.q, self._v_relative, False)
        pin.updateFramePlacements(model, data)
        self._relative_rates(wx, wy, wz)
        relative = self._relative_out
        left, right = self._sole_bytes
        relative[0:3] = left
        relative[3:6] = right
        # The soles' relative positions as Python floats once, for the steps below.
        soles = self._sole_relative_m.tolist()
        if not self.initialised:
            self._place_on_ground()
            self.initialised = True
            base = self.base_position_in_world_m.tolist()
        else:
            base = self._base_from_stance(contacts, soles)
            for i in (LEFT, RIGHT):
                if contacts.touched_down[i]:
                    np.add(
                        self._sole_relative_m[i],
                        self.base_position_in_world_m,
                        out=self.anchor_in_world_m[i],
                    )
            self._lighter_feet_follow(contacts, soles, base)
        self._write_outputs(soles, base)

    def _relative_rates(self, wx: float, wy: float, wz: float) -> None:
        """CoM velocity with the base origin held, and the rate of (CoM - IMU) [m/s], from the
        pelvis rate ``(wx, wy, wz)`` in pelvis axes [rad/s]."""
        self._com_velocity_out[:] = self._com_velocity_bytes  # np.copyto's bytes
        # The IMU point moves with the pelvis: omega_world x (p_imu - p_base). Python floats:
        # numpy's matmul of the column-major rotation (a plain sum from 0.0 in index order, no
        # BLAS) and the scalar maths, bit for bit, without a numpy call per operation.
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = self._pelvis_rotation.tolist()
        ox = 0.0 + r00 * wx + r01 * wy + r02 * wz
        oy = 0.0 + r10 * wx + r11 * wy + r12 * wz
        oz = 0.0 + r20 * wx + r21 * wy + r22 * wz
        omega = self._omega_in_world
        omega[0], omega[1], omega[2] = ox, oy, oz
        rx, ry, rz = self._imu_in_base_m.tolist()
        cx, cy, cz = self._com_velocity.tolist()
        rate = self.com_minus_imu_rate_m_s
        rate[0] = cx - (oy * rz - oz * ry)
        rate[1] = cy - (oz * rx - ox * rz)
        rate[2] = cz - (ox * ry - oy * rx)

    def _place_on_ground(self) -> None:
        """Base such that the soles' midpoint is at the configured xy, lowest sole on ground."""
        rel = self._sole_relative_m
        base = self.base_position_in_world_m
        midpoint = self.config.initial_feet_midpoint_xy_m
        base[0] = midpoint[0] - 0.5 * float(rel[LEFT, 0] + rel[RIGHT, 0])
        base[1] = midpoint[1] - 0.5 * float(rel[LEFT, 1] + rel[RIGHT, 1])
        base[2] = self.config.ground_height_m - min(float(rel[LEFT, 2]), float(rel[RIGHT, 2]))
        np.add(rel, base, out=self.anchor_in_world_m)

    def _base_from_stance(
        self, contacts: FootContacts, soles: list[list[float]]
    ) -> list[float] | tuple[float, float, float]:
        """Weighted mean of ``anchor_i - r_i`` over the feet standing since before this cycle,
        into ``base_position_in_world_m`` and returned as Python floats [m]; ``soles`` the
        ``r_i`` (``_sole_relative_m`` as Python floats).

        Feet that touched down just now have no anchor yet; with none standing, the feet that
        stood last, with their last shares; before any foot has stood, the base is held.
        """
        # the flags and weights as locals: read twice per foot
        in_contact, touched_down, weights = (contacts.in_contact, contacts.touched_down,
                                             contacts.support_weight)  # fmt: skip
        last = self._last_support
        standing_left = in_contact[LEFT] and not touched_down[LEFT]
        standing_right = in_contact[RIGHT] and not touched_down[RIGHT]
        if standing_left or standing_right:
            wl = weights[LEFT] if standing_left else 0.0
            wr = weights[RIGHT] if standing_right else 0.0
            total = wl + wr
            if total > 0.0:
                last[LEFT], last[RIGHT] = wl / total, wr / total
            else:  # equal shares when every standing foot is at the lift-off force
                count = 2.0 if standing_left and standing_right else 1.0
                last[LEFT] = 1.0 / count if standing_left else 0.0
                last[RIGHT] = 1.0 / count if standing_right else 0.0
        elif last[LEFT] == 0.0 and last[RIGHT] == 0.0:
            self._estimate_m[:] = 0.0
            return self.base_position_in_world_m.tolist()
        anchors = self.anchor_in_world_m.tolist()
        ex = ey = ez = 0.0
        for i in (LEFT, RIGHT):
            w = last[i]
            if w > 0.0:
                a, r = anchors[i], soles[i]
                ex += w * (a[0] - r[0])
                ey += w * (a[1] - r[1])
                ez += w * (a[2] - r[2])
        estimate = self._estimate_out
        estimate[0], estimate[1], estimate[2] = ex, ey, ez
        self._base_out[:] = estimate  # np.copyto's bytes
        return ex, ey, ez

    def _lighter_feet_follow(self, contacts: FootContacts, soles: list[list[float]],
                             base: list[float] | tuple[float, float, float]) -> None:
        """Pull each standing foot's anchor towards ``base + r_i`` by ``1 - w_i / w_max``
        (``soles`` the ``r_i`` and ``base`` the base position as Python floats [m])."""
        in_contact, weights = contacts.in_contact, contacts.support_weight
        heaviest = 0.0
        for i in (LEFT, RIGHT):
            if in_contact[i]:  # max(heaviest, w) as the builtin's comparison, no call
                heaviest = weights[i] if weights[i] > heaviest else heaviest
        if heaviest <= 0.0:
            return  # every standing foot at the lift-off force: nothing to prefer
        bx, by, bz = base
        for i in (LEFT, RIGHT):
            if not in_contact[i]:
                continue
            gain = 1.0 - weights[i] / heaviest
            if gain <= 0.0:
                continue
            (ax, ay, az), (rx, ry, rz) = self._anchor_rows[i].tolist(), soles[i]
            anchor = self._anchor_out[i]
            anchor[0] = ax + gain * ((bx + rx) - ax)
            anchor[1] = ay + gain * ((by + ry) - ay)
            anchor[2] = az + gain * ((bz + rz) - az)

    def _write_outputs(self, soles: list[list[float]],
                       base: list[float] | tuple[float, float, float]) -> None:
        """Every frame position = relative position + base; q gets the base translation
        (``soles`` and ``base`` as in :meth:`_lighter_feet_follow`)."""
        bx, by, bz = base
        self._q_out[0:3] = self._base_out
        # Python floats: the same additions as numpy's broadcast ``out=`` adds, element by
        # element, without their calls.
        (lx, ly, lz), (rx, ry, rz) = soles
        sole = self._sole_out
        sole[0], sole[1], sole[2] = lx + bx, ly + by, lz + bz
        sole[3], sole[4], sole[5] = rx + bx, ry + by, rz + bz
        for i in (LEFT, RIGHT):
            translation, rotation = self._ft_views[i]
            tx, ty, tz = translation.tolist()
            ft = self._ft_out[i]
            ft[0], ft[1], ft[2] = tx + bx, ty + by, tz + bz
            # column-major -> row-major: np.copyto's copy, by item assignment (a third of
            # copyto's cost)
            self._ft_rotation_out[i][...] = rotation
        cx, cy, cz = self._com_in_base_m.tolist()
        com = self._com_out
        com[0], com[1], com[2] = cx + bx, cy + by, cz + bz
