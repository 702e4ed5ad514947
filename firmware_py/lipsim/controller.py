"""The LIP walker's decisions: the step plan (every 100 ms) and the CoP command (every 5 ms).

Single support keeps a :class:`StepPlan`: the planned touchdown time and the DCM to reach
then. Fixed timing keeps the nominal plan (touchdown after ``T_ss``, the reference
end-of-single-support DCM ``xi_T*``). Optimized timing replaces it at every DCM update by the
eq. 7 solution for the measured DCM: touchdown ``now + tau``, target ``xi_T`` (the solver's
``dcm_end``, brought into the DCM tolerance box around ``xi_T*`` when the problem was
infeasible). Between updates both track the plan with eq. 5, the constant CoP that brings the
measured DCM to the target in the time left, clamped to the stance CoP box; right after an
update that CoP is the solver's ``u``. Double support tracks the blended reference with eq. 5
about it (:func:`~firmware_py.lip.tracking.error_feedback_cop`), aiming at the end of the next
single support (the paper leaves double-support DCM control to future work; this is the same
law continued through the blend), clamped to the hull of both feet.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from firmware_py.lip.reference import Phase, PhaseKind, sample_phase
from firmware_py.lip.tracking import clamped_eq5_cop, error_feedback_cop
from firmware_py.lipsim.config import SolverName, WalkConfig
from firmware_py.step_timing.problem import StepTimingProblem, StepTimingSolution

Vec2 = tuple[float, float]
Solver = Callable[[StepTimingProblem], StepTimingSolution]


@dataclass(frozen=True, slots=True)
class StepPlan:
    """What single support is heading for.

    Attributes:
        touchdown_time_s: planned touchdown, on the control-period grid [s from the start].
        dcm_target_in_world: the DCM to reach at touchdown [m].
        source: "nominal", or the status of the solution it came from.
    """

    touchdown_time_s: float
    dcm_target_in_world: Vec2
    source: str


def solver_for(name: SolverName) -> Solver:
    """The eq. 7 solver called by the optimized walker."""
    if name is SolverName.ANALYTIC:
        from firmware_py.step_timing.analytic import solve_analytic

        return solve_analytic
    from firmware_py.step_timing.exact import solve_exact

    return solve_exact


def nominal_step_plan(phase: Phase, phase_start_s: float) -> StepPlan:
    """The fixed-timing plan of a single-support phase that began at ``phase_start_s`` [s]."""
    return StepPlan(phase_start_s + phase.duration_s, phase.dcm_end, "nominal")


def step_timing_problem(
    phase: Phase, elapsed_s: float, dcm_measured: Vec2, config: WalkConfig
) -> StepTimingProblem:
    """Eq. 7 for the measured DCM, ``elapsed_s`` [s] into single support ``phase``.

    The remaining-time bounds follow the phase of the step: ``[T_min - t, T_max - t]``, the
    lower end floored at one control period (touchdown can be no sooner than the next cycle).
    """
    gait, dt = config.gait, config.control_period_s
    low = max(gait.single_support_min_s - elapsed_s, dt)
    high = max(gait.single_support_max_s - elapsed_s, low)
    assert phase.cop_box is not None
    return StepTimingProblem(
        dcm=dcm_measured,
        cop_nominal=phase.cop_nominal,
        cop_bounds=phase.cop_box,
        dcm_target=phase.dcm_end,
        dcm_tolerance=config.tolerance_m,
        omega=config.lip.omega,
        remaining_time_bounds=(low, high),
        weights=config.weights,
        remaining_time_nominal=max(phase.duration_s - elapsed_s, 0.0),
    )


def optimized_step_plan(
    problem: StepTimingProblem, solution: StepTimingSolution, now_s: float, dt: float
) -> StepPlan | None:
    """The plan from a solution, its touchdown rounded to the control grid; None if unusable.

    The target is the solution's ``dcm_end`` clamped per axis into the tolerance box
    ``dcm_target +- dcm_tolerance``: a feasible solution ends inside it (no change), an
    infeasible one's ``dcm_end`` is only the least bad miss the solver could predict, and eq. 5
    aiming at it would ease the CoP off the support's edge as soon as the DCM does a little
    better than predicted. Aimed at the box, the CoP stays at the edge until the DCM is back.
    """
    tau = solution.remaining_time
    low, high = problem.remaining_time_bounds
    if not (math.isfinite(tau) and all(math.isfinite(v) for v in solution.dcm_end)):
        return None
    if tau < low - 1e-9 or tau > high + 1e-9:
        return None
    ticks = max(round(tau / dt), 1)
    return StepPlan(now_s + ticks * dt, into_tolerance(problem, solution.dcm_end),
                    str(solution.status))


def into_tolerance(problem: StepTimingProblem, dcm_end: Vec2) -> Vec2:
    """``dcm_end`` [m] clamped per axis into ``problem.dcm_target +- problem.dcm_tolerance``."""
    (tx, ty), (ex, ey) = problem.dcm_target, problem.dcm_tolerance
    return (min(max(dcm_end[0], tx - ex), tx + ex), min(max(dcm_end[1], ty - ey), ty + ey))


def cop_command(
    phase: Phase,
    time_in_phase_s: float,
    now_s: float,
    dcm_measured: Vec2,
    plan: StepPlan | None,
    config: WalkConfig,
) -> tuple[Vec2, Vec2]:
    """``(cop_command, cop_nominal)`` [m] for this control cycle (see the module docstring).

    In double support ``cop_nominal`` is the plan's zero-order-hold CoP of this cycle; at rest
    the reference is the rest point and the feedback horizon a nominal single support.
    """
    omega = config.lip.omega
    if phase.kind is PhaseKind.SINGLE:
        assert plan is not None
        remaining = plan.touchdown_time_s - now_s
        cop = clamped_eq5_cop(dcm_measured, plan.dcm_target_in_world, remaining, omega,
                              phase.cop_region)
        return cop, phase.cop_nominal
    if phase.kind is PhaseKind.REST:
        dcm_ref = cop_ref = phase.cop_nominal
        remaining = config.gait.single_support_s
    else:
        dt = config.control_period_s
        dcm_ref, _, _ = sample_phase(phase, time_in_phase_s, omega)
        dcm_next, _, _ = sample_phase(phase, time_in_phase_s + dt, omega)
        cop_ref = zoh_feedforward_cop(dcm_ref, dcm_next, dt, omega)
        # A step runs from touchdown to touchdown, so in a blend "the end of the step" that
        # eq. 5 aims at is the next touchdown, after the coming single support.
        remaining = phase.duration_s - time_in_phase_s + config.gait.single_support_s
    raw = error_feedback_cop(dcm_measured, dcm_ref, cop_ref, remaining, omega)
    return phase.cop_region.project(raw), cop_ref


def zoh_feedforward_cop(dcm_now: Vec2, dcm_next: Vec2, dt: float, omega: float) -> Vec2:
    """The CoP held for ``dt`` [s] that moves the DCM from ``dcm_now`` to ``dcm_next`` [m].

    The blended reference CoP changes within a control period; holding its value from the
    start of the period would leave a DCM error every cycle, so the cycle's nominal CoP is the
    exact zero-order-hold one (eq. 5 over one period).
    """
    g = math.exp(omega * dt)
    inv = 1.0 / (1.0 - g)
    return ((dcm_next[0] - g * dcm_now[0]) * inv, (dcm_next[1] - g * dcm_now[1]) * inv)
