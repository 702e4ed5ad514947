"""Property tests over arbitrary valid problems: finite, feasible, consistent solvers."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from firmware_py.errors import ProblemError
from firmware_py.step_timing import (
    SolutionStatus,
    StepTimingProblem,
    solve_analytic,
    solve_exact,
    solve_fixed,
)
from tools.benchmarks.solver import is_feasible

coord = st.floats(-0.3, 0.3, allow_nan=False)
# Exact zeros, equal values and infinities are where the special cases live.
tolerance = st.one_of(st.just(math.inf), st.just(0.0), st.floats(0.0, 0.2))
weight = st.one_of(st.just(0.0), st.just(1.0), st.floats(1e-6, 100.0))


@st.composite
def problems(draw: st.DrawFn) -> StepTimingProblem:
    def interval(width: float) -> tuple[float, float]:
        lo = draw(coord)
        return lo, lo + draw(st.one_of(st.just(0.0), st.floats(0.0, width)))

    t_min = draw(st.one_of(st.just(0.0), st.floats(0.0, 1.0)))
    t_max = t_min + draw(st.one_of(st.just(0.0), st.floats(0.0, 1.5)))
    a1, a2 = draw(weight), draw(weight)
    if a1 + a2 == 0.0:
        a1 = 1.0
    box = (interval(0.3), interval(0.2))
    u0 = draw(st.one_of(st.tuples(coord, coord), st.just((box[0][0], box[1][1]))))
    dcm = draw(st.one_of(st.tuples(coord, coord), st.just(u0)))
    target = draw(st.one_of(st.tuples(coord, coord), st.just(dcm)))
    p = StepTimingProblem(
        dcm=dcm,
        cop_nominal=u0,
        cop_bounds=box,
        dcm_target=target,
        dcm_tolerance=(draw(tolerance), draw(tolerance)),
        omega=draw(st.floats(1.0, 10.0)),
        remaining_time_bounds=(t_min, t_max),
        weights=(a1, a2),
        remaining_time_nominal=draw(st.floats(0.0, 3.0)),
    )
    p.validate()
    return p


@settings(max_examples=400, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(problems())
def test_solvers_are_finite_feasible_and_consistent(p: StepTimingProblem) -> None:
    a, e, f = solve_analytic(p), solve_exact(p), solve_fixed(p)
    for s in (a, e, f):
        values = (*s.cop, *s.dcm_end, s.remaining_time, s.cost)
        assert all(math.isfinite(v) for v in values)
    for s in (a, e):
        assert is_feasible(p, s, 1e-9) or s.status is SolutionStatus.INFEASIBLE
    assert (a.status is SolutionStatus.INFEASIBLE) == (e.status is SolutionStatus.INFEASIBLE)
    scale = max(e.cost, 1e-12)
    if e.status is not SolutionStatus.INFEASIBLE:
        assert a.cost >= e.cost - 1e-9 * scale  # the exact solver is the optimum
    if a.status is SolutionStatus.OPTIMAL:
        assert a.cost <= e.cost + 1e-9 * scale
    assert is_feasible(p, f, 1e-9) or f.status is SolutionStatus.INFEASIBLE


def test_exponent_overflow_is_rejected() -> None:
    with pytest.raises(ProblemError, match="remaining_time_bounds"):
        StepTimingProblem(
            dcm=(0.0, 0.0), cop_nominal=(0.0, 0.0), cop_bounds=((-1.0, 1.0), (-1.0, 1.0)),
            dcm_target=(0.1, 0.0), dcm_tolerance=(math.inf, math.inf), omega=4.0,
            remaining_time_bounds=(0.0, 20.0),
        ).validate()
