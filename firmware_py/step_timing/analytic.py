"""The paper's simplified solution of eq. 7 (Fig. 5), with an O(1) constraint repair.

Line fit (walking.md §4.1): ``u``, ``xi`` and ``xi_T`` are collinear (eq. 4), on a line ``l``
through the measured DCM ``xi``. For a direction ``d`` of ``l`` the best ``u`` and ``xi_T`` are
the feet of the perpendiculars from ``u0`` and ``xi_T*``; the best ``d`` is the principal
direction of ``M = a1 a a^T + a2 b b^T`` (``a = u0 - xi``, ``b = xi_T* - xi``, uncentred because
``l`` must pass through ``xi``): ``theta = atan2(2 M_xy, M_xx - M_yy) / 2``. With the signed
positions ``s_u = d.a`` and ``s_xi = d.b`` on ``l``, ``sigma = 1 + |s_xi| / |s_u|``, valid when
``s_u s_xi < 0`` (``u`` and ``xi_T`` on opposite sides of ``xi``). When that answer meets every
bound it is the exact optimum of eq. 7 (status optimal).

Repair, otherwise (status clamped), in a bounded number of operations (O(1)):

* if no timing can meet the tolerances, the closed-form minimum-violation timing
  (:mod:`~firmware_py.step_timing.violation`, status infeasible);
* else the best, by eq. 7 cost, of a few candidate timings, each clamped into the interval of
  timings that can meet the tolerances: the line-fit ``sigma``; the ``sigma`` that keeps
  ``xi_T`` at its foot on ``l`` after ``u`` is clamped *along* ``l`` into the CoP box; and the
  two ends of the interval (which also cover the degenerate cases: ``xi ~ u0`` wants the longest
  step, ``xi ~ xi_T*`` the shortest, and ``a.b >= 0`` has its optimum at an end);
* for each candidate the CoP is the per-axis closed-form optimum for that timing
  (:func:`~firmware_py.step_timing.inner.axis_cop`) and ``xi_T`` comes from eq. 4, so the
  dynamics hold exactly. That CoP is never worse than the point of ``l`` clamped into the box at
  the same timing (that point is one of its feasible choices);
* a bracketed root search (Brent's method, :mod:`~firmware_py.step_timing.search`) on
  ``dJ*/dsigma`` next to the best candidate, at most ``POLISH_STEPS`` slope evaluations. The
  candidates alone leave gaps of several per cent (up to 3.6x on lateral pushes) where the
  optimum lies inside a smooth piece of ``J*``, typically with one axis on the CoP box.
"""

from __future__ import annotations

import math

from firmware_py.step_timing.inner import (
    AxisData,
    cost_and_slope,
    feasible_interval,
    solution_at,
)
from firmware_py.step_timing.problem import SolutionStatus, StepTimingProblem, StepTimingSolution
from firmware_py.step_timing.search import slope_root
from firmware_py.step_timing.violation import min_violation_c

# |M_xx - M_yy| + |2 M_xy| below this fraction of trace(M): tied eigenvalues, any direction
# fits equally well, and atan2(0, 0) would pick one arbitrarily.
_TIE_REL = 1e-12

# Slope evaluations of the final secant search, and its relative stopping width in c.
POLISH_STEPS = 16
_POLISH_XTOL = 1e-7

_OPTIMAL = SolutionStatus.OPTIMAL
_CLAMPED = SolutionStatus.CLAMPED
_INFEASIBLE = SolutionStatus.INFEASIBLE


