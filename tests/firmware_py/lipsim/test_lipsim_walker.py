"""The LIP walking simulation: nominal walk, pushes, seeds, bounds, falls."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_py.errors import ProblemError
from firmware_py.lip.dynamics import LipState, step_lip
from firmware_py.lipsim.config import Push, SolverName, Timing, WalkConfig
from firmware_py.lipsim.walker import _advance, simulate_walk

FIXED = WalkConfig(timing=Timing.FIXED)
OPTIMIZED = WalkConfig(timing=Timing.OPTIMIZED)


@pytest.mark.parametrize("config", [FIXED, OPTIMIZED,
                                    WalkConfig(timing=Timing.OPTIMIZED, solver=SolverName.EXACT)])
def test_unpushed_walk_follows_the_plan_exactly(config: WalkConfig) -> None:
    result = simulate_walk(config)
    assert result.survived and result.steps_taken == 11 and result.fall_time_s is None
    assert result.step_durations_s == pytest.approx([0.6] * 11)
    assert result.rms_cop_error_m < 1e-12
    assert result.dcm_in_world[-1] == pytest.approx(result.plan.rest_point_in_world, abs=1e-6)
    assert ("push-detected", 1) not in result.plan_sources


def test_cop_command_always_stays_in_the_support() -> None:
    result = simulate_walk(OPTIMIZED, [Push(180.0, 0.0, 0.1, step=3, phase=0.5)])
    assert result.survived
    for cop, index in zip(result.cop_in_world, result.phase_index, strict=True):
        assert result.reference.phases[index].cop_region.contains(tuple(cop), 1e-12)


def test_push_onsets_are_resolved() -> None:
    pushes = [Push(30.0, 0.0, start_time_s=1.0), Push(30.0, 0.0, step=3, phase=0.5),
              Push(30.0, 0.0, step=12, phase=0.5)]
    result = simulate_walk(FIXED, pushes)
    starts = [a.start_time_s for a in result.pushes]
    # Step 3's single support starts after the 0.6 s transfer and two 0.75 s steps.
    assert starts[:2] == pytest.approx([1.0, 2.1 + 0.3])
    assert starts[2] is None


def test_a_push_acts_for_exactly_its_duration_inside_a_cycle() -> None:
    omega, mass = WalkConfig().lip.omega, WalkConfig().lip.mass_kg
    state = LipState((0.0, 0.0), (0.01, 0.0))
    push = Push(100.0, math.pi / 2, 0.001, start_time_s=0.0021)
    end = _advance(state, (0.0, 0.0), 0.0, 0.005, [push], [0.0021], omega, mass)
    expect = step_lip(state, (0.0, 0.0), (0.0, 0.0), 0.0021, omega, mass)
    expect = step_lip(expect, (0.0, 0.0), (0.0, 100.0), 0.001, omega, mass)
    expect = step_lip(expect, (0.0, 0.0), (0.0, 0.0), 0.0019, omega, mass)
    assert end.dcm_in_world == pytest.approx(expect.dcm_in_world, abs=1e-15)
    assert end.com_in_world == pytest.approx(expect.com_in_world, abs=1e-15)


def test_deterministic_with_the_seed_and_noise() -> None:
    push = [Push(100.0, 0.0, 0.1, step=3, phase=0.5)]
    noisy = WalkConfig(timing=Timing.OPTIMIZED, dcm_noise_m=0.002, seed=7, gait=FIXED.gait)
    a, b = simulate_walk(noisy, push), simulate_walk(noisy, push)
    c = simulate_walk(WalkConfig(timing=Timing.OPTIMIZED, dcm_noise_m=0.002, seed=8), push)
    assert np.array_equal(a.cop_in_world, b.cop_in_world)
    assert a.step_durations_s == b.step_durations_s
    assert not np.array_equal(a.cop_in_world[: len(c.cop_in_world)],
                              c.cop_in_world[: len(a.cop_in_world)])
    assert a.rms_cop_error_m > 0.0


def test_step_durations_stay_in_the_bounds_under_pushes() -> None:
    for direction in (0.0, math.pi, math.pi / 2, -math.pi / 2):
        result = simulate_walk(OPTIMIZED, [Push(150.0, direction, 0.1, step=3, phase=0.3)])
        assert all(0.35 - 1e-9 <= d <= 1.0 + 1e-9 for d in result.step_durations_s)
    detected = dict(result.plan_sources)
    assert detected["push-detected"] == 20  # every cycle of the 0.1 s push


def test_push_detection_can_be_switched_off() -> None:
    config = WalkConfig(timing=Timing.OPTIMIZED, push_detection_m=math.inf)
    result = simulate_walk(config, [Push(150.0, 0.0, 0.1, step=3, phase=0.3)])
    assert "push-detected" not in dict(result.plan_sources)


def test_a_large_push_is_a_fall_and_ends_the_run() -> None:
    result = simulate_walk(FIXED, [Push(400.0, 0.0, 0.1, step=3, phase=0.5)])
    assert result.fell and not result.survived
    assert result.steps_taken == 2  # detected during the pushed step itself
    assert result.time_s[-1] == pytest.approx(result.fall_time_s)
    assert len(result.dcm_in_world) == len(result.time_s)


def test_bad_pushes_are_named() -> None:
    with pytest.raises(ProblemError, match="phase"):
        simulate_walk(FIXED, [Push(10.0, 0.0, step=3, phase=1.5)])
    with pytest.raises(ProblemError, match="onset"):
        simulate_walk(FIXED, [Push(10.0, 0.0)])
    with pytest.raises(ProblemError, match="duration"):
        simulate_walk(FIXED, [Push(10.0, 0.0, 0.0, start_time_s=1.0)])


def test_noise_alone_does_not_trigger_push_detection() -> None:
    noisy = WalkConfig(timing=Timing.OPTIMIZED, dcm_noise_m=0.002, seed=3)
    assert noisy.detection_threshold_m > 0.01
    assert "push-detected" not in dict(simulate_walk(noisy).plan_sources)


def test_default_dcm_tolerance_is_what_the_next_step_can_absorb() -> None:
    config = WalkConfig()
    shrink = 1.0 - math.exp(-config.lip.omega * 0.6)
    assert config.tolerance_m == pytest.approx((0.09 * shrink, 0.045 * shrink))
    assert WalkConfig(dcm_tolerance_m=(0.01, 0.02)).tolerance_m == (0.01, 0.02)
