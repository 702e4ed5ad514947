"""Bracketed root search on the slope ``dJ*/dc``, shared by the analytic and exact solvers.

Comparing cost values pins a smooth minimum down only to ``sqrt(eps)`` in ``c``; a sign change
of the analytic slope (:func:`~firmware_py.step_timing.inner.cost_and_slope`) pins it down to a
few ulps. The search is Brent's root finder (R. P. Brent, *Algorithms for Minimization without
Derivatives*, 1973, ch. 4: inverse quadratic interpolation and secant steps, with bisection as
the safeguard), so it keeps a bracket: a jump of the slope at a kink ends the search at the kink,
which is then the minimum.
"""

from __future__ import annotations

import math

from firmware_py.step_timing.inner import AxisData, cost_and_slope

_EPS = 2.220446049250313e-16


def slope_root(
    left: float,
    g_left: float,
    right: float,
    g_right: float,
    ax: AxisData,
    ay: AxisData,
    a1: float,
    a2: float,
    steps: int,
    xtol: float,
) -> tuple[float, float]:
    """The best ``(c, J*(c))`` met while bracketing a root of the slope in ``[left, right]``.

    Requires ``g_left < 0 < g_right``. Stops after ``steps`` slope evaluations, at a zero slope,
    or when the bracket is narrower than about ``xtol * |c|``.
    """
    a, fa = left, g_left
    b, fb = right, g_right
    c, fc = a, fa
    d = e = b - a
    best_c = left
    best_j = math.inf
    for _ in range(steps):
        if (fb > 0.0) == (fc > 0.0):
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, fa = b, fb
            b, fb = c, fc
            c, fc = a, fa
        tol1 = 2.0 * _EPS * abs(b) + 0.5 * xtol * abs(b)
        xm = 0.5 * (c - b)
        if abs(xm) <= tol1 or fb == 0.0:
            break
        if abs(e) >= tol1 and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                p = 2.0 * xm * s
                q = 1.0 - s
            else:
                q = fa / fc
                r = fb / fc
                p = s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            p = abs(p)
            if 2.0 * p < min(3.0 * xm * q - abs(tol1 * q), abs(e * q)):
                e = d
                d = p / q
            else:
                d = e = xm
        else:
            d = e = xm
        a, fa = b, fb
        b += d if abs(d) > tol1 else math.copysign(tol1, xm)
        jb, fb = cost_and_slope(b, ax, ay, a1, a2)
        if jb < best_j:
            best_c, best_j = b, jb
    return best_c, best_j
