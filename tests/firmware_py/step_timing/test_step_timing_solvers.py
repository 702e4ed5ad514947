"""The three step-timing solvers: exactness, feasibility, dynamics, degenerate cases, symmetry."""

from __future__ import annotations

import math
import random
from collections.abc import Callable

import pytest

from firmware_py.errors import ProblemError
from firmware_py.step_timing import (
    SolutionStatus,
    StepTimingProblem,
    StepTimingSolution,
    solve_analytic,
    solve_exact,
    solve_fixed,
)
from firmware_py.step_timing.inner import axes_of, cost_at

OMEGA = math.sqrt(9.8 / 0.65)
BOX = ((-0.09, 0.09), (-0.045, 0.045))
INF2 = (math.inf, math.inf)
Solver = Callable[[StepTimingProblem], StepTimingSolution]
SOLVERS = (solve_analytic, solve_exact)


def problem(**changes: object) -> StepTimingProblem:
    """A mid-step state near the nominal trajectory (no bound active), with overrides."""
    fields: dict[str, object] = dict(
        dcm=(0.03, -0.02),
        cop_nominal=(0.0, 0.0),
        cop_bounds=BOX,
        dcm_target=(0.166, -0.146),
        dcm_tolerance=INF2,
        omega=OMEGA,
        remaining_time_bounds=(0.05, 0.7),
        weights=(1.0, 1.0),
        remaining_time_nominal=0.3,
    )
    fields.update(changes)
    return StepTimingProblem(**fields)  # type: ignore[arg-type]


def assert_finite(solution: StepTimingSolution) -> None:
    values = (*solution.cop, *solution.dcm_end, solution.remaining_time, solution.cost)
    assert all(math.isfinite(v) for v in values), solution


def assert_feasible(p: StepTimingProblem, s: StepTimingSolution, slack: float = 1e-12) -> None:
    """Box, time bounds, tolerance (unless flagged infeasible) and the eq. 4 dynamics."""
    assert_finite(s)
    for k in range(2):
        lo, hi = p.cop_bounds[k]
        assert lo - slack <= s.cop[k] <= hi + slack
    t_min, t_max = p.remaining_time_bounds
    assert t_min - slack <= s.remaining_time <= t_max + slack
    sigma = math.exp(p.omega * s.remaining_time)
    for k in range(2):
        predicted = sigma * p.dcm[k] + (1.0 - sigma) * s.cop[k]
        assert abs(predicted - s.dcm_end[k]) <= 1e-12
        if s.status is not SolutionStatus.INFEASIBLE:
            assert abs(s.dcm_end[k] - p.dcm_target[k]) <= p.dcm_tolerance[k] + 1e-12


def relative_gap(a: StepTimingSolution, e: StepTimingSolution) -> float:
    return (a.cost - e.cost) / max(e.cost, 1e-12)


def unconstrained_cases(n: int, seed: int) -> list[StepTimingProblem]:
    """Random problems whose line fit lies inside every bound (a.b < 0, generous boxes)."""
    rng = random.Random(seed)
    out: list[StepTimingProblem] = []
    while len(out) < n:
        xi = (rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1))
        u0 = (rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1))
        target = (rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3))
        p = StepTimingProblem(
            dcm=xi,
            cop_nominal=u0,
            cop_bounds=((-1.0, 1.0), (-1.0, 1.0)),
            dcm_target=target,
            dcm_tolerance=(rng.choice((math.inf, 1.0)), rng.choice((math.inf, 1.0))),
            omega=OMEGA,
            remaining_time_bounds=(0.0, 3.0),
            weights=(rng.uniform(0.1, 10.0), rng.uniform(0.1, 10.0)),
        )
        if solve_analytic(p).status is SolutionStatus.OPTIMAL:
            out.append(p)
    return out


