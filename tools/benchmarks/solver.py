"""The step-timing solver benchmark: speed of each solver, optimality gap of the analytic one.

Measured on seeded random post-push states (:mod:`firmware_py.step_timing.cases`, robot.md
parameters), kept only where the exact solver finds a feasible point:

* per-solve wall time of the analytic solver (pure-Python ``math``, CPython), the exact solver
  (numpy grid + Brent) and scipy SLSQP on the full problem (the baseline a user would reach for:
  variables ``u_x, u_y, sigma`` with the dynamics substituted, analytic gradients, several starts);
* the analytic solver's relative cost gap to the exact optimum;
* a check that SLSQP's cost is never better than the exact solver's.

Times are ``time.perf_counter_ns`` around one call with the garbage collector off; each problem
is solved ``repeats`` times and its fastest call kept, so the percentiles describe the spread
over problems, not scheduler noise.
"""

from __future__ import annotations

import gc
import math
import platform
import time
from collections.abc import Callable, Sequence

import numpy as np
from scipy.optimize import minimize

from firmware_py.step_timing import (
    SolutionStatus,
    StepTimingProblem,
    StepTimingSolution,
    solve_analytic,
    solve_exact,
)
from firmware_py.step_timing.cases import random_push_problems

GAP_COST_FLOOR = 1e-12  # [weighted m^2] relative gaps divide by max(exact cost, this)
FEASIBILITY_SLACK = 1e-9  # [m] a SLSQP point counts as feasible within this
SLSQP_STARTS = 3


def relative_gap(analytic: StepTimingSolution, exact: StepTimingSolution) -> float:
    """``(J_analytic - J_exact) / max(J_exact, GAP_COST_FLOOR)`` [-]."""
    return (analytic.cost - exact.cost) / max(exact.cost, GAP_COST_FLOOR)