def solve_analytic(
    problem: StepTimingProblem, *, polish_steps: int = POLISH_STEPS
) -> StepTimingSolution:
    """Solve eq. 7 by the line fit, repairing it in O(1) when a bound is active.

    ``polish_steps`` caps the slope evaluations of the final root search; 0 leaves the repair
    at the best clamped candidate (how much the search buys is measured by
    ``strider bench solver``).
    """
    xi_x, xi_y = problem.dcm
    u0_x, u0_y = problem.cop_nominal
    xs_x, xs_y = problem.dcm_target
    a1, a2 = problem.weights
    omega = problem.omega
    t_min, t_max = problem.remaining_time_bounds
    c_lo = math.expm1(omega * t_min)
    c_hi = math.expm1(omega * t_max)
    a_x = u0_x - xi_x
    a_y = u0_y - xi_y
    b_x = xs_x - xi_x
    b_y = xs_y - xi_y
    d_x, d_y = fit_direction(a_x, a_y, b_x, b_y, a1, a2)
    s_u = d_x * a_x + d_y * a_y
    s_xi = d_x * b_x + d_y * b_y
    c_line = -s_xi / s_u if s_u * s_xi < 0.0 else -1.0
    if c_lo <= c_line <= c_hi:
        u_x = xi_x + s_u * d_x
        u_y = xi_y + s_u * d_y
        (lo_x, hi_x), (lo_y, hi_y) = problem.cop_bounds
        if lo_x <= u_x <= hi_x and lo_y <= u_y <= hi_y:
            e_x = (xi_x - xs_x) + c_line * (xi_x - u_x)
            e_y = (xi_y - xs_y) + c_line * (xi_y - u_y)
            tol_x, tol_y = problem.dcm_tolerance
            if abs(e_x) <= tol_x and abs(e_y) <= tol_y:
                du_x = u_x - u0_x
                du_y = u_y - u0_y
                return StepTimingSolution(
                    cop=(u_x, u_y),
                    remaining_time=math.log1p(c_line) / omega,
                    dcm_end=(xs_x + e_x, xs_y + e_y),
                    cost=a1 * (du_x * du_x + du_y * du_y) + a2 * (e_x * e_x + e_y * e_y),
                    status=_OPTIMAL,
                )
    return _repair(problem, c_line, s_u, s_xi, d_x, d_y, c_lo, c_hi, polish_steps)


def fit_direction(
    a_x: float, a_y: float, b_x: float, b_y: float, a1: float, a2: float
) -> tuple[float, float]:
    """The unit direction of ``l``: the principal axis of ``M = a1 a a^T + a2 b b^T``.

    ``a = u0 - xi`` and ``b = xi_T* - xi`` [m]; ``theta = atan2(2 M_xy, M_xx - M_yy) / 2``.
    """
    m_xx = a1 * a_x * a_x + a2 * b_x * b_x
    m_yy = a1 * a_y * a_y + a2 * b_y * b_y
    m_2xy = 2.0 * (a1 * a_x * a_y + a2 * b_x * b_y)
    m_h = m_xx - m_yy
    if abs(m_h) + abs(m_2xy) > _TIE_REL * (m_xx + m_yy):
        theta = 0.5 * math.atan2(m_2xy, m_h)
        return math.cos(theta), math.sin(theta)
    return tied_direction(a_x, a_y, b_x, b_y)


def tied_direction(a_x: float, a_y: float, b_x: float, b_y: float) -> tuple[float, float]:
    """The bisector of ``a`` and ``-b`` (unit), the fit's direction when ``M`` is isotropic."""
    n_a = math.hypot(a_x, a_y)
    n_b = math.hypot(b_x, b_y)
    v_x = (a_x / n_a if n_a > 0.0 else 0.0) - (b_x / n_b if n_b > 0.0 else 0.0)
    v_y = (a_y / n_a if n_a > 0.0 else 0.0) - (b_y / n_b if n_b > 0.0 else 0.0)
    n_v = math.hypot(v_x, v_y)
    if n_v == 0.0:
        return 1.0, 0.0
    return v_x / n_v, v_y / n_v


