"""The closed forms behind the solvers: inner CoP, slope, feasible interval, minimum violation,
Brent and the slope-root search."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from firmware_py.step_timing.brent import minimize_bounded
from firmware_py.step_timing.cases import random_push_problems
from firmware_py.step_timing.exact import grid_costs, kinks
from firmware_py.step_timing.inner import (
    AxisData,
    axes_of,
    axis_cop,
    axis_cost,
    axis_cost_slope,
    cost_and_slope,
    cost_at,
    feasible_interval,
    violation_at,
)
from firmware_py.step_timing.search import slope_root
from firmware_py.step_timing.violation import min_violation_c


def random_axis(rng: random.Random) -> AxisData:
    lo = rng.uniform(-0.1, 0.05)
    return (
        rng.uniform(-0.2, 0.2),
        rng.uniform(-0.1, 0.1),
        lo,
        lo + rng.uniform(0.0, 0.2),
        rng.uniform(-0.3, 0.3),
        rng.choice((math.inf, rng.uniform(0.0, 0.1))),
    )


def brute_axis_cop(c: float, axis: AxisData, a1: float, a2: float) -> float:
    """The per-axis optimum by dense sampling of the box (minimum violation first)."""
    xi, u0, lo, hi, target, tol = axis
    u = np.linspace(lo, hi, 200_001)
    e = (xi - target) + c * (xi - u)
    excess = np.maximum(np.abs(e) - tol, 0.0)
    cost = a1 * (u - u0) ** 2 + a2 * e * e
    best = excess.min()
    cost[excess > best + 1e-15] = np.inf
    return float(u[np.argmin(cost)])


def test_axis_cop_is_the_per_axis_optimum() -> None:
    rng = random.Random(3)
    for _ in range(300):
        axis = random_axis(rng)
        a1, a2 = rng.uniform(0.1, 3.0), rng.uniform(0.1, 3.0)
        c = rng.choice((0.0, rng.uniform(0.0, 0.1), rng.uniform(0.0, 40.0)))
        u = axis_cop(c, axis, a1, a2)
        u_brute = brute_axis_cop(c, axis, a1, a2)
        assert axis_cost(c, u, axis, a1, a2) <= axis_cost(c, u_brute, axis, a1, a2) + 1e-12


def test_grid_costs_match_the_scalar_inner_problem() -> None:
    rng = random.Random(4)
    for _ in range(100):
        axis = random_axis(rng)
        c = np.array([0.0, 1e-9, 0.01, 0.5, 3.0, 40.0])
        vector = grid_costs(c, axis, 1.0, 2.0)
        scalar = [axis_cost(x, axis_cop(x, axis, 1.0, 2.0), axis, 1.0, 2.0) for x in c]
        assert vector == pytest.approx(scalar, rel=1e-14, abs=1e-18)


def test_slope_is_the_derivative_of_the_cost() -> None:
    rng = random.Random(5)
    checked = 0
    for _ in range(500):
        axis = random_axis(rng)
        a1, a2 = rng.uniform(0.1, 3.0), rng.uniform(0.1, 3.0)
        c = rng.uniform(0.05, 20.0)
        h = 1e-6 * c
        j, slope = axis_cost_slope(c, axis, a1, a2)
        assert j == axis_cost(c, axis_cop(c, axis, a1, a2), axis, a1, a2)
        lo, hi = axis_cost_slope(c - h, axis, a1, a2)[0], axis_cost_slope(c + h, axis, a1, a2)[0]
        left = (j - lo) / h
        right = (hi - j) / h
        if abs(left - right) > 1e-4 * (abs(left) + abs(right)) + 1e-10:
            continue  # a kink within h: the slope is one-sided there
        assert slope == pytest.approx(0.5 * (left + right), rel=1e-4, abs=1e-9)
        checked += 1
    assert checked > 400


def test_feasible_interval_is_where_the_violation_vanishes() -> None:
    rng = random.Random(6)
    for _ in range(300):
        ax, ay = random_axis(rng), random_axis(rng)
        c_hi = rng.uniform(0.0, 20.0)
        f_lo, f_hi = feasible_interval(0.0, c_hi, ax, ay)
        grid = np.linspace(0.0, c_hi, 401)
        zero = np.array([violation_at(c, ax, ay) <= 1e-24 for c in grid])
        inside = (grid >= f_lo - 1e-12) & (grid <= f_hi + 1e-12)
        assert np.array_equal(zero, inside) or np.all(zero[inside])
        if f_lo <= f_hi:
            for c in (f_lo, 0.5 * (f_lo + f_hi), f_hi):
                assert violation_at(c, ax, ay) <= 1e-20


def grid_violation(c: np.ndarray, ax: AxisData, ay: AxisData) -> np.ndarray:
    """:func:`violation_at` on an array, written from its definition."""
    total = np.zeros_like(c)
    for xi, _u0, lo, hi, target, tol in (ax, ay):
        d = xi - target
        e = np.maximum(0.0, np.maximum(c * (xi - hi) + d - tol, c * (lo - xi) - d - tol))
        total += e * e
    return total


def test_minimum_violation_is_the_global_minimum() -> None:
    rng = random.Random(7)
    checked = 0
    for _ in range(400):
        ax, ay = random_axis(rng), random_axis(rng)
        c_lo, c_hi = 0.3, rng.uniform(0.3, 20.0)
        if feasible_interval(c_lo, c_hi, ax, ay)[0] <= feasible_interval(c_lo, c_hi, ax, ay)[1]:
            continue
        c = min_violation_c(c_lo, c_hi, ax, ay, 1.0, 1.0)
        assert c_lo <= c <= c_hi
        best = grid_violation(np.linspace(c_lo, c_hi, 20_001), ax, ay).min()
        assert violation_at(c, ax, ay) <= best * (1.0 + 1e-12) + 1e-30
        checked += 1
    assert checked > 50


def test_kinks_are_where_a_clip_switches() -> None:
    rng = random.Random(8)
    for _ in range(200):
        axis = random_axis(rng)
        a1, a2 = rng.uniform(0.1, 3.0), rng.uniform(0.1, 3.0)
        found = kinks(axis, a1, a2)
        grid = np.linspace(1e-3, 30.0, 3001)
        u = np.array([axis_cop(c, axis, a1, a2) for c in grid])
        stat = np.array([a1 * axis[1] + a2 * c * ((axis[0] - axis[4]) + c * axis[0])
                         for c in grid]) / (a1 + a2 * grid * grid)
        clipped = u != stat
        for i in np.flatnonzero(clipped[1:] != clipped[:-1]):
            assert any(grid[i] - 1e-9 <= k <= grid[i + 1] + 1e-9 for k in found)


def test_brent_finds_a_smooth_minimum_to_machine_precision() -> None:
    x, fx = minimize_bounded(lambda t: (t - 0.3) ** 2 + 1.0, 0.0, 2.0)
    assert x == pytest.approx(0.3, abs=1e-7)
    assert fx == pytest.approx(1.0, abs=1e-14)
    x, _ = minimize_bounded(lambda t: t, 1.0, 2.0)  # monotone: converges to the left end
    assert x == pytest.approx(1.0, abs=1e-7)


def test_slope_root_reaches_the_minimum_between_a_sign_change() -> None:
    checked = 0
    for p in random_push_problems(200, seed=9):
        ax, ay = axes_of(p)
        c_hi = math.expm1(p.omega * p.remaining_time_bounds[1])
        c_lo = math.expm1(p.omega * p.remaining_time_bounds[0])
        _j, g_lo = cost_and_slope(c_lo, ax, ay, 1.0, 1.0)
        _j, g_hi = cost_and_slope(c_hi, ax, ay, 1.0, 1.0)
        if not g_lo < 0.0 < g_hi:
            continue
        c, j = slope_root(c_lo, g_lo, c_hi, g_hi, ax, ay, 1.0, 1.0, 100, 1e-15)
        assert c_lo < c < c_hi
        assert j == cost_at(c, ax, ay, 1.0, 1.0)
        # A local minimum to a few ulps: no lower cost right next to it.
        for x in (c * (1 - 1e-9), c * (1 + 1e-9)):
            assert j <= cost_at(x, ax, ay, 1.0, 1.0) * (1 + 1e-13) + 1e-20
        checked += 1
    assert checked > 20
