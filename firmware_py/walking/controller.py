"""The whole-body walking controller (runtime ``Controller``): the inner loops of paper Fig. 7.

Every 5 ms cycle, on the planner's schedule (shared with :class:`WalkingPlanner`):

1. the schedule is advanced (touchdown by time and ankle F/T contact); a touchdown latches the
   landed sole, a new single support starts a swing, a re-timed plan re-times it
   (:class:`~firmware_py.walking.feet.FeetTargets`);
2. DCM tracking: the CoP command is eq. 5 for the plan and the measured DCM, clamped to the
   support (:func:`~firmware_py.walking.tracking.walking_cop_command`, the LIP walker's law);
3. CoP loop and CoM integrator (:class:`~firmware_py.walking.com.ComIntegrator`) -> the CoM
   reference, and the pelvis placed under it (:class:`~firmware_py.walking.com.PelvisPlacement`);
4. the analytic leg IK (:class:`~firmware_py.walking.ik.LegIk`): stance legs from the reference
   pelvis (upright), the swing leg from the measured pelvis pose (blended in over the first part
   of the swing; or the reference pose turned to the measured heading) so the sole reaches its
   brick whatever the trunk does; reference rates by
   differences (:class:`~firmware_py.walking.differences.ReferenceDifferentiator`);
5. dynamics feed-forward at the measured posture, with the pelvis accelerating as the CoM
   reference less the CoM offset's own acceleration (the swing leg moving under the pelvis), its
   contact CoP kept inside the support through the CoM acceleration, and the ankle CoP feedback
   (:class:`~firmware_py.walking.dynamics.DynamicsFeedforward`);
6. the joint loop (:class:`~firmware_py.walking.joint.JointLoop`) -> goal currents [A].

The arms hold the standing posture. The support height is read once, at the first cycle, from
the CoM estimate and the kinematics (every foothold is at that height: the paper's bricks).
Wiring: ``planner = WalkingPlanner(config); controller = WalkingController(planner, model)``;
the executive calls ``planner.plan`` at 10 Hz and on a push, ``controller.compute`` every cycle.
"""

from __future__ import annotations

import numpy as np

from firmware_py.lip.reference import PhaseKind
from firmware_py.lipsim.controller import StepPlan
from firmware_py.model import RobotModel
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.walking.com import ComIntegrator, PelvisPlacement
from firmware_py.walking.differences import ReferenceDifferentiator
from firmware_py.walking.dynamics import DynamicsFeedforward
from firmware_py.walking.feet import FeetTargets
from firmware_py.walking.ik import LegGeometry, LegIk
from firmware_py.walking.joint import JointLoop
from firmware_py.walking.kinematics import (
    MeasuredKinematics,
    blend_pelvis_pose,
    heading_quaternion,
)
from firmware_py.walking.measured import MeasuredState
from firmware_py.walking.planner import WalkingPlanner
from firmware_py.walking.standing import StandingController
from firmware_py.walking.tracking import walking_cop_command

__all__ = ["StandingController", "WalkingController"]

SIDES = ("right", "left")
UPRIGHT_XYZW = np.array([0.0, 0.0, 0.0, 1.0])
BOTH_FEET = 2


