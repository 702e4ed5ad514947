"""The minimum-violation timing for problems whose DCM tolerance cannot be met.

With the best CoP in the box, the distance by which ``xi_T,k`` misses its tolerance interval is
``e_k(c) = max(0, c (xi - hi) + d - tol, c (lo - xi) - d - tol)`` with ``d = xi - xi*`` and
``c = sigma - 1`` (see :func:`~firmware_py.step_timing.inner.violation_at`): the maximum of
affine functions, hence convex and piecewise linear. The violation ``P(c) = sum_k e_k(c)^2`` is
therefore convex and piecewise quadratic, and its minimum over ``[c_lo, c_hi]`` is found exactly
by enumerating the breakpoints and the vertex of each quadratic piece: O(1), no iteration.
"""

from __future__ import annotations

import itertools

from firmware_py.step_timing.inner import AxisData, cost_at, violation_at

# Two violations this close (relative) count as tied; the tie goes to the lower eq. 7 cost.
_TIE_REL = 1e-12


def _lines(ax: AxisData, ay: AxisData) -> tuple[tuple[float, float, float, float], ...]:
    """``(alpha1, beta1, alpha2, beta2)`` per axis: ``e_k = max(0, alpha c + beta)``."""
    out = []
    for xi, _u0, lo, hi, target, tol in (ax, ay):
        d = xi - target
        out.append((xi - hi, d - tol, lo - xi, -d - tol))
    return tuple(out)


def _piece_vertex(
    lines: tuple[tuple[float, float, float, float], ...], left: float, right: float
) -> float:
    """The minimiser of the quadratic piece of ``P`` on ``[left, right]``, clipped to it."""
    mid = 0.5 * (left + right)
    s_aa = 0.0
    s_ab = 0.0
    for alpha1, beta1, alpha2, beta2 in lines:
        v1 = alpha1 * mid + beta1
        v2 = alpha2 * mid + beta2
        if v1 >= v2 and v1 > 0.0:
            s_aa += alpha1 * alpha1
            s_ab += alpha1 * beta1
        elif v2 > v1 and v2 > 0.0:
            s_aa += alpha2 * alpha2
            s_ab += alpha2 * beta2
    if s_aa <= 0.0:
        return mid  # P is constant on this piece
    vertex = -s_ab / s_aa
    return left if vertex < left else (right if vertex > right else vertex)


def min_violation_c(
    c_lo: float, c_hi: float, ax: AxisData, ay: AxisData, a1: float, a2: float
) -> float:
    """The ``c`` in ``[c_lo, c_hi]`` minimising the tolerance violation ``P(c)``.

    Ties (a flat minimum, which needs a DCM exactly on a CoP-box edge) go to the candidate with
    the lower eq. 7 cost.
    """
    lines = _lines(ax, ay)
    points = [c_lo, c_hi]
    for alpha1, beta1, alpha2, beta2 in lines:
        for alpha, beta in ((alpha1, beta1), (alpha2, beta2)):
            if alpha != 0.0:
                root = -beta / alpha
                if c_lo < root < c_hi:  # also drops the infinite roots of tol = inf
                    points.append(root)
    points.sort()
    candidates = points + [_piece_vertex(lines, l, r) for l, r in itertools.pairwise(points)]
    values = [violation_at(c, ax, ay) for c in candidates]
    best_p = min(values)
    tied = [c for c, v in zip(candidates, values, strict=True) if v <= best_p * (1.0 + _TIE_REL)]
    if len(tied) == 1 or min(tied) == max(tied):
        return tied[0]
    return min(tied, key=lambda c: cost_at(c, ax, ay, a1, a2))