def feasible_push_problems(
    n: int, seed: int
) -> tuple[list[StepTimingProblem], list[StepTimingSolution], int]:
    """The first ``n`` random post-push problems the exact solver finds feasible, their exact
    solutions, and how many problems were drawn to get them."""
    kept: list[StepTimingProblem] = []
    exact: list[StepTimingSolution] = []
    drawn = 0
    batch = max(16, n + n // 8)
    while len(kept) < n:
        for p in random_push_problems(batch, seed=seed * 1_000_003 + drawn):
            drawn += 1
            solution = solve_exact(p)
            if solution.status is not SolutionStatus.INFEASIBLE:
                kept.append(p)
                exact.append(solution)
                if len(kept) == n:
                    break
    return kept, exact, drawn


def is_feasible(p: StepTimingProblem, s: StepTimingSolution, slack: float) -> bool:
    """Box, time bounds, eq. 4 dynamics and DCM tolerance all hold within ``slack`` [m, s]
    (relative to the size of the terms for the dynamics)."""
    values = (*s.cop, *s.dcm_end, s.remaining_time, s.cost)
    if not all(math.isfinite(v) for v in values):
        return False
    t_min, t_max = p.remaining_time_bounds
    if not t_min - slack <= s.remaining_time <= t_max + slack:
        return False
    sigma = math.exp(p.omega * s.remaining_time)
    for k in range(2):
        lo, hi = p.cop_bounds[k]
        if not lo - slack <= s.cop[k] <= hi + slack:
            return False
        # The dynamics hold to rounding, which grows with sigma.
        scale = 1.0 + sigma * (abs(p.dcm[k]) + abs(s.cop[k]))
        if abs(sigma * p.dcm[k] + (1.0 - sigma) * s.cop[k] - s.dcm_end[k]) > slack * scale:
            return False
        if abs(s.dcm_end[k] - p.dcm_target[k]) > p.dcm_tolerance[k] + slack:
            return False
    return True


def gap_report(
    problems: Sequence[StepTimingProblem],
    analytic: Sequence[StepTimingSolution],
    exact: Sequence[StepTimingSolution],
) -> dict[str, float | int]:
    """The analytic-vs-exact gap distribution and feasibility counts over feasible problems."""
    gaps = np.array([relative_gap(a, e) for a, e in zip(analytic, exact, strict=True)])
    infeasible = sum(a.status is SolutionStatus.INFEASIBLE for a in analytic)
    violations = sum(
        not is_feasible(p, a, FEASIBILITY_SLACK) for p, a in zip(problems, analytic, strict=True)
    )
    return {
        "gap_cases": len(gaps),
        "gap_median": float(np.median(gaps)),
        "gap_p90": float(np.percentile(gaps, 90)),
        "gap_p99": float(np.percentile(gaps, 99)),
        "gap_max": float(gaps.max()),
        "gap_min": float(gaps.min()),
        "fraction_within_1pct": float(np.mean(gaps <= 0.01)),
        "fraction_analytic_optimal": float(
            np.mean([a.status is SolutionStatus.OPTIMAL for a in analytic])
        ),
        "analytic_infeasible_where_exact_feasible": int(infeasible),
        "analytic_constraint_violations": int(violations),
    }


def time_per_solve_us(
    solve: Callable[[StepTimingProblem], object],
    problems: Sequence[StepTimingProblem],
    repeats: int = 3,
) -> np.ndarray:
    """The fastest of ``repeats`` timed calls of ``solve`` on each problem [us]."""
    clock = time.perf_counter_ns
    best = np.full(len(problems), np.inf)
    enabled = gc.isenabled()
    gc.disable()
    try:
        for _ in range(repeats):
            for i, p in enumerate(problems):
                t0 = clock()
                solve(p)
                t1 = clock()
                if t1 - t0 < best[i]:
                    best[i] = t1 - t0
    finally:
        if enabled:
            gc.enable()
    return best / 1000.0


def solve_slsqp(problem: StepTimingProblem, starts: int = SLSQP_STARTS) -> tuple[float, bool]:
    """``(best cost, found a feasible point)`` of scipy SLSQP on eq. 7 from several starts.

    Variables ``(u_x, u_y, sigma)``, ``xi_T = sigma xi + (1 - sigma) u`` substituted, box and
    time bounds as variable bounds, the DCM tolerance as four linearisable inequalities (only
    finite ones). Starts: the nominal CoP clipped into the box with ``sigma`` spread evenly over
    its bounds.
    """
    xi = np.asarray(problem.dcm, dtype=float)
    u0 = np.asarray(problem.cop_nominal, dtype=float)
    target = np.asarray(problem.dcm_target, dtype=float)
    tol = np.asarray(problem.dcm_tolerance, dtype=float)
    a1, a2 = problem.weights
    t_min, t_max = problem.remaining_time_bounds
    s_lo, s_hi = math.exp(problem.omega * t_min), math.exp(problem.omega * t_max)
    box = [tuple(b) for b in problem.cop_bounds]

    def residual(x: np.ndarray) -> np.ndarray:
        return x[2] * xi + (1.0 - x[2]) * x[:2] - target

    def objective(x: np.ndarray) -> tuple[float, np.ndarray]:
        du = x[:2] - u0
        e = residual(x)
        grad = np.empty(3)
        grad[:2] = 2.0 * a1 * du + 2.0 * a2 * (1.0 - x[2]) * e
        grad[2] = 2.0 * a2 * float(e @ (xi - x[:2]))
        return a1 * float(du @ du) + a2 * float(e @ e), grad

    finite = np.isfinite(tol)
    constraints = []
    if finite.any():
        rows = np.flatnonzero(finite)

        def slack(x: np.ndarray) -> np.ndarray:
            e = residual(x)[rows]
            return np.concatenate((tol[rows] - e, tol[rows] + e))

        def slack_jac(x: np.ndarray) -> np.ndarray:
            de = np.zeros((2, 3))
            de[0, 0] = de[1, 1] = 1.0 - x[2]
            de[:, 2] = xi - x[:2]
            de = de[rows]
            return np.vstack((-de, de))

        constraints.append({"type": "ineq", "fun": slack, "jac": slack_jac})
    u_start = np.clip(u0, [b[0] for b in box], [b[1] for b in box])
    best_cost, found = math.inf, False
    for sigma in np.linspace(s_lo, s_hi, starts):
        result = minimize(
            objective,
            np.array([u_start[0], u_start[1], sigma]),
            jac=True,
            method="SLSQP",
            bounds=[*box, (s_lo, s_hi)],
            constraints=constraints,
            options={"ftol": 1e-14, "maxiter": 300},
        )
        x = np.clip(result.x, [box[0][0], box[1][0], s_lo], [box[0][1], box[1][1], s_hi])
        if np.any(np.abs(residual(x)) > tol + FEASIBILITY_SLACK):
            continue
        cost = objective(x)[0]
        found = True
        best_cost = min(best_cost, cost)
    return best_cost, found


def slsqp_report(
    problems: Sequence[StepTimingProblem], exact: Sequence[StepTimingSolution]
) -> dict[str, float | int]:
    """SLSQP against the exact solver: how often, and by how much, SLSQP is better."""
    advantage = []
    no_feasible = 0
    for p, e in zip(problems, exact, strict=True):
        cost, found = solve_slsqp(p)
        if not found:
            no_feasible += 1
            continue
        advantage.append(e.cost - cost)
    adv = np.array(advantage) if advantage else np.zeros(1)
    return {
        "slsqp_cases": len(problems),
        "slsqp_no_feasible_point": no_feasible,
        "slsqp_better_than_exact_count": int(np.sum(adv > 1e-9)),
        "slsqp_max_advantage_over_exact": float(adv.max()),
    }


def run_solver_benchmark(
    n: int = 10_000, seed: int = 0, timed: int = 1000, slsqp_n: int = 200, repeats: int = 3
) -> dict[str, float | int | str]:
    """Every figure of ``strider bench solver`` (keys carry units; see the module docstring).

    ``n`` feasible cases for the gap distribution, the first ``timed`` of them for the
    exact-solver timing and ``slsqp_n`` for SLSQP (each SLSQP solve takes milliseconds).
    """
    problems, exact, drawn = feasible_push_problems(n, seed)
    analytic = [solve_analytic(p) for p in problems]
    figures: dict[str, float | int | str] = {
        "implementation": f"pure-Python math, {platform.python_implementation()} "
        f"{platform.python_version()}",
        "cases": n,
        "cases_drawn": drawn,
        "cases_infeasible_dropped": drawn - n,
        "seed": seed,
    }
    figures.update(gap_report(problems, analytic, exact))
    # The same repair without its final root search: what the search buys.
    bare = gap_report(problems, [solve_analytic(p, polish_steps=0) for p in problems], exact)
    for key in ("gap_p99", "gap_max", "fraction_within_1pct"):
        figures[f"{key}_without_root_search"] = bare[key]
    t_analytic = time_per_solve_us(solve_analytic, problems, repeats)
    t_exact = time_per_solve_us(solve_exact, problems[:timed], repeats)
    slsqp_cases = problems[:slsqp_n]
    # Two calls each: SLSQP takes milliseconds, and a single call would charge it any
    # scheduler noise, flattering the speed-up.
    t_slsqp = time_per_solve_us(solve_slsqp, slsqp_cases, 2)
    figures.update(
        {
            "analytic_median_us": float(np.median(t_analytic)),
            "analytic_p99_us": float(np.percentile(t_analytic, 99)),
            "analytic_max_us": float(t_analytic.max()),
            "analytic_median_us_when_optimal": float(
                np.median(t_analytic[[a.status is SolutionStatus.OPTIMAL for a in analytic]])
            ),
            "exact_median_us": float(np.median(t_exact)),
            "exact_p99_us": float(np.percentile(t_exact, 99)),
            "slsqp_median_us": float(np.median(t_slsqp)),
            "slsqp_p99_us": float(np.percentile(t_slsqp, 99)),
            "slsqp_starts": SLSQP_STARTS,
            "speedup_slsqp_over_analytic": float(np.median(t_slsqp) / np.median(t_analytic)),
            "speedup_exact_over_analytic": float(np.median(t_exact) / np.median(t_analytic)),
        }
    )
    figures.update(slsqp_report(slsqp_cases, exact[:slsqp_n]))
    return figures
