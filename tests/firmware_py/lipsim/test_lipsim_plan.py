"""The optimized step plan: its touchdown on the control grid, its DCM target in the tolerance."""

from __future__ import annotations

import math

import pytest

from firmware_py.lip.regions import box_polygon
from firmware_py.lip.tracking import clamped_eq5_cop
from firmware_py.lipsim.controller import optimized_step_plan
from firmware_py.step_timing.analytic import solve_analytic
from firmware_py.step_timing.problem import SolutionStatus, StepTimingProblem

OMEGA = math.sqrt(9.80 / 0.65)
BOX = ((0.21, 0.39), (-0.125, -0.035))  # the stance sole's CoP box [m]


def pushed_problem(dcm_x: float) -> StepTimingProblem:
    """Mid single support, the DCM pushed ``dcm_x`` [m] forward; the remaining time floored
    at 0.25 s."""
    return StepTimingProblem(
        dcm=(dcm_x, -0.05), cop_nominal=(0.30, -0.08), cop_bounds=BOX,
        dcm_target=(0.36, -0.015), dcm_tolerance=(0.04, 0.041), omega=OMEGA,
        remaining_time_bounds=(0.25, 0.7), weights=(1.0, 100.0), remaining_time_nominal=0.3)


def test_a_feasible_plan_aims_where_the_solver_ends() -> None:
    problem = pushed_problem(0.33)
    solution = solve_analytic(problem)
    assert solution.status is not SolutionStatus.INFEASIBLE
    plan = optimized_step_plan(problem, solution, 2.0, 0.005)
    assert plan is not None
    assert plan.dcm_target_in_world == solution.dcm_end
    assert plan.touchdown_time_s == pytest.approx(2.0 + round(solution.remaining_time / 0.005)
                                                  * 0.005)


def test_an_infeasible_plan_aims_at_the_tolerance_box_not_at_the_predicted_miss() -> None:
    """The DCM pushed past the sole's front edge: no timing meets the tolerance. The plan's
    target is on the box's front face, so eq. 5 holds the CoP at the sole's edge even when the
    DCM does a little better than the solver predicted (here 1 cm)."""
    problem = pushed_problem(0.43)
    solution = solve_analytic(problem)
    assert solution.status is SolutionStatus.INFEASIBLE
    assert solution.dcm_end[0] > 0.36 + 0.04 + 0.01
    plan = optimized_step_plan(problem, solution, 2.0, 0.005)
    assert plan is not None
    assert plan.dcm_target_in_world[0] == pytest.approx(0.40)
    remaining = plan.touchdown_time_s - 2.0
    better = (problem.dcm[0] - 0.01, problem.dcm[1])
    region = box_polygon(BOX)
    to_plan = clamped_eq5_cop(better, plan.dcm_target_in_world, remaining, OMEGA, region)
    to_miss = clamped_eq5_cop(better, solution.dcm_end, remaining, OMEGA, region)
    assert to_plan[0] == pytest.approx(BOX[0][1])
    assert to_miss[0] < BOX[0][1] - 0.005
