"""The walking planner (runtime ``Planner``): the DCM plan on fixed footholds, re-timed.

Built once: the footstep plan on the bricks (:func:`firmware_py.lip.make_footstep_plan`), the DCM
reference with double-support blends (:func:`firmware_py.lip.make_dcm_reference`) and the
:class:`~firmware_py.walking.schedule.GaitSchedule` that tracks the phase.

Every call (the executive's 10 Hz slot, and at once on a detected push, ``replan_requested``):

1. the schedule is advanced to now (touchdown by time and F/T contact, see the schedule);
2. in single support with *optimized* timing, when the current plan would need an eq. 5 CoP
   beyond ``retime_cop_fraction`` of the CoP box's half-size or a push was detected within
   ``retime_after_push_s`` (the walking robot's own tracking errors of a centimetre or two
   would otherwise re-time every step, and the re-timings feed on each other), eq. 7 is solved
   for the measured DCM
   (:func:`firmware_py.lipsim.controller.step_timing_problem`, the same problem as the LIP walker,
   its remaining-time lower bound additionally floored at what the swing leg can still do,
   ``min_swing_time_s`` times the fraction of the swing left); the solution's touchdown (rounded
   to the control grid) and end-of-step DCM become the schedule's step plan. *Fixed* timing
   keeps the nominal plan: touchdown after ``T_ss``, the reference end-of-step DCM, which the
   controller tracks with eq. 5 (the baseline);
3. ``plan_out`` gets the remaining step time, the CoP target (the eq. 5 CoP for that plan now,
   which right after a solve is the solver's CoP), the DCM desired now (in single support the
   DCM the stance centre ``u`` carries to the plan's end-of-step DCM ``xi_T`` at its
   touchdown, ``u + (xi_T - u) e^(-omega r)`` with ``r`` the remaining time, so that the push
   detector compares the measured DCM with where it should be, not with where the step ends;
   outside single support the reference DCM now), the support phase, the step index and the
   next foothold.

Every 200 Hz cycle the controller applies the plan with the same eq. 5 law
(:func:`firmware_py.lipsim.controller.cop_command`).
"""

from __future__ import annotations

import dataclasses
import math

from firmware_py.lip.footsteps import make_footstep_plan
from firmware_py.lip.reference import Phase, PhaseKind, make_dcm_reference, sample_phase
from firmware_py.lip.tracking import eq5_cop
from firmware_py.lipsim.config import Timing
from firmware_py.lipsim.controller import (
    StepPlan,
    optimized_step_plan,
    solver_for,
    step_timing_problem,
)
from firmware_py.runtime.state import PlanState, RobotState
from firmware_py.step_timing.problem import StepTimingProblem
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.schedule import GaitSchedule
from firmware_py.walking.tracking import walking_cop_command

Vec2 = tuple[float, float]


def swing_floored_problem(problem: StepTimingProblem, elapsed_s: float, planned_s: float,
                          min_swing_time_s: float) -> StepTimingProblem:
    """``problem`` with its remaining-time lower bound raised to the swing's own limit.

    The swing path left is estimated as the fraction of the currently planned single support
    still to go, ``1 - elapsed / planned``; the leg needs at least ``min_swing_time_s`` times
    that [s]. The floor never passes the upper bound (``T_max``): at the end of the window
    the step ends whatever the swing.
    """
    left = 1.0 - elapsed_s / planned_s if planned_s > 0.0 else 0.0
    low, high = problem.remaining_time_bounds
    floor = min(min_swing_time_s * min(max(left, 0.0), 1.0), high)
    if floor <= low:
        return problem
    return dataclasses.replace(problem, remaining_time_bounds=(floor, high))


def plan_needs_retiming(phase: Phase, plan: StepPlan, now_s: float, dcm: Vec2, omega: float,
                        cop_fraction: float) -> bool:
    """Whether the current plan asks eq. 5 for a CoP beyond ``cop_fraction`` of the CoP box's
    half-size (per axis, from its centre): only then is the step re-timed (0: always)."""
    assert phase.cop_box is not None
    u = eq5_cop(dcm, plan.dcm_target_in_world, plan.touchdown_time_s - now_s, omega)
    (x0, x1), (y0, y1) = phase.cop_box
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    return (abs(u[0] - cx) > cop_fraction * 0.5 * (x1 - x0)
            or abs(u[1] - cy) > cop_fraction * 0.5 * (y1 - y0))


