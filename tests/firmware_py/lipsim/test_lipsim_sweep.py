"""The push sweep on a tiny grid, and the Table-I comparison."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_py.lipsim.config import Push, Timing, WalkConfig
from firmware_py.lipsim.sweep import (
    SweepConfig,
    fall_site,
    max_survivable_force,
    ratio_grid,
    run_sweep,
    summarize,
    survival_bracket,
)
from firmware_py.lipsim.table import TableConfig, make_table1
from firmware_py.lipsim.walker import simulate_walk


def test_tiny_sweep_grid_and_its_ratios() -> None:
    config = SweepConfig(directions=2, phases=2, tolerance_n=25.0, oracle_grid=(10, 5))
    result = run_sweep(config)
    assert result.directions_deg == [0.0, 180.0]
    assert result.phases == [0.25, 0.75]
    assert result.sagittal_rows() == [0, 1]
    fixed, opt, oracle = (result.impulse_grid_ns(m) for m in ("fixed", "optimized", "oracle"))
    assert fixed.shape == opt.shape == oracle.shape == (2, 2)
    tol_ns = config.tolerance_n * config.duration_s
    assert np.all(fixed > 10.0) and np.all(opt >= fixed - tol_ns)
    assert np.all(opt <= oracle + tol_ns)
    summary = summarize(result)
    assert summary.optimized_over_fixed_sagittal_mean == pytest.approx(
        float(np.mean(opt / fixed)))
    assert summary.optimized_over_oracle_mean == pytest.approx(float(np.mean(opt / oracle)))
    assert summary.optimized_over_fixed_sagittal_min <= summary.optimized_over_fixed_sagittal_mean
    for method in ("fixed", "optimized"):
        sites = result.fall_site_grid(method)
        assert len(sites) == 2 and all(len(row) == 2 for row in sites)
        # Every cell was bracketed below its fall force, so each records where it fell.
        assert all(site[0] in "SD" and site[1:].isdigit() for row in sites for site in row)


def test_fall_site_names_the_phase_relative_to_the_pushed_step() -> None:
    fixed = WalkConfig(timing=Timing.FIXED)
    assert fall_site(simulate_walk(fixed, [Push(400.0, 0.0, 0.1, step=3, phase=0.5)]), 3) == "S0"
    assert fall_site(simulate_walk(fixed, [Push(50.0, 0.0, 0.1, step=3, phase=0.5)]), 3) == ""
    # A late forward push just above the optimized walker's limit: it steps at once and gets
    # through the pushed step, and the fall is detected in the next step's double support.
    optimized = WalkConfig(timing=Timing.OPTIMIZED)
    late = simulate_walk(optimized, [Push(216.0, 0.0, 0.1, step=3, phase=0.95)])
    assert late.step_durations_s[2] < 0.6 and fall_site(late, 3) == "D1"


def test_bisection_brackets_the_fall_within_the_tolerance() -> None:
    walk = WalkConfig(timing=Timing.FIXED)
    survived, fell = survival_bracket(walk, 0.0, 3, 0.5, 0.1, 400.0, 10.0)
    assert 0.0 < fell - survived <= 10.0
    assert max_survivable_force(walk, 0.0, 3, 0.5, 0.1, 400.0, 10.0) == survived
    assert survival_bracket(walk, 0.0, 3, 0.5, 0.1, 50.0, 10.0) == (50.0, math.inf)


def test_ratio_grid_leaves_out_zero_denominators() -> None:
    ratios = ratio_grid(np.array([2.0, 1.0]), np.array([1.0, 0.0]))
    assert ratios[0] == 2.0 and math.isnan(ratios[1])


def test_table1_fixed_falls_where_optimized_survives_with_less_cop_error() -> None:
    table = make_table1(TableConfig(tolerance_n=10.0))
    assert table.forces_n[:3] == (0.0, 50.0, 100.0)
    assert table.forces_n[3] == table.fixed_fall_force_n
    rows = dict(table.rows)
    fixed, optimized = rows["fixed"], rows["optimized (analytic)"]
    assert [c.fell for c in fixed] == [False, False, False, True]
    assert not any(c.fell for c in optimized)
    assert fixed[3].rms_cop_error_m is None
    for f, o in zip(fixed[1:3], optimized[1:3], strict=True):
        assert o.rms_cop_error_m < f.rms_cop_error_m
        assert o.step_duration_s < f.step_duration_s == pytest.approx(0.6)
    assert table.optimized_max_survived_n["optimized (analytic)"] > table.fixed_fall_force_n
