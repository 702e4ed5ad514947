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


# --- degenerate cases of walking.md §4.2: each has a defined, finite answer -----------------


@pytest.mark.parametrize("solve", SOLVERS)
def test_dcm_on_nominal_cop_takes_the_longest_step(solve: Solver) -> None:
    # a = 0: s_u = 0 and the line-fit sigma is infinite; J*(sigma) decreases, so sigma_max.
    p = problem(dcm=(0.0, 0.0))
    s = solve(p)
    assert_feasible(p, s)
    assert s.remaining_time == 0.7
    assert s.status is SolutionStatus.CLAMPED


@pytest.mark.parametrize("solve", SOLVERS)
def test_dcm_on_target_takes_the_shortest_step(solve: Solver) -> None:
    # b = 0: sigma -> 1, raised to the lower bound; with t_min = 0 it steps now at zero cost.
    p = problem(dcm=(0.05, -0.03), dcm_target=(0.05, -0.03))
    s = solve(p)
    assert_feasible(p, s)
    assert s.remaining_time == 0.05
    now = problem(dcm=(0.05, -0.03), dcm_target=(0.05, -0.03), remaining_time_bounds=(0.0, 0.5))
    s = solve(now)
    assert_feasible(now, s)
    assert s.remaining_time == 0.0
    assert s.cost == 0.0


def test_same_side_case_falls_back_to_a_bound_and_matches_exact() -> None:
    # a.b > 0 (DCM pushed behind the nominal CoP): no line-fit answer, optimum at a bound.
    p = problem(dcm=(-0.05, 0.0))
    a, e = solve_analytic(p), solve_exact(p)
    assert a.status is SolutionStatus.CLAMPED
    assert_feasible(p, a)
    assert a.remaining_time in p.remaining_time_bounds
    assert relative_gap(a, e) <= 1e-9


def test_tied_eigenvalues_use_the_bisector() -> None:
    # a = (0.05, 0) and b = (0, 0.05) with equal weights: M is isotropic, J* is flat.
    p = problem(dcm=(0.0, 0.0), cop_nominal=(0.05, 0.0), dcm_target=(0.0, 0.05))
    a, e = solve_analytic(p), solve_exact(p)
    assert a.status is SolutionStatus.OPTIMAL
    # Bisector (1, -1)/sqrt(2): s_u = -s_xi, so sigma = 2.
    assert a.remaining_time == pytest.approx(math.log(2.0) / OMEGA)
    assert a.cop == pytest.approx((0.025, -0.025))
    assert a.cost == pytest.approx(e.cost, rel=1e-12)


@pytest.mark.parametrize("solve", SOLVERS)
@pytest.mark.parametrize("t", [0.0, 0.2])
def test_collapsed_time_interval_forces_the_time(solve: Solver, t: float) -> None:
    p = problem(remaining_time_bounds=(t, t))
    s = solve(p)
    assert_feasible(p, s)
    assert s.remaining_time == t
    assert s.cost == pytest.approx(solve_exact(p).cost, rel=1e-12)


@pytest.mark.parametrize("solve", SOLVERS)
@pytest.mark.parametrize("weights", [(0.0, 1.0), (1.0, 0.0), (1e-9, 1.0), (1.0, 1e-9)])
def test_extreme_weights_stay_finite_and_feasible(
    solve: Solver, weights: tuple[float, float]
) -> None:
    for dcm in ((0.03, -0.02), (0.2, 0.1), (-0.1, 0.05), (0.0, 0.0)):
        p = problem(dcm=dcm, weights=weights, dcm_tolerance=(0.08, 0.04))
        s = solve(p)
        assert_feasible(p, s)
        assert relative_gap(solve_analytic(p), solve_exact(p)) <= 0.05


@pytest.mark.parametrize("solve", SOLVERS)
def test_unreachable_tolerance_is_flagged_with_the_minimum_violation(solve: Solver) -> None:
    p = problem(dcm=(0.5, 0.3), dcm_tolerance=(0.08, 0.04))
    s = solve(p)
    assert s.status is SolutionStatus.INFEASIBLE
    assert_feasible(p, s)  # box, time and dynamics still hold
    # Minimum violation: the DCM runs away from the target, so step as early as possible with
    # the CoP at the box corner nearest the DCM.
    assert s.remaining_time == 0.05
    assert s.cop == (0.09, 0.045)
    assert solve_analytic(p) == solve_exact(p)


def test_zero_tolerance_meets_the_target_exactly() -> None:
    p = problem(dcm_tolerance=(0.0, 0.0))
    for solve in SOLVERS:
        s = solve(p)
        assert s.status is SolutionStatus.CLAMPED
        assert s.dcm_end == pytest.approx(p.dcm_target, abs=1e-12)


# --- symmetry and the paper's qualitative result ---------------------------------------------


def mirrored(p: StepTimingProblem) -> StepTimingProblem:
    (lo_x, hi_x), (lo_y, hi_y) = p.cop_bounds
    return problem(
        dcm=(p.dcm[0], -p.dcm[1]),
        cop_nominal=(p.cop_nominal[0], -p.cop_nominal[1]),
        cop_bounds=((lo_x, hi_x), (-hi_y, -lo_y)),
        dcm_target=(p.dcm_target[0], -p.dcm_target[1]),
        dcm_tolerance=p.dcm_tolerance,
        remaining_time_bounds=p.remaining_time_bounds,
        weights=p.weights,
    )


@pytest.mark.parametrize("solve", SOLVERS)
def test_mirroring_y_mirrors_the_solution(solve: Solver) -> None:
    from firmware_py.step_timing.cases import random_push_problems

    for p in random_push_problems(150, seed=7):
        s, m = solve(p), solve(mirrored(p))
        assert m.status is s.status
        assert m.remaining_time == pytest.approx(s.remaining_time, rel=1e-9, abs=1e-12)
        assert m.cop == pytest.approx((s.cop[0], -s.cop[1]), abs=1e-9)
        assert m.dcm_end == pytest.approx((s.dcm_end[0], -s.dcm_end[1]), abs=1e-9)
        assert m.cost == pytest.approx(s.cost, rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("solve", SOLVERS)
@pytest.mark.parametrize("time_in_step", [0.1, 0.3, 0.45])
@pytest.mark.parametrize("force_n", [50.0, 100.0])
def test_forward_push_shortens_and_backward_push_lengthens_the_step(
    solve: Solver, time_in_step: float, force_n: float
) -> None:
    from firmware_py.step_timing.cases import PushCaseConfig, push_problem

    config = PushCaseConfig()
    nominal = config.single_support_s - time_in_step
    for left in (True, False):
        calm = solve(push_problem(config, left, time_in_step, 0.0, 0.0))
        assert calm.remaining_time == pytest.approx(nominal, rel=1e-6)
        forward = solve(push_problem(config, left, time_in_step, force_n, 0.0))
        backward = solve(push_problem(config, left, time_in_step, force_n, math.pi))
        assert forward.remaining_time < nominal - 1e-3
        assert backward.remaining_time > nominal + 1e-3
