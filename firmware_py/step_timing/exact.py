"""The exact (reference) solver of eq. 7: closed-form inner problem, 1-D outer search.

For a fixed ``c = sigma - 1`` the best CoP is the per-axis clipped stationary point
(:mod:`~firmware_py.step_timing.inner`), which gives ``J*(c)`` in closed form. ``J*`` is
continuous and piecewise smooth: a kink wherever a clip switches on or off. Every kink is the
root of a quadratic or linear equation in ``c`` (listed in :func:`kinks`), so the outer search
over the feasible interval ``[f_lo, f_hi]`` is:

1. a dense grid uniform in ``tau`` (geometric in ``sigma``) plus every kink, both ends and the
   closed-form stationary points of the piece where no axis is clipped;
2. ``J*`` on the grid, vectorised with numpy;
3. Brent refinement (:mod:`~firmware_py.step_timing.brent`) on each side of the best few local
   minima of the grid. Neighbouring grid points bracket one smooth piece, because the kinks are
   grid points, and kinks/ends are candidates themselves: minima at a kink or a bound are exact.

When no ``c`` meets the tolerances the answer is the minimum-violation timing
(:mod:`~firmware_py.step_timing.violation`), flagged infeasible.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from firmware_py.step_timing.brent import minimize_bounded
from firmware_py.step_timing.inner import (
    AxisData,
    axes_of,
    axis_cop,
    axis_is_free,
    cost_and_slope,
    cost_at,
    feasible_interval,
    solution_at,
)
from firmware_py.step_timing.problem import SolutionStatus, StepTimingProblem, StepTimingSolution
from firmware_py.step_timing.search import slope_root
from firmware_py.step_timing.violation import min_violation_c

_EPS = 2.220446049250313e-16
_POLISH_BRACKET = 1e-7  # relative half-width around Brent's point for the slope search
GRID_POINTS = 512  # samples of tau over the feasible interval
REFINED_MINIMA = 4  # local minima of the grid refined by Brent


def solve_exact(problem: StepTimingProblem) -> StepTimingSolution:
    """The global optimum of eq. 7, better than 1e-12 relative in cost (the reference solver)."""
    ax, ay = axes_of(problem)
    a1, a2 = problem.weights
    t_min, t_max = problem.remaining_time_bounds
    c_bounds = (math.expm1(problem.omega * t_min), math.expm1(problem.omega * t_max))
    f_lo, f_hi = feasible_interval(c_bounds[0], c_bounds[1], ax, ay)
    if f_lo > f_hi:
        c = min_violation_c(c_bounds[0], c_bounds[1], ax, ay, a1, a2)
        return solution_at(problem, c, ax, ay, SolutionStatus.INFEASIBLE, c_bounds)
    c = best_c(problem.omega, f_lo, f_hi, ax, ay, a1, a2)
    free = (
        f_lo < c < f_hi
        and axis_is_free(c, ax, a1, a2, axis_cop(c, ax, a1, a2))
        and axis_is_free(c, ay, a1, a2, axis_cop(c, ay, a1, a2))
    )
    status = SolutionStatus.OPTIMAL if free else SolutionStatus.CLAMPED
    return solution_at(problem, c, ax, ay, status, c_bounds)


def best_c(
    omega: float, f_lo: float, f_hi: float, ax: AxisData, ay: AxisData, a1: float, a2: float
) -> float:
    """The global minimiser of ``J*(c)`` over ``[f_lo, f_hi]`` (see the module docstring)."""
    if f_lo >= f_hi:
        return f_lo
    tau = np.linspace(math.log1p(f_lo) / omega, math.log1p(f_hi) / omega, GRID_POINTS)
    grid = np.expm1(omega * tau)
    grid[0], grid[-1] = f_lo, f_hi
    extra = [
        k
        for k in kinks(ax, a1, a2) + kinks(ay, a1, a2) + free_stationary_points(ax, ay, a1, a2)
        if f_lo < k < f_hi
    ]
    points = np.unique(np.concatenate((grid, np.asarray(extra, dtype=float))))
    costs = grid_costs(points, ax, a1, a2) + grid_costs(points, ay, a1, a2)
    f = lambda c: cost_at(c, ax, ay, a1, a2)  # noqa: E731
    best_i = int(np.argmin(costs))
    best_x = float(points[best_i])
    best_f = f(best_x)
    for i in _local_minima(costs)[:REFINED_MINIMA]:
        for left, right in ((i - 1, i), (i, i + 1)):
            if left < 0 or right >= points.size:
                continue
            x, fx = _refine(f, float(points[left]), float(points[right]), ax, ay, a1, a2)
            if fx < best_f:
                best_x, best_f = x, fx
        x = float(points[i])
        fx = f(x)
        if fx < best_f:
            best_x, best_f = x, fx
    return best_x


def _refine(
    f: Callable[[float], float],
    left: float,
    right: float,
    ax: AxisData,
    ay: AxisData,
    a1: float,
    a2: float,
) -> tuple[float, float]:
    """Brent on ``(left, right)``, then the slope root next to Brent's point.

    Brent locates the minimum robustly but, comparing costs, only to ``sqrt(eps)`` in ``c``; a
    bracketed root search on the analytic slope around its point finishes to a few ulps.
    """
    x, fx = minimize_bounded(f, left, right)
    delta = _POLISH_BRACKET * abs(x) + 1e-300
    lo = max(left, x - delta)
    hi = min(right, x + delta)
    _j, g_lo = cost_and_slope(lo, ax, ay, a1, a2)
    _j, g_hi = cost_and_slope(hi, ax, ay, a1, a2)
    if g_lo < 0.0 < g_hi:
        xr, fr = slope_root(lo, g_lo, hi, g_hi, ax, ay, a1, a2, 60, 4.0 * _EPS)
        if fr < fx:
            return xr, fr
    return x, fx


def _local_minima(costs: np.ndarray) -> list[int]:
    """Indices of the local minima of a sampled function, lowest first."""
    n = costs.size
    if n == 1:
        return [0]
    left = np.empty(n, dtype=bool)
    right = np.empty(n, dtype=bool)
    left[0] = True
    left[1:] = costs[1:] <= costs[:-1]
    right[-1] = True
    right[:-1] = costs[:-1] <= costs[1:]
    idx = np.flatnonzero(left & right)
    return [int(i) for i in idx[np.argsort(costs[idx], kind="stable")]]


def grid_costs(c: np.ndarray, axis: AxisData, a1: float, a2: float) -> np.ndarray:
    """The per-axis ``J*`` at every ``c`` of an array: :func:`inner.axis_cop` vectorised."""
    xi, u0, lo, hi, target, tol = axis
    r = (xi - target) + c * xi
    den = a1 + a2 * c * c
    pos = c > 0.0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        stat = np.where(den > 0.0, (a1 * u0 + a2 * c * r) / den, u0)
        t_lo = np.where(pos, (r - tol) / c, -np.inf)
        t_hi = np.where(pos, (r + tol) / c, np.inf)
    lo_e = np.maximum(lo, t_lo)
    hi_e = np.minimum(hi, t_hi)
    u = np.where(
        lo_e <= hi_e,
        np.minimum(np.maximum(stat, lo_e), hi_e),
        np.where(t_hi < lo, lo, hi),
    )
    e = (xi - target) + c * (xi - u)
    du = u - u0
    return a1 * du * du + a2 * e * e


def kinks(axis: AxisData, a1: float, a2: float) -> list[float]:
    """Every ``c >= 0`` at which a clip of this axis can switch (roots of quadratics in ``c``).

    * stationary point on a box end ``B``:
      ``a2 (xi - B) c^2 + a2 (xi - xi*) c + a1 (u0 - B) = 0``;
    * stationary residual ``xi_T - xi*`` on ``s tol`` (``s = +-1``):
      ``-s tol a2 c^2 + a1 (xi - u0) c + a1 (xi - xi*) - s tol a1 = 0``;
    * tolerance-interval end on a box end: ``(xi - B) c + (xi - xi*) - s tol = 0``.
    """
    xi, u0, lo, hi, target, tol = axis
    d = xi - target
    roots: list[float] = []
    for bound in (lo, hi):
        roots += _quadratic_roots(a2 * (xi - bound), a2 * d, a1 * (u0 - bound))
    if math.isfinite(tol):
        for s in (1.0, -1.0):
            roots += _quadratic_roots(-s * tol * a2, a1 * (xi - u0), a1 * d - s * tol * a1)
            for bound in (lo, hi):
                roots += _quadratic_roots(0.0, xi - bound, d - s * tol)
    return [r for r in roots if r >= 0.0 and math.isfinite(r)]


def free_stationary_points(ax: AxisData, ay: AxisData, a1: float, a2: float) -> list[float]:
    """The stationary points of ``J*`` where neither axis is clipped (the line-fit optimum).

    There ``J* = a1 a2 |b + c a|^2 / (a1 + a2 c^2)`` with ``a = u0 - xi`` and ``b = xi* - xi``,
    whose slope vanishes at the roots of
    ``-a2 (a.b) c^2 + (a1 |a|^2 - a2 |b|^2) c + a1 (a.b) = 0``.
    """
    a_x, a_y = ax[1] - ax[0], ay[1] - ay[0]
    b_x, b_y = ax[4] - ax[0], ay[4] - ay[0]
    ab = a_x * b_x + a_y * b_y
    aa = a_x * a_x + a_y * a_y
    bb = b_x * b_x + b_y * b_y
    roots = _quadratic_roots(-a2 * ab, a1 * aa - a2 * bb, a1 * ab)
    return [r for r in roots if r >= 0.0 and math.isfinite(r)]


def _quadratic_roots(qa: float, qb: float, qc: float) -> list[float]:
    """The real roots of ``qa x^2 + qb x + qc = 0`` (numerically stable form)."""
    if qa == 0.0:
        return [-qc / qb] if qb != 0.0 else []
    disc = qb * qb - 4.0 * qa * qc
    if disc < 0.0:
        return []
    q = -0.5 * (qb + math.copysign(math.sqrt(disc), qb))
    if q == 0.0:
        return [0.0]
    return [q / qa, qc / q]
