"""The whole-body walking controller (runtime ``Controller``): the inner loops of paper Fig. 7.

Every 5 ms cycle, on the planner's schedule (shared with :class:`WalkingPlanner`):

1. the schedule is advanced (touchdown by time and ankle F/T contact); a new single support
   starts a swing (:class:`~firmware_py.walking.swing.SwingTrajectory`), a re-timed plan re-times
   it;
2. DCM tracking: the CoP command is eq. 5 for the plan and the measured DCM, clamped to the
   support (:func:`firmware_py.lipsim.controller.cop_command`, the LIP walker's law);
3. CoP loop and CoM integrator (:class:`~firmware_py.walking.com.ComIntegrator`) -> CoM
   reference;
4. pelvis placement for that CoM, stance sole(s) on their footholds, the swing sole on its
   spline, and the analytic leg IK (:class:`~firmware_py.walking.ik.LegIk`) -> joint
   references; their velocities and (filtered) accelerations by differences;
5. dynamics feed-forward and ankle CoP feedback
   (:class:`~firmware_py.walking.dynamics.DynamicsFeedforward`);
6. the joint loop (:class:`~firmware_py.walking.joint.JointLoop`) -> goal currents [A].

The arms hold the standing posture. The support surface height is read once, at the first
cycle, from the CoM estimate and the kinematics (every foothold is at that height: the
paper's bricks). Wiring: ``planner = WalkingPlanner(config); controller =
WalkingController(planner)``; the executive calls ``planner.plan`` at 10 Hz and on a push and
``controller.compute`` every cycle.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from firmware_py.lip.reference import PhaseKind
from firmware_py.lip.regions import box_polygon, hull_of_boxes
from firmware_py.lipsim.controller import StepPlan
from firmware_py.model import RobotModel
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.walking.com import ComIntegrator, PelvisPlacement
from firmware_py.walking.differences import ReferenceDifferentiator
from firmware_py.walking.dynamics import DynamicsFeedforward
from firmware_py.walking.ik import LegGeometry, LegIk
from firmware_py.walking.joint import JointLoop
from firmware_py.walking.measured import MeasuredState
from firmware_py.walking.planner import WalkingPlanner
from firmware_py.walking.standing import StandingController
from firmware_py.walking.swing import SwingTrajectory
from firmware_py.walking.tracking import walking_cop_command

__all__ = ["StandingController", "WalkingController"]

SIDES = ("right", "left")
UPRIGHT_XYZW = np.array([0.0, 0.0, 0.0, 1.0])


class WalkingController:
    """Walking on the planner's footholds and timing (see the module docstring)."""

    def __init__(self, planner: WalkingPlanner, model: RobotModel | None = None) -> None:
        self.planner = planner
        self.config = c = planner.config
        self.model = model if model is not None else RobotModel()
        d = self.model.description
        count = len(d.joint_names)
        legs = {leg.side: leg for leg in d.legs}
        self.leg_ik = [LegIk(LegGeometry.from_leg(legs[s])) for s in SIDES]
        self.leg_index = [np.array([d.joint_names.index(n) for n in legs[s].joints])
                          for s in SIDES]
        self.com = ComIntegrator(c.com, c.omega, c.lip.mass_kg)
        self.pelvis = PelvisPlacement(self.model)
        half = c.gait.foot_size_m
        self.dynamics = DynamicsFeedforward(self.model, c.ankle, (0.5 * half[0], 0.5 * half[1]))
        self.joint_loop = JointLoop(d, c.joints)
        self.swing = SwingTrajectory(c.swing)
        self.measured = MeasuredState()
        self.posture_rad = np.array(d.standing_positions())
        self.position_ref_rad = self.posture_rad.copy()
        self.joint_rates = ReferenceDifferentiator(count, c.acceleration_filter_s,
                                                   c.joint_acceleration_limit_rad_s2)
        self.offset_rates = ReferenceDifferentiator(3, c.acceleration_filter_s)
        self.pelvis_acceleration = np.zeros(3)
        self.torque_ff_nm = np.zeros(count)
        self._leg_q = np.zeros(6)
        self.pelvis_position_m = np.zeros(3)
        self.pelvis_measured_m = np.zeros(3)
        self.pelvis_swing_m = np.zeros(3)
        self.rotation_swing = np.eye(3)
        self.rotation_upright = np.eye(3)
        self.sole_position_m = np.zeros((2, 3))
        self.sole_velocity_m_s = np.zeros(3)
        self.sole_acceleration_m_s2 = np.zeros(3)
        self.sole_stance_m = np.zeros((2, 3))  # where each foot stands, latched at contact
        self.sole_measured_m = np.zeros((2, 3))
        self._com_model = np.zeros(3)
        self._last_phase_index = -1
        self._phase_changed = False
        self._support_region = box_polygon(((-1.0, 1.0), (-1.0, 1.0)))
        self._cop_correction = np.zeros(3)
        self.cop_corrections = 0
        self.support_height_m = 0.0
        self.cop_command_in_world = (0.0, 0.0)
        self.cop_nominal_in_world = (0.0, 0.0)
        self.swing_phase = 0.0
        self.ik_clamped = 0
        self._started = False
        self._swing_step = -1
        self._swing_version = -1
        self._swing_side_of_step = 0
        self._cycles = 0

    def _begin(self, state: RobotState) -> None:
        """First cycle: both soles latched where they stand, the integrator from the estimate."""
        est = state.estimate
        self._measure_soles(state)
        self.support_height_m = float(min(self.sole_measured_m[:, 2]))
        self.sole_stance_m[:] = self.sole_measured_m
        self.com.reset(est.com_position_in_world_m, est.com_velocity_in_world_m_s,
                       self.support_height_m + self.config.lip.com_height_m)
        self.pelvis.offset_m[:] = self._com_model
        self._started = True

    def _swing_pelvis(self, quaternion_xyzw: np.ndarray) -> None:
        """The pelvis pose the swing leg's IK uses: from the reference (upright, at the CoM
        placement) at lift-off to the measured one by ``measured_pelvis_phase`` of the swing,
        with a smoothstep weight (no jump in the swing leg's references at lift-off)."""
        u = min(self.swing_phase / self.config.swing.measured_pelvis_phase, 1.0)
        w = u * u * (3.0 - 2.0 * u)
        np.subtract(self.pelvis_measured_m, self.pelvis_position_m, out=self.pelvis_swing_m)
        self.pelvis_swing_m *= w
        self.pelvis_swing_m += self.pelvis_position_m
        x, y, z = w * quaternion_xyzw[0], w * quaternion_xyzw[1], w * quaternion_xyzw[2]
        qw = 1.0 - w + w * quaternion_xyzw[3]
        n = (x * x + y * y + z * z + qw * qw) ** 0.5
        x, y, z, qw = x / n, y / n, z / n, qw / n
        r = self.rotation_swing
        r[0, 0] = 1.0 - 2.0 * (y * y + z * z)
        r[0, 1] = 2.0 * (x * y - z * qw)
        r[0, 2] = 2.0 * (x * z + y * qw)
        r[1, 0] = 2.0 * (x * y + z * qw)
        r[1, 1] = 1.0 - 2.0 * (x * x + z * z)
        r[1, 2] = 2.0 * (y * z - x * qw)
        r[2, 0] = 2.0 * (x * z - y * qw)
        r[2, 1] = 2.0 * (y * z + x * qw)
        r[2, 2] = 1.0 - 2.0 * (x * x + y * y)

    def _measure_pelvis(self, state: RobotState) -> None:
        """The pelvis origin in world [m] from the CoM estimate and the measured posture."""
        q = self.pelvis.q
        q[0:3] = 0.0
        q[3:7] = self.measured.quaternion_xyzw
        self.model.index.joints_into_q(state.joints.position_rad, q)
        com = pin.centerOfMass(self.model.model, self.pelvis.data, q)
        np.subtract(state.estimate.com_position_in_world_m, com, out=self.pelvis_measured_m)

    def _measure_soles(self, state: RobotState) -> None:
        """Where the soles are in world [m]: the CoM estimate plus the kinematics of the
        measured posture (sole - CoM of the model). An event-time computation (start, touchdown).
        """
        q = self.pelvis.q
        q[0:3] = 0.0
        q[3:7] = self.measured.quaternion_xyzw
        self.model.index.joints_into_q(state.joints.position_rad, q)
        data = self.pelvis.data
        np.copyto(self._com_model, pin.centerOfMass(self.model.model, data, q))
        pin.updateFramePlacements(self.model.model, data)
        for i, side in enumerate(SIDES):
            np.subtract(data.oMf[self.model.sole_frame_id[side]].translation, self._com_model,
                        out=self.sole_measured_m[i])
            self.sole_measured_m[i] += state.estimate.com_position_in_world_m

    def compute(self, state: RobotState, command_out: JointCommand, dt_s: float) -> None:
        """Write this cycle's goal currents [A] (runtime ``Controller``)."""
        c, m = self.config, self.measured
        m.update(state, c.touchdown.contact_force_n)
        if not self._started:
            self._begin(state)
        now = m.time_s
        schedule = self.planner.schedule
        schedule.advance(now, m.foot_loaded)
        phase = schedule.phase
        self._phase_changed = schedule.phase_index != self._last_phase_index
        if self._phase_changed:
            self._on_phase_change(state)
        elapsed = schedule.time_in_phase(now)
        est = state.estimate
        dcm = (float(est.dcm_in_world_m[0]), float(est.dcm_in_world_m[1]))
        plan = schedule.step_plan
        if plan is not None and plan.touchdown_time_s < now + dt_s:
            # Waiting for the contact past the planned touchdown: eq. 5 over one period.
            plan = StepPlan(now + dt_s, plan.dcm_target_in_world, plan.source)
        cop, nominal = walking_cop_command(phase, elapsed, now, dcm, plan,
                                           self.planner.walk_config, c.ds_horizon_s)
        self.cop_command_in_world, self.cop_nominal_in_world = cop, nominal
        cop_meas = (float(est.cop_measured_in_world_m[0]), float(est.cop_measured_in_world_m[1]))
        self.com.step(cop, cop_meas, est.com_position_in_world_m, est.com_velocity_in_world_m_s,
                      self.support_height_m + c.lip.com_height_m, dt_s)
        self._feet_targets(now)
        self.pelvis.place(self.com.position, self.pelvis_position_m)
        ref = self.position_ref_rad
        swinging = schedule.swing_side if phase.kind is PhaseKind.SINGLE else -1
        self._measure_pelvis(state)
        for side in (0, 1):
            # The swing sole is placed in world from the measured pelvis pose, so a tilted or
            # lagging trunk does not carry it off its brick; the stance legs hold the
            # reference (upright) pelvis.
            if side == swinging:
                self._swing_pelvis(m.quaternion_xyzw)
                pelvis, rotation = self.pelvis_swing_m, self.rotation_swing
            else:
                pelvis, rotation = self.pelvis_position_m, self.rotation_upright
            clamped = self.leg_ik[side].solve(pelvis, rotation, self.sole_position_m[side],
                                              self.rotation_upright, self._leg_q)
            self.ik_clamped += int(clamped)
            ref[self.leg_index[side]] = self._leg_q
        self.pelvis.update_offset(self.pelvis_position_m, UPRIGHT_XYZW, ref)
        if self._phase_changed:
            # A touchdown latches the landed sole where it is: its leg's references step by the
            # tracking error, which is no motion to differentiate.
            self.joint_rates.restart_velocity(ref)
            self.offset_rates.restart_velocity(self.pelvis.offset_m)
        else:
            self.joint_rates.update(ref, dt_s)
            self.offset_rates.update(self.pelvis.offset_m, dt_s)
        # Pelvis acceleration for the inverse dynamics: the CoM loop's acceleration (so the
        # contact wrench has the commanded CoP) less the CoM offset's (the swing leg moving
        # relative to the pelvis). The anchoring of the CoM reference to the estimate moves
        # only the positions the PD holds, never this feed-forward.
        np.subtract(self.com.acceleration, self.offset_rates.acceleration,
                    out=self.pelvis_acceleration)
        support = 2 if phase.kind is not PhaseKind.SINGLE else schedule.stance_side
        joints = state.joints
        self.dynamics.set_state(self.pelvis_measured_m, joints.position_rad,
                                joints.velocity_rad_s, m.quaternion_xyzw,
                                m.angular_velocity_in_world_rad_s, est.com_velocity_in_world_m_s)
        self.dynamics.compute(self.pelvis_acceleration, self.joint_rates.acceleration, support,
                              self.torque_ff_nm)
        self._keep_cop_in_support(support, dt_s)
        self.dynamics.ankle_cop_feedback(m.cop_feet_in_world_m, m.foot_loaded, self.torque_ff_nm)
        self.joint_loop.compute(ref, self.joint_rates.velocity, self.torque_ff_nm,
                                joints.position_rad, joints.velocity_rad_s,
                                command_out.goal_current_a)
        self._cycles += 1

    def _keep_cop_in_support(self, support: int, dt_s: float) -> None:
        """If the feed-forward's contact CoP (the commanded CoP plus the swing leg's and the
        body's own dynamics) leaves the support, change the CoM acceleration so it does not:
        the CoP moves by ``-delta_acc / omega^2``. The integrator takes the same change."""
        u = self.dynamics.cop_dynamics_in_world
        point = (float(u[0]), float(u[1]))
        inside = self._support_region.project(point)
        limit = self.config.com.cop_correction_limit_m
        ex = min(max(point[0] - inside[0], -limit), limit)
        ey = min(max(point[1] - inside[1], -limit), limit)
        if ex == 0.0 and ey == 0.0:
            return
        w2 = self.config.omega * self.config.omega
        self._cop_correction[0], self._cop_correction[1] = w2 * ex, w2 * ey
        self.pelvis_acceleration += self._cop_correction
        self.dynamics.compute(self.pelvis_acceleration, self.joint_rates.acceleration, support,
                              self.torque_ff_nm)
        self.com.add_acceleration(self._cop_correction, dt_s)
        self.cop_corrections += 1

    def _on_phase_change(self, state: RobotState) -> None:
        """At a touchdown the landed sole is latched where it is (not where it was aimed), so
        the stance legs' references do not fight the contact."""
        schedule = self.planner.schedule
        previous = self._last_phase_index
        self._last_phase_index = schedule.phase_index
        if previous >= 0 and self.planner.reference.phases[previous].kind is PhaseKind.SINGLE:
            self._measure_soles(state)
            landed = self._swing_side_of_step
            self.sole_stance_m[landed] = self.sole_measured_m[landed]
        hx, hy = self.config.gait.cop_half_extent_m
        boxes = [((x - hx, x + hx), (y - hy, y + hy))
                 for x, y in ((self.sole_stance_m[i, 0], self.sole_stance_m[i, 1]) for i in (0, 1))]
        if schedule.phase.kind is PhaseKind.SINGLE:
            self._support_region = box_polygon(boxes[schedule.stance_side])
        else:
            self._support_region = hull_of_boxes(boxes)

    def _feet_targets(self, now: float) -> None:
        """Stance soles where they were latched, the swing sole on its spline [m, world]."""
        schedule = self.planner.schedule
        phase = schedule.phase
        np.copyto(self.sole_position_m, self.sole_stance_m)
        self.swing_phase = 0.0
        if phase.kind is not PhaseKind.SINGLE or schedule.step_plan is None:
            return
        touchdown = schedule.step_plan.touchdown_time_s
        swing = schedule.swing_side
        if self._swing_step != phase.step:
            _, land = schedule.swing_footholds()
            end = np.array([*land.center_in_world, self.support_height_m])
            self.swing.start(schedule.phase_start_s, touchdown, self.sole_stance_m[swing], end)
            self._swing_step, self._swing_version = phase.step, schedule.plan_version
            self._swing_side_of_step = swing
        elif self._swing_version != schedule.plan_version:
            self.swing.retime(now, touchdown)
            self._swing_version = schedule.plan_version
        self.swing_phase = self.swing.evaluate(now, self.sole_position_m[swing],
                                               self.sole_velocity_m_s,
                                               self.sole_acceleration_m_s2)
        # The sole is on its brick: from now on a contact ends the step, whatever the plan.
        schedule.swing_complete = self.swing_phase >= 1.0
