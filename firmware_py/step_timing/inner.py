"""The inner problem of eq. 7: the best CoP for a fixed step timing, in closed form per axis.

Everything here is parametrised by ``c = sigma - 1 = expm1(omega * tau) >= 0`` rather than by
``sigma``: the dynamics read ``xi_T = xi + c (xi - u)``, which stays precise as ``tau -> 0``.

For a fixed ``c`` the objective separates per axis ``k`` (the CoP box is axis-aligned and the
weights are scalars) into a 1-D convex quadratic in ``u_k``::

    a1 (u_k - u0_k)^2 + a2 (r_k - c u_k)^2,      r_k = (xi_k - xi*_k) + c xi_k,

whose minimiser is the stationary point ``(a1 u0 + a2 c r) / (a1 + a2 c^2)`` clipped to the box
intersected with the tolerance interval ``|r - c u| <= tol``, i.e.
``u in [(r - tol) / c, (r + tol) / c]``. When that intersection is empty the axis cannot meet
its tolerance at this ``c``: the answer is the box end nearest to the tolerance interval, the CoP
that brings ``xi_T`` closest to the tolerance box (the minimum-violation rule).

An axis is a plain tuple ``(xi, u0, lo, hi, target, tol)`` [m] so that the analytic solver can
call these functions without building objects.
"""

from __future__ import annotations

import math

from firmware_py.step_timing.problem import SolutionStatus, StepTimingProblem, StepTimingSolution

AxisData = tuple[float, float, float, float, float, float]

_INF = math.inf
_EPS = 2.220446049250313e-16
_TOUCH_ULPS = 16.0  # an empty interval narrower than this many ulps counts as touching


def axes_of(problem: StepTimingProblem) -> tuple[AxisData, AxisData]:
    """The x and y axis tuples ``(xi, u0, lo, hi, target, tol)`` of ``problem`` [m]."""
    (lo_x, hi_x), (lo_y, hi_y) = problem.cop_bounds
    return (
        (problem.dcm[0], problem.cop_nominal[0], lo_x, hi_x, problem.dcm_target[0],
         problem.dcm_tolerance[0]),
        (problem.dcm[1], problem.cop_nominal[1], lo_y, hi_y, problem.dcm_target[1],
         problem.dcm_tolerance[1]),
    )


def axis_cop(c: float, axis: AxisData, a1: float, a2: float) -> float:
    """The optimal CoP coordinate [m] of one axis for ``c = sigma - 1``."""
    xi, u0, lo, hi, target, tol = axis
    r = (xi - target) + c * xi
    den = a1 + a2 * c * c
    # den == 0 only for a1 == 0 at c == 0, where u does not enter the cost: hold the nominal.
    stat = (a1 * u0 + a2 * c * r) / den if den > 0.0 else u0
    if c > 0.0:
        t_lo = (r - tol) / c
        t_hi = (r + tol) / c
    else:
        # At c == 0 the CoP does not move xi_T: the tolerance does not restrict u.
        t_lo = -_INF
        t_hi = _INF
    lo_e = lo if lo > t_lo else t_lo
    hi_e = hi if hi < t_hi else t_hi
    if lo_e <= hi_e:
        return lo_e if stat < lo_e else (hi_e if stat > hi_e else stat)
    return lo if t_hi < lo else hi


def axis_is_free(c: float, axis: AxisData, a1: float, a2: float, u: float) -> bool:
    """Whether ``u`` is the unclipped stationary point of its axis (no bound active)."""
    xi, u0, lo, hi, target, _tol = axis
    den = a1 + a2 * c * c
    if den <= 0.0:
        return lo <= u0 <= hi
    stat = (a1 * u0 + a2 * c * ((xi - target) + c * xi)) / den
    return u == stat


def axis_cost(c: float, u: float, axis: AxisData, a1: float, a2: float) -> float:
    """``a1 (u - u0)^2 + a2 (xi_T - xi*)^2`` of one axis for CoP ``u`` and ``c``."""
    xi, u0, _lo, _hi, target, _tol = axis
    du = u - u0
    e = (xi - target) + c * (xi - u)
    return a1 * du * du + a2 * e * e


def cost_at(c: float, ax: AxisData, ay: AxisData, a1: float, a2: float) -> float:
    """``J*(c)``: the eq. 7 cost with the optimal CoP for this timing [weighted m^2]."""
    return axis_cost(c, axis_cop(c, ax, a1, a2), ax, a1, a2) + axis_cost(
        c, axis_cop(c, ay, a1, a2), ay, a1, a2
    )


