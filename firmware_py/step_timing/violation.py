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
import math

from firmware_py.step_timing.inner import AxisData, cost_at, violation_at

# Two violations this close (relative) count as tied; the tie goes to the lower eq. 7 cost.
_TIE_REL = 1e-12


def _lines(ax: AxisData, ay: AxisData) -> list[tuple[int, float, float]]:
    """The affine pieces ``(axis, alpha, beta)`` of ``e_k(c) = max(0, alpha c + beta)``."""
    lines = []
    for k, (xi, _u0, lo, hi, target, tol) in enumerate((ax, ay)):
        d = xi - target
        lines.append((k, xi - hi, d - tol))
        lines.append((k, lo - xi, -d - tol))
    return lines


def _piece_vertex(
    lines: list[tuple[int, float, float]], left: float, right: float
) -> float | None:
    """The minimiser of the quadratic piece of ``P`` on ``[left, right]``, clipped to it."""
    mid = 0.5 * (left + right)
    best: list[tuple[float, float] | None] = [None, None]
    for k, alpha, beta in lines:
        value = alpha * mid + beta
        if value > 0.0 and (best[k] is None or value > best[k][0] * mid + best[k][1]):
            best[k] = (alpha, beta)
    s_aa = 0.0
    s_ab = 0.0
    for pair in best:
        if pair is not None:
            s_aa += pair[0] * pair[0]
            s_ab += pair[0] * pair[1]
    if s_aa <= 0.0:
        return None
    vertex = -s_ab / s_aa
    return min(max(vertex, left), right)


def min_violation_c(
    c_lo: float, c_hi: float, ax: AxisData, ay: AxisData, a1: float, a2: float
) -> float:
    """The ``c`` in ``[c_lo, c_hi]`` minimising the tolerance violation ``P(c)``.

    Ties (a flat minimum, which needs a DCM exactly on a CoP-box edge) go to the candidate with
    the lower eq. 7 cost.
    """
    lines = _lines(ax, ay)
    points = [c_lo, c_hi]
    for _k, alpha, beta in lines:
        if alpha != 0.0:
            root = -beta / alpha
            if math.isfinite(root) and c_lo < root < c_hi:
                points.append(root)
    points.sort()
    candidates = list(points)
    for left, right in itertools.pairwise(points):
        vertex = _piece_vertex(lines, left, right)
        if vertex is not None:
            candidates.append(vertex)
    best_c = candidates[0]
    best_p = violation_at(best_c, ax, ay)
    best_j = cost_at(best_c, ax, ay, a1, a2)
    for c in candidates[1:]:
        p = violation_at(c, ax, ay)
        if p < best_p * (1.0 - _TIE_REL):
            best_c, best_p, best_j = c, p, cost_at(c, ax, ay, a1, a2)
        elif p <= best_p * (1.0 + _TIE_REL):
            j = cost_at(c, ax, ay, a1, a2)
            if j < best_j:
                best_c, best_p, best_j = c, min(p, best_p), j
    return best_c
