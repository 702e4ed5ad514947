"""Bracketed root search on the slope ``dJ*/dc``, shared by the analytic and exact solvers.

Comparing cost values pins a smooth minimum down only to ``sqrt(eps)`` in ``c``; a sign change
of the analytic slope (:func:`~firmware_py.step_timing.inner.cost_and_slope`) pins it down to a
few ulps. Illinois regula falsi keeps the bracket, so a jump of the slope at a kink ends the
search at the kink, which is then the minimum.
"""

from __future__ import annotations

from firmware_py.step_timing.inner import AxisData, cost_and_slope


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
    or when the bracket is narrower than ``xtol * right``.
    """
    best_c = left
    best_j = float("inf")
    side = 0
    for _ in range(steps):
        x = right - g_right * (right - left) / (g_right - g_left)
        if not left < x < right:
            x = 0.5 * (left + right)
            if not left < x < right:
                break
        jx, gx = cost_and_slope(x, ax, ay, a1, a2)
        if jx < best_j:
            best_c, best_j = x, jx
        if gx > 0.0:
            right, g_right = x, gx
            if side == 1:
                g_left *= 0.5
            side = 1
        elif gx < 0.0:
            left, g_left = x, gx
            if side == -1:
                g_right *= 0.5
            side = -1
        else:
            break
        if right - left <= xtol * right:
            break
    return best_c, best_j
