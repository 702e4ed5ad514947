"""Bounded scalar minimisation by Brent's method (golden section with parabolic steps).

The algorithm of R. P. Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 5,
in the bounded form that ``scipy.optimize.fminbound`` also uses. It is written out here rather
than called through ``scipy.optimize.minimize_scalar`` because the exact solver refines several
brackets per solve: scipy's wrapper costs tens of microseconds per call (option parsing, an
``OptimizeResult``), its default ``xatol`` (1e-5) is far too loose for a reference solver, and
this keeps the refinement deterministic and free of numpy. The end points are never evaluated;
the caller compares them itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable

_GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))
_SQRT_EPS = math.sqrt(2.220446049250313e-16)


def _sign(value: float) -> float:
    return 1.0 if value >= 0.0 else -1.0


def minimize_bounded(
    f: Callable[[float], float],
    a: float,
    b: float,
    xatol: float = 1e-14,
    max_iter: int = 200,
) -> tuple[float, float]:
    """A local minimiser ``(x, f(x))`` of ``f`` on the open interval ``(a, b)``, ``a < b``.

    Converges to ``|x - x*| <= sqrt(eps) |x| + xatol / 3``, which puts ``f(x)`` within a few
    ulps of ``f(x*)`` at a smooth minimum.
    """
    x_w = x_v = x = a + _GOLDEN * (b - a)
    step = prev_step = 0.0
    fx = f(x)
    f_w = f_v = fx
    mid = 0.5 * (a + b)
    tol1 = _SQRT_EPS * abs(x) + xatol / 3.0
    tol2 = 2.0 * tol1
    for _ in range(max_iter):
        if abs(x - mid) <= tol2 - 0.5 * (b - a):
            break
        golden = True
        if abs(prev_step) > tol1:
            # Fit a parabola through x, w, v.
            r = (x - x_w) * (fx - f_v)
            q = (x - x_v) * (fx - f_w)
            p = (x - x_v) * q - (x - x_w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            older = prev_step
            prev_step = step
            if abs(p) < abs(0.5 * q * older) and q * (a - x) < p < q * (b - x):
                step = p / q
                u = x + step
                if u - a < tol2 or b - u < tol2:
                    step = tol1 * _sign(mid - x)
                golden = False
        if golden:
            prev_step = (a - x) if x >= mid else (b - x)
            step = _GOLDEN * prev_step
        u = x + _sign(step) * max(abs(step), tol1)
        fu = f(u)
        if fu <= fx:
            if u >= x:
                a = x
            else:
                b = x
            x_v, f_v = x_w, f_w
            x_w, f_w = x, fx
            x, fx = u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= f_w or x_w == x:
                x_v, f_v = x_w, f_w
                x_w, f_w = u, fu
            elif fu <= f_v or x_v in (x, x_w):
                x_v, f_v = u, fu
        mid = 0.5 * (a + b)
        tol1 = _SQRT_EPS * abs(x) + xatol / 3.0
        tol2 = 2.0 * tol1
    return x, fx