def _repair(
    problem: StepTimingProblem,
    c_line: float,
    s_u: float,
    s_xi: float,
    d_x: float,
    d_y: float,
    c_lo: float,
    c_hi: float,
    polish_steps: int,
) -> StepTimingSolution:
    """The clamped (or minimum-violation) answer when the line fit violates a bound."""
    (lo_x, hi_x), (lo_y, hi_y) = problem.cop_bounds
    xi_x, xi_y = problem.dcm
    tol_x, tol_y = problem.dcm_tolerance
    ax: AxisData = (xi_x, problem.cop_nominal[0], lo_x, hi_x, problem.dcm_target[0], tol_x)
    ay: AxisData = (xi_y, problem.cop_nominal[1], lo_y, hi_y, problem.dcm_target[1], tol_y)
    a1, a2 = problem.weights
    c_bounds = (c_lo, c_hi)
    f_lo, f_hi = feasible_interval(c_lo, c_hi, ax, ay)
    if f_lo > f_hi:
        c = min_violation_c(c_lo, c_hi, ax, ay, a1, a2)
        return solution_at(problem, c, ax, ay, _INFEASIBLE, c_bounds)
    best_c = f_lo
    if f_hi > f_lo:
        candidates = [f_lo, f_hi]
        if c_line >= 0.0:
            for c in (c_line, _along_line_c(s_u, s_xi, d_x, d_y, ax, ay)):
                # Clamped candidates often land on an end: evaluate each timing once.
                if f_lo < c < f_hi and c not in candidates:
                    candidates.append(c)
        best_c = _polish(candidates, ax, ay, a1, a2, polish_steps)
    return solution_at(problem, best_c, ax, ay, _CLAMPED, c_bounds)


def _along_line_c(
    s_u: float, s_xi: float, d_x: float, d_y: float, ax: AxisData, ay: AxisData
) -> float:
    """``c`` keeping ``xi_T`` at its foot on ``l`` once ``u`` is clamped along ``l`` into the
    box; ``-1`` when ``l`` misses the box or the clamped ``u`` is on ``xi_T``'s side."""
    t_lo = -math.inf
    t_hi = math.inf
    for d, (xi, _u0, lo, hi, _target, _tol) in ((d_x, ax), (d_y, ay)):
        if d != 0.0:
            t_a = (lo - xi) / d
            t_b = (hi - xi) / d
            if t_a > t_b:
                t_a, t_b = t_b, t_a
            t_lo = max(t_lo, t_a)
            t_hi = min(t_hi, t_b)
        elif not lo <= xi <= hi:
            return -1.0
    if t_lo > t_hi:
        return -1.0
    t = t_lo if s_u < t_lo else (t_hi if s_u > t_hi else s_u)
    if t * s_xi >= 0.0:
        return -1.0
    return -s_xi / t


def _polish(
    candidates: list[float], ax: AxisData, ay: AxisData, a1: float, a2: float, steps: int
) -> float:
    """The best candidate timing, improved by a root search on ``dJ*/dc`` next to it.

    ``J*`` is C1 except where the binding end of an axis's interval switches from the box to
    the tolerance, and in practice unimodal: the nearest candidate on the descent side whose
    slope has the opposite sign brackets a local minimum. A fixed number of slope evaluations
    (``steps``) keeps it O(1); the result is kept only if it lowers the cost.
    """
    points = sorted((c, *cost_and_slope(c, ax, ay, a1, a2)) for c in candidates)
    best = min(range(len(points)), key=lambda k: points[k][1])
    c0, j0, g0 = points[best]
    if g0 < 0.0:
        right = next((p for p in points[best + 1 :] if p[2] > 0.0), None)
        if right is None:
            return c0
        x, jx = slope_root(c0, g0, right[0], right[2], ax, ay, a1, a2, steps, _POLISH_XTOL)
    elif g0 > 0.0:
        left = next((p for p in reversed(points[:best]) if p[2] < 0.0), None)
        if left is None:
            return c0
        x, jx = slope_root(left[0], left[2], c0, g0, ax, ay, a1, a2, steps, _POLISH_XTOL)
    else:
        return c0
    return x if jx < j0 else c0