class WalkingPlanner:
    """Step-timing planner on fixed footholds (see the module docstring)."""

    def __init__(self, config: WalkingConfig | None = None) -> None:
        self.config = config if config is not None else WalkingConfig()
        c = self.config
        self.walk_config = c.lip_walk_config()
        self.footsteps = make_footstep_plan(c.gait)
        self.reference = make_dcm_reference(self.footsteps, c.gait, c.omega)
        self.schedule = GaitSchedule(self.footsteps, self.reference, c.touchdown, c.settle_s)
        self.optimized = c.timing is Timing.OPTIMIZED
        self._solve = solver_for(c.solver) if self.optimized else None
        self.solves = 0
        self.solves_unusable = 0
        self.last_problem: StepTimingProblem | None = None

    def plan(self, state: RobotState, plan_out: PlanState) -> None:
        """Re-plan for the measured state and write ``plan_out`` (runtime ``Planner``)."""
        now = state.time_ns * 1e-9
        sensors = state.sensors
        loaded = (sensors.ft_right.force_n[2] > self.config.touchdown.contact_force_n,
                  sensors.ft_left.force_n[2] > self.config.touchdown.contact_force_n)
        schedule = self.schedule
        schedule.advance(now, loaded)
        phase = schedule.phase
        dcm = (float(state.estimate.dcm_in_world_m[0]), float(state.estimate.dcm_in_world_m[1]))
        elapsed = schedule.time_in_phase(now)
        plan = schedule.step_plan
        if (self._solve is not None and phase.kind is PhaseKind.SINGLE and plan is not None
                and now < plan.touchdown_time_s):
            # (Past the planned touchdown the step only waits for its contact.)
            est = state.estimate
            pushed = est.push_count > 0 and (
                state.time_ns - est.push_last_time_ns) * 1e-9 < self.config.retime_after_push_s
            if pushed or plan_needs_retiming(phase, plan, now, dcm, self.config.omega,
                                             self.config.retime_cop_fraction):
                self._optimize(phase, elapsed, now, dcm)
        self.write(now, dcm, plan_out)

    def _optimize(self, phase, elapsed: float, now: float, dcm: Vec2) -> None:
        schedule, config = self.schedule, self.config
        assert self._solve is not None and schedule.step_plan is not None
        planned = schedule.step_plan.touchdown_time_s - schedule.phase_start_s
        problem = swing_floored_problem(
            step_timing_problem(phase, elapsed, dcm, self.walk_config), elapsed, planned,
            config.touchdown.min_swing_time_s)
        self.last_problem = problem
        solution = self._solve(problem)
        self.solves += 1
        new_plan = optimized_step_plan(problem, solution, now, config.control_period_s)
        if new_plan is None:
            self.solves_unusable += 1
            return
        schedule.set_step_plan(new_plan)

    def write(self, now: float, dcm: Vec2, plan_out: PlanState) -> None:
        """The plan's current targets into ``plan_out`` (see the module docstring)."""
        schedule = self.schedule
        phase = schedule.phase
        elapsed = schedule.time_in_phase(now)
        cop, _ = walking_cop_command(phase, elapsed, now, dcm, schedule.step_plan,
                                     self.walk_config, self.config.ds_horizon_s)
        plan_out.cop_desired_in_world_m[0], plan_out.cop_desired_in_world_m[1] = cop
        if phase.kind is PhaseKind.SINGLE and schedule.step_plan is not None:
            end = schedule.step_plan.dcm_target_in_world
            remaining = schedule.step_plan.touchdown_time_s - now
            u = phase.cop_nominal
            decay = math.exp(-self.config.omega * max(remaining, 0.0))
            target = (u[0] + (end[0] - u[0]) * decay, u[1] + (end[1] - u[1]) * decay)
        else:
            target, _, _ = sample_phase(phase, elapsed, self.config.omega)
            remaining = 0.0 if phase.kind is PhaseKind.REST else (
                phase.duration_s - elapsed + self.config.gait.single_support_s)
        plan_out.dcm_desired_in_world_m[0], plan_out.dcm_desired_in_world_m[1] = target
        plan_out.remaining_step_time_s = max(remaining, 0.0)
        _, landing = schedule.swing_footholds()
        plan_out.next_foothold_in_world_m[0], plan_out.next_foothold_in_world_m[1] = (
            landing.center_in_world)
        plan_out.step_index = phase.step
        plan_out.support_phase = schedule.support_phase
        plan_out.step_timing_optimised = self.optimized