class WalkingController:
    """Walking on the planner's footholds and timing (see the module docstring)."""

    def __init__(self, planner: WalkingPlanner, model: RobotModel | None = None,
                 attitude: object | None = None) -> None:
        """``attitude``: the source of the pelvis attitude and rate (see
        :class:`~firmware_py.walking.measured.MeasuredState`; None: the raw IMU)."""
        self.planner = planner
        self.config = c = planner.config
        self.model = model if model is not None else RobotModel()
        d = self.model.description
        count = len(d.joint_names)
        legs = {leg.side: leg for leg in d.legs}
        self.leg_ik = [LegIk(LegGeometry.from_leg(legs[s], self.config.knee_min_rad))
                       for s in SIDES]
        self.leg_index = [np.array([d.joint_names.index(n) for n in legs[s].joints])
                          for s in SIDES]
        self.measured = MeasuredState(attitude)
        self.kinematics = MeasuredKinematics(self.model)
        self.feet = FeetTargets(c.swing, c.gait.cop_half_extent_m)
        self.com = ComIntegrator(c.com, c.omega, c.lip.mass_kg)
        self.pelvis = PelvisPlacement(self.model)
        half = c.gait.foot_size_m
        self.dynamics = DynamicsFeedforward(self.model, c.ankle, (0.5 * half[0], 0.5 * half[1]))
        self.joint_loop = JointLoop(d, c.joints)
        self.joint_rates = ReferenceDifferentiator(count, c.acceleration_filter_s,
                                                   c.joint_acceleration_limit_rad_s2)
        self.offset_rates = ReferenceDifferentiator(3, c.acceleration_filter_s)
        self.position_ref_rad = np.array(d.standing_positions())
        self.torque_ff_nm = np.zeros(count)
        self.pelvis_position_m = np.zeros(3)  # reference, under the CoM reference
        self.pelvis_measured_m = np.zeros(3)
        self.pelvis_acceleration = np.zeros(3)
        self._pelvis_swing_m = np.zeros(3)
        self._rotation_swing = np.eye(3)
        self._heading_xyzw = np.array([0.0, 0.0, 0.0, 1.0])
        self._upright = np.eye(3)
        self._soles_measured_m = np.zeros((2, 3))
        self._leg_q = np.zeros(6)
        self._cop_correction = np.zeros(3)
        self._last_phase_index = -1
        self._started = False
        self.cop_command_in_world = (0.0, 0.0)
        self.cop_nominal_in_world = (0.0, 0.0)
        self.cop_corrections = 0
        #: Leg-cycles whose sole target was out of the leg's reach (the IK clamped the
        #: hip-ankle distance), and those of them on the swing leg.
        self.ik_clamped = 0
        self.ik_clamped_swing = 0

    @property
    def swing_phase(self) -> float:
        """Path parameter of the swing in [0, 1] (0 outside single support)."""
        return self.feet.swing_phase

    def compute(self, state: RobotState, command_out: JointCommand, dt_s: float) -> None:
        """Write this cycle's goal currents [A] (runtime ``Controller``)."""
        c, m, est, joints = self.config, self.measured, state.estimate, state.joints
        m.update(state, c.touchdown.contact_force_n)
        if not self._started:
            self._begin(state)
        now = m.time_s
        schedule = self.planner.schedule
        schedule.advance(now, m.foot_loaded)
        phase = schedule.phase
        changed = schedule.phase_index != self._last_phase_index
        if changed:
            self._on_phase_change(state)
        dcm = (float(est.dcm_in_world_m[0]), float(est.dcm_in_world_m[1]))
        plan = schedule.step_plan
        if plan is not None and plan.touchdown_time_s < now + dt_s:
            # Waiting for the contact past the planned touchdown: eq. 5 over one period.
            plan = StepPlan(now + dt_s, plan.dcm_target_in_world, plan.source)
        cop, nominal = walking_cop_command(phase, schedule.time_in_phase(now), now, dcm, plan,
                                           self.planner.walk_config, c.ds_horizon_s)
        self.cop_command_in_world, self.cop_nominal_in_world = cop, nominal
        cop_meas = (float(est.cop_measured_in_world_m[0]), float(est.cop_measured_in_world_m[1]))
        self.com.step(cop, cop_meas, est.com_position_in_world_m, est.com_velocity_in_world_m_s,
                      self.feet.support_height_m + c.lip.com_height_m, dt_s)
        soles = self.feet.update(schedule, now)
        self.pelvis.place(self.com.position, self.pelvis_position_m)
        self.kinematics.pelvis_in_world(joints.position_rad, m.quaternion_xyzw,
                                        est.com_position_in_world_m, self.pelvis_measured_m)
        swinging = schedule.swing_side if phase.kind is PhaseKind.SINGLE else -1
        self.leg_references(soles, swinging)
        self._rates(changed, dt_s)
        support = BOTH_FEET if phase.kind is not PhaseKind.SINGLE else schedule.stance_side
        self.dynamics.set_state(self.pelvis_measured_m, joints.position_rad,
                                joints.velocity_rad_s, m.quaternion_xyzw,
                                m.angular_velocity_in_world_rad_s, est.com_velocity_in_world_m_s)
        self.dynamics.compute(self.pelvis_acceleration, self.joint_rates.acceleration, support,
                              self.torque_ff_nm)
        self._keep_cop_in_support(support, dt_s)
        self.dynamics.ankle_cop_feedback(m.cop_feet_in_world_m, m.foot_loaded, self.torque_ff_nm)
        self.joint_loop.compute(self.position_ref_rad, self.joint_rates.velocity,
                                self.torque_ff_nm, joints.position_rad, joints.velocity_rad_s,
                                command_out.goal_current_a)

    def _begin(self, state: RobotState) -> None:
        """First cycle: both soles latched where they stand, the integrator from the estimate."""
        est = state.estimate
        self.kinematics.soles_in_world(state.joints.position_rad, self.measured.quaternion_xyzw,
                                       est.com_position_in_world_m, self._soles_measured_m)
        self.feet.latch(self._soles_measured_m, (0, 1))
        self.feet.support_height_m = float(min(self._soles_measured_m[:, 2]))
        self.com.reset(est.com_position_in_world_m, est.com_velocity_in_world_m_s,
                       self.feet.support_height_m + self.config.lip.com_height_m)
        np.copyto(self.pelvis.offset_m, self.kinematics.com_model_m)
        self._started = True

    def _on_phase_change(self, state: RobotState) -> None:
        """A touchdown latches the landed sole; the support region follows the phase."""
        schedule = self.planner.schedule
        previous = self._last_phase_index
        self._last_phase_index = schedule.phase_index
        if previous >= 0 and self.planner.reference.phases[previous].kind is PhaseKind.SINGLE:
            self.kinematics.soles_in_world(state.joints.position_rad,
                                           self.measured.quaternion_xyzw,
                                           state.estimate.com_position_in_world_m,
                                           self._soles_measured_m)
            self.feet.latch(self._soles_measured_m, (self.feet.swing_side,))
        self.feet.update_region(schedule)

    def leg_references(self, soles: np.ndarray, swinging: int) -> None:
        """Joint references of both legs; then the CoM offset of that reference posture."""
        ref = self.position_ref_rad
        for side in (0, 1):
            if side == swinging:
                swing = self.config.swing
                u = min(self.feet.swing_phase / swing.measured_pelvis_phase, 1.0)
                weight = u * u * (3.0 - 2.0 * u)
                if swing.measured_pelvis:
                    blend_pelvis_pose(weight, self.pelvis_position_m, self.pelvis_measured_m,
                                      self.measured.quaternion_xyzw, self._pelvis_swing_m,
                                      self._rotation_swing)
                else:
                    # The reference position, turned to the measured heading (or upright).
                    heading_quaternion(self.measured.quaternion_xyzw, self._heading_xyzw)
                    blend_pelvis_pose(weight if swing.measured_heading else 0.0,
                                      self.pelvis_position_m, self.pelvis_position_m,
                                      self._heading_xyzw, self._pelvis_swing_m,
                                      self._rotation_swing)
                pelvis, rotation = self._pelvis_swing_m, self._rotation_swing
            else:
                pelvis, rotation = self.pelvis_position_m, self._upright
            clamped = self.leg_ik[side].solve(pelvis, rotation, soles[side], self._upright,
                                              self._leg_q)
            self.ik_clamped += int(clamped)
            self.ik_clamped_swing += int(clamped and side == swinging)
            ref[self.leg_index[side]] = self._leg_q
        self.pelvis.update_offset(self.pelvis_position_m, UPRIGHT_XYZW, ref)

    def _rates(self, phase_changed: bool, dt_s: float) -> None:
        """Reference rates, and the pelvis acceleration for the inverse dynamics: the CoM loop's
        (so the contact wrench has the commanded CoP) less the CoM offset's. The anchoring of
        the CoM reference moves only the positions the PD holds, never this feed-forward."""
        if phase_changed:
            # A touchdown latches the landed sole where it is: its leg's references step by the
            # tracking error, which is no motion to differentiate.
            self.joint_rates.restart_velocity(self.position_ref_rad)
            self.offset_rates.restart_velocity(self.pelvis.offset_m)
        else:
            self.joint_rates.update(self.position_ref_rad, dt_s)
            self.offset_rates.update(self.pelvis.offset_m, dt_s)
        np.subtract(self.com.acceleration, self.offset_rates.acceleration,
                    out=self.pelvis_acceleration)

    def _keep_cop_in_support(self, support: int, dt_s: float) -> None:
        """If the feed-forward's contact CoP (the commanded CoP plus the swing leg's and the
        body's own dynamics) leaves the support, change the CoM acceleration so it does not:
        the CoP moves by ``-delta_acc / omega^2``. The integrator takes the same change."""
        u = self.dynamics.cop_dynamics_in_world
        point = (float(u[0]), float(u[1]))
        inside = self.feet.support_region.project(point)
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