def axis_cost_slope(c: float, axis: AxisData, a1: float, a2: float) -> tuple[float, float]:
    """``(J_k, dJ_k/dc)`` of one axis with its optimal CoP (the same clip as :func:`axis_cop`).

    Free or box-clipped CoP: by the envelope theorem ``dJ/dc = 2 a2 e (xi - u)`` with
    ``e = xi_T - xi*``. Tolerance-clipped CoP ``u = xi + (d -+ tol) / c``: ``e`` is fixed and
    ``du/dc = (xi - u) / c``, so ``dJ/dc = 2 a1 (u - u0) (xi - u) / c``.
    """
    xi, u0, lo, hi, target, tol = axis
    d = xi - target
    r = d + c * xi
    den = a1 + a2 * c * c
    stat = (a1 * u0 + a2 * c * r) / den if den > 0.0 else u0
    if c > 0.0:
        t_lo = (r - tol) / c
        t_hi = (r + tol) / c
    else:
        t_lo = -_INF
        t_hi = _INF
    lo_e = lo if lo > t_lo else t_lo
    hi_e = hi if hi < t_hi else t_hi
    on_tolerance = False
    if lo_e <= hi_e:
        if stat < lo_e:
            u = lo_e
            on_tolerance = lo_e == t_lo
        elif stat > hi_e:
            u = hi_e
            on_tolerance = hi_e == t_hi
        else:
            u = stat
    else:
        # Empty: this c cannot meet the tolerance and the CoP sits at the box end nearest the
        # tolerance interval. At an end of the feasible interval the two only touch, and
        # rounding may leave them an ulp apart; there the slope into the feasible interval is
        # the one of the CoP following the tolerance end, unless the stationary point lies
        # outside the box.
        touching = lo_e - hi_e <= _TOUCH_ULPS * _EPS * (
            (abs(r) + tol) / c + abs(lo) + abs(hi)
        )
        if t_hi < lo:
            u = lo
            on_tolerance = touching and stat > lo
        else:
            u = hi
            on_tolerance = touching and stat < hi
    du = u - u0
    e = d + c * (xi - u)
    slope = 2.0 * a1 * du * (xi - u) / c if on_tolerance else 2.0 * a2 * e * (xi - u)
    return a1 * du * du + a2 * e * e, slope


def cost_and_slope(
    c: float, ax: AxisData, ay: AxisData, a1: float, a2: float
) -> tuple[float, float]:
    """``(J*(c), dJ*/dc)`` with the optimal CoP (one-sided at a kink)."""
    jx, gx = axis_cost_slope(c, ax, a1, a2)
    jy, gy = axis_cost_slope(c, ay, a1, a2)
    return jx + jy, gx + gy


def feasible_interval(
    c_lo: float, c_hi: float, ax: AxisData, ay: AxisData
) -> tuple[float, float]:
    """The interval of ``c`` in ``[c_lo, c_hi]`` at which both tolerances can be met.

    Axis ``k`` is feasible at ``c`` iff its tolerance interval meets the box, i.e. iff both
    ``c (xi - hi) + (xi - xi*) - tol <= 0`` and ``c (lo - xi) - (xi - xi*) - tol <= 0``: four
    half-lines in ``c``, so the feasible set is an interval. Empty when ``lo > hi`` in the result.
    """
    f_lo = c_lo
    f_hi = c_hi
    for xi, _u0, lo, hi, target, tol in (ax, ay):
        d = xi - target
        for alpha, beta in ((xi - hi, d - tol), (lo - xi, -d - tol)):
            if alpha > 0.0:
                bound = -beta / alpha
                if bound < f_hi:
                    f_hi = bound
            elif alpha < 0.0:
                bound = -beta / alpha
                if bound > f_lo:
                    f_lo = bound
            elif beta > 0.0:
                return 1.0, 0.0
    return f_lo, f_hi


def violation_at(c: float, ax: AxisData, ay: AxisData) -> float:
    """``sum_k max(0, dist(xi_T,k, tolerance box))^2`` with the best CoP in the box [m^2]."""
    total = 0.0
    for xi, _u0, lo, hi, target, tol in (ax, ay):
        d = xi - target
        e = max(0.0, c * (xi - hi) + d - tol, c * (lo - xi) - d - tol)
        total += e * e
    return total


def solution_at(
    problem: StepTimingProblem,
    c: float,
    ax: AxisData,
    ay: AxisData,
    status: SolutionStatus,
    c_bounds: tuple[float, float],
) -> StepTimingSolution:
    """The solution for timing ``c`` with the per-axis optimal CoP; ``xi_T`` from eq. 4.

    ``c_bounds`` are ``(expm1(omega t_min), expm1(omega t_max))``: a ``c`` equal to one of them
    reports the exact time bound rather than ``log1p(c) / omega`` rounded.
    """
    a1, a2 = problem.weights
    ux = axis_cop(c, ax, a1, a2)
    uy = axis_cop(c, ay, a1, a2)
    if c == c_bounds[0]:
        tau = problem.remaining_time_bounds[0]
    elif c == c_bounds[1]:
        tau = problem.remaining_time_bounds[1]
    else:
        tau = math.log1p(c) / problem.omega
    return StepTimingSolution(
        cop=(ux, uy),
        remaining_time=tau,
        dcm_end=(ax[0] + c * (ax[0] - ux), ay[0] + c * (ay[0] - uy)),
        cost=axis_cost(c, ux, ax, a1, a2) + axis_cost(c, uy, ay, a1, a2),
        status=status,
    )