def test_no_bound_active_analytic_equals_exact() -> None:
    for p in unconstrained_cases(300, seed=1):
        a = solve_analytic(p)
        e = solve_exact(p)
        assert e.status is SolutionStatus.OPTIMAL
        assert relative_gap(a, e) <= 1e-9
        assert relative_gap(e, a) <= 1e-9
        assert a.remaining_time == pytest.approx(e.remaining_time, rel=1e-6, abs=1e-9)


def test_exact_cost_matches_its_own_cost_function() -> None:
    for p in unconstrained_cases(50, seed=2):
        e = solve_exact(p)
        ax, ay = axes_of(p)
        c = math.expm1(p.omega * e.remaining_time)
        assert e.cost == pytest.approx(cost_at(c, ax, ay, *p.weights), rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("solve", SOLVERS)
def test_nominal_state_keeps_nominal_timing_and_cop(solve: Solver) -> None:
    # On the nominal trajectory xi = u0 + (xi_T* - u0) e^{-omega tau0}: zero cost at tau0.
    tau0 = 0.3
    target = (0.166, -0.146)
    k = math.exp(-OMEGA * tau0)
    p = problem(dcm=(target[0] * k, target[1] * k), dcm_target=target)
    s = solve(p)
    assert s.cost == pytest.approx(0.0, abs=1e-20)
    assert s.remaining_time == pytest.approx(tau0, rel=1e-6)
    assert s.cop == pytest.approx((0.0, 0.0), abs=1e-9)
    assert s.status is SolutionStatus.OPTIMAL


def test_fixed_hits_the_target_when_the_cop_fits() -> None:
    p = problem(dcm=(0.03, -0.02), remaining_time_nominal=0.4)
    s = solve_fixed(p)
    assert s.status is SolutionStatus.OPTIMAL
    assert s.remaining_time == 0.4
    assert s.dcm_end == pytest.approx(p.dcm_target, abs=1e-12)
    sigma = math.exp(OMEGA * 0.4)
    for k in range(2):  # eq. 5 in the paper's form
        assert s.cop[k] == pytest.approx((sigma * p.dcm[k] - p.dcm_target[k]) / (sigma - 1.0))
    assert_feasible(p, s)


def test_fixed_clamps_the_cop_and_flags_a_missed_tolerance() -> None:
    p = problem(dcm=(0.25, -0.02), remaining_time_nominal=0.1, dcm_tolerance=(0.01, 0.01))
    s = solve_fixed(p)
    assert s.cop[0] == BOX[0][1]
    assert s.status is SolutionStatus.INFEASIBLE
    loose = solve_fixed(problem(dcm=(0.25, -0.02), remaining_time_nominal=0.1))
    assert loose.status is SolutionStatus.CLAMPED


def test_fixed_at_sigma_one_takes_the_limit_of_the_clamped_law() -> None:
    bounds = (0.0, 0.5)
    ahead = solve_fixed(problem(dcm=(0.2, -0.2), remaining_time_bounds=bounds,
                                remaining_time_nominal=0.0))
    assert ahead.cop == (BOX[0][1], BOX[1][0])  # xi_x > target: upper end; xi_y < target: lower
    tiny = solve_fixed(problem(dcm=(0.2, -0.2), remaining_time_bounds=bounds,
                               remaining_time_nominal=1e-300))
    assert tiny.cop == ahead.cop
    on_target = solve_fixed(problem(dcm=(0.166, -0.146), remaining_time_bounds=bounds,
                                    remaining_time_nominal=0.0))
    assert on_target.cop == (0.09, -0.045)  # xi clipped into the box
    for s in (ahead, tiny, on_target):
        assert_finite(s)


def test_fixed_clamps_the_nominal_time_into_the_bounds() -> None:
    s = solve_fixed(problem(remaining_time_nominal=2.0))
    assert s.remaining_time == 0.7
    assert s.status is not SolutionStatus.OPTIMAL


def test_fixed_without_nominal_time_names_the_field() -> None:
    with pytest.raises(ProblemError, match="remaining_time_nominal"):
        solve_fixed(problem(remaining_time_nominal=None))
