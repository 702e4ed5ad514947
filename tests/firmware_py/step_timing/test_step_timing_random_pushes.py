"""Exactness on random post-push states from robot.md: the analytic gap, feasibility, SLSQP."""

from __future__ import annotations

import math

import numpy as np

from firmware_py.step_timing import SolutionStatus, solve_analytic, solve_exact
from firmware_py.step_timing.cases import PushCaseConfig, random_push_problems
from firmware_py.step_timing.exact import grid_costs
from firmware_py.step_timing.inner import axes_of, feasible_interval
from tools.benchmarks.solver import (
    FEASIBILITY_SLACK,
    feasible_push_problems,
    gap_report,
    is_feasible,
    relative_gap,
    solve_slsqp,
)


def test_analytic_is_within_1pct_of_exact_on_10000_push_states() -> None:
    problems, exact, drawn = feasible_push_problems(10_000, seed=0)
    analytic = [solve_analytic(p) for p in problems]
    report = gap_report(problems, analytic, exact)
    print(
        f"\n{len(problems)} feasible of {drawn} drawn; analytic-vs-exact relative cost gap: "
        f"median {report['gap_median']:.2e}, p90 {report['gap_p90']:.2e}, "
        f"p99 {report['gap_p99']:.2e}, max {report['gap_max']:.2e}, min {report['gap_min']:.2e}; "
        f"within 1 %: {100 * report['fraction_within_1pct']:.2f} %; "
        f"no bound active: {100 * report['fraction_analytic_optimal']:.1f} %"
    )
    assert report["fraction_within_1pct"] >= 0.99
    assert report["analytic_infeasible_where_exact_feasible"] == 0
    assert report["analytic_constraint_violations"] == 0
    assert report["gap_min"] >= -1e-9  # the exact solver is never beaten
    # Where the line fit is optimal both solvers agree to rounding.
    for a, e in zip(analytic, exact, strict=True):
        if a.status is SolutionStatus.OPTIMAL:
            assert abs(relative_gap(a, e)) <= 1e-9


def test_solvers_agree_on_which_states_are_infeasible() -> None:
    for p in random_push_problems(3000, seed=11):
        a, e = solve_analytic(p), solve_exact(p)
        assert (a.status is SolutionStatus.INFEASIBLE) == (e.status is SolutionStatus.INFEASIBLE)
        assert is_feasible(p, a, FEASIBILITY_SLACK) or a.status is SolutionStatus.INFEASIBLE
        if e.status is SolutionStatus.INFEASIBLE:
            assert a == e  # the same closed-form minimum-violation answer


def test_exact_is_never_worse_than_a_dense_grid() -> None:
    for p in random_push_problems(150, seed=12):
        e = solve_exact(p)
        if e.status is SolutionStatus.INFEASIBLE:
            continue
        ax, ay = axes_of(p)
        t_min, t_max = p.remaining_time_bounds
        f_lo, f_hi = feasible_interval(
            math.expm1(p.omega * t_min), math.expm1(p.omega * t_max), ax, ay
        )
        tau = np.linspace(math.log1p(f_lo) / p.omega, math.log1p(f_hi) / p.omega, 100_001)
        c = np.expm1(p.omega * tau)
        best = float((grid_costs(c, ax, *p.weights) + grid_costs(c, ay, *p.weights)).min())
        assert e.cost <= best * (1.0 + 1e-12) + 1e-18


def test_slsqp_never_beats_exact() -> None:
    config = PushCaseConfig()
    loose = PushCaseConfig(weights=(1.0, 5.0))
    problems = random_push_problems(60, seed=13, config=config)
    problems += random_push_problems(40, seed=14, config=loose)
    found = 0
    for p in problems:
        e = solve_exact(p)
        if e.status is SolutionStatus.INFEASIBLE:
            continue
        cost, feasible = solve_slsqp(p)
        if feasible:
            found += 1
            assert cost >= e.cost - 1e-9
    assert found >= 80
