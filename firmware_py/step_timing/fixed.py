"""The fixed-timing baseline (eq. 5): keep the nominal step time, aim the CoP at the target.

With the remaining time ``tau`` held at its nominal value, ``sigma = exp(omega tau)``, the CoP
that brings the DCM exactly onto ``xi_T*`` at the end of the step is (eq. 4 solved for ``u``)::

    u = (sigma xi - xi_T*) / (sigma - 1) = xi + (xi - xi_T*) / c,      c = sigma - 1,

clamped per axis into the CoP box; ``xi_T`` then follows from eq. 4. This is Englsberger's CP
controller, the paper's "fixed" row of Table I.

As ``sigma -> 1`` (``tau -> 0``) the unclamped CoP diverges towards ``sign(xi - xi_T*) inf``, so
the clamped CoP tends to the box end on that side: at ``tau = 0`` exactly the solver returns that
limit (the upper end if ``xi > xi_T*``, the lower if ``xi < xi_T*``, and ``xi`` clipped into the box
if they are equal), although the CoP no longer moves the DCM there.

Status: optimal when the target is met without clamping (the CoP is inside the box), clamped
when the CoP or the nominal time had to be clamped but the DCM tolerance still holds, infeasible
when the clamped CoP misses the tolerance.
"""

from __future__ import annotations

import math

from firmware_py.errors import ProblemError
from firmware_py.step_timing.problem import SolutionStatus, StepTimingProblem, StepTimingSolution


def _axis(c: float, xi: float, target: float, lo: float, hi: float) -> tuple[float, bool]:
    """The clamped eq. 5 CoP of one axis and whether it was clamped."""
    if c > 0.0:
        u = xi + (xi - target) / c
    elif xi > target:
        return hi, True
    elif xi < target:
        return lo, True
    else:
        u = xi
    if u < lo:
        return lo, True
    if u > hi:
        return hi, True
    return u, False


def solve_fixed(problem: StepTimingProblem) -> StepTimingSolution:
    """Eq. 5 at the nominal remaining time (clamped into ``remaining_time_bounds``).

    Raises:
        ProblemError: ``remaining_time_nominal`` is missing.
    """
    tau = problem.remaining_time_nominal
    if tau is None:
        raise ProblemError("remaining_time_nominal: required by the fixed-timing solver (eq. 5)")
    t_min, t_max = problem.remaining_time_bounds
    time_clamped = not t_min <= tau <= t_max
    tau = min(max(tau, t_min), t_max)
    c = math.expm1(problem.omega * tau)
    xi_x, xi_y = problem.dcm
    xs_x, xs_y = problem.dcm_target
    (lo_x, hi_x), (lo_y, hi_y) = problem.cop_bounds
    u_x, clamped_x = _axis(c, xi_x, xs_x, lo_x, hi_x)
    u_y, clamped_y = _axis(c, xi_y, xs_y, lo_y, hi_y)
    end_x = xi_x + c * (xi_x - u_x)
    end_y = xi_y + c * (xi_y - u_y)
    e_x = end_x - xs_x
    e_y = end_y - xs_y
    tol_x, tol_y = problem.dcm_tolerance
    # Unclamped axes meet the target by construction; only a clamped one can miss it.
    missed = (clamped_x and abs(e_x) > tol_x) or (clamped_y and abs(e_y) > tol_y)
    if missed:
        status = SolutionStatus.INFEASIBLE
    elif clamped_x or clamped_y or time_clamped:
        status = SolutionStatus.CLAMPED
    else:
        status = SolutionStatus.OPTIMAL
    a1, a2 = problem.weights
    du_x = u_x - problem.cop_nominal[0]
    du_y = u_y - problem.cop_nominal[1]
    return StepTimingSolution(
        cop=(u_x, u_y),
        remaining_time=tau,
        dcm_end=(end_x, end_y),
        cost=a1 * (du_x * du_x + du_y * du_y) + a2 * (e_x * e_x + e_y * e_y),
        status=status,
    )
