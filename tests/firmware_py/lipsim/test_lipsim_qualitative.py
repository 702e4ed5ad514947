"""The paper's qualitative results, reproduced in the LIP walk.

- a forward push in single support shortens the current step, a backward pull lengthens it;
- timing removes the part of a push along the DCM's path in the step (the line from the CoP to
  the end-of-step DCM, Fig. 3) and nothing of the part across it, so a lateral push (which has
  both parts in this gait) is only partly removed;
- optimized timing survives the push level at which fixed timing falls.
"""

from __future__ import annotations

import math

import pytest

from firmware_py.lipsim.config import Push, Timing, WalkConfig
from firmware_py.lipsim.sweep import survival_bracket
from firmware_py.lipsim.walker import WalkResult, simulate_walk

FIXED = WalkConfig(timing=Timing.FIXED)
OPTIMIZED = WalkConfig(timing=Timing.OPTIMIZED)
NOMINAL_S = 0.6


def walk(config: WalkConfig, force: float, degrees: float, phase: float = 0.5) -> WalkResult:
    return simulate_walk(config, [Push(force, math.radians(degrees), 0.1, step=3, phase=phase)])


@pytest.mark.parametrize("phase", [0.2, 0.5])
def test_forward_push_shortens_and_backward_pull_lengthens_the_step(phase: float) -> None:
    assert simulate_walk(OPTIMIZED).step_durations_s[2] == pytest.approx(NOMINAL_S)
    forward, backward = walk(OPTIMIZED, 100.0, 0.0, phase), walk(OPTIMIZED, 100.0, 180.0, phase)
    assert forward.survived and backward.survived
    assert forward.step_durations_s[2] < NOMINAL_S - 0.05
    assert backward.step_durations_s[2] > NOMINAL_S + 0.05
    assert walk(FIXED, 100.0, 0.0, phase).step_durations_s[2] == pytest.approx(NOMINAL_S)


def _path_direction_deg() -> float:
    reference = simulate_walk(FIXED, []).reference
    ss3 = reference.phases[reference.single_support_index(3)]
    return math.degrees(math.atan2(ss3.dcm_end[1] - ss3.cop_nominal[1],
                                   ss3.dcm_end[0] - ss3.cop_nominal[0]))


def test_timing_removes_a_push_along_the_dcm_path_and_not_one_across_it() -> None:
    along = _path_direction_deg()
    for degrees in (along, along + 180.0):
        ratio = walk(OPTIMIZED, 60.0, degrees).rms_cop_error_m / walk(
            FIXED, 60.0, degrees).rms_cop_error_m
        assert ratio < 0.1  # removed by timing alone
    across = walk(OPTIMIZED, 60.0, along + 90.0)
    assert across.step_durations_s[2] == pytest.approx(NOMINAL_S, abs=0.02)  # timing unused
    assert across.rms_cop_error_m > 0.8 * walk(FIXED, 60.0, along + 90.0).rms_cop_error_m


@pytest.mark.parametrize(("degrees", "shorter"), [(90.0, False), (-90.0, True)])
def test_lateral_push_is_only_partly_removed_by_timing(degrees: float, shorter: bool) -> None:
    optimized, fixed = walk(OPTIMIZED, 60.0, degrees), walk(FIXED, 60.0, degrees)
    assert optimized.survived and fixed.survived
    # Stance is the left foot: an outward (+y) push is met by a later step, inward earlier.
    assert (optimized.step_durations_s[2] < NOMINAL_S - 0.05) is shorter
    assert (optimized.step_durations_s[2] > NOMINAL_S + 0.05) is not shorter
    ratio = optimized.rms_cop_error_m / fixed.rms_cop_error_m
    assert 0.5 < ratio < 0.95  # partly: some CoP deviation is saved, much of it is not


def test_optimized_timing_survives_the_level_that_makes_fixed_timing_fall() -> None:
    survived, fall = survival_bracket(FIXED, 0.0, 3, 0.7, 0.1, 600.0, 5.0)
    assert 100.0 < survived < fall <= survived + 5.0
    at_fall = walk(OPTIMIZED, fall, 0.0, 0.7)
    assert at_fall.survived
    assert walk(FIXED, fall, 0.0, 0.7).fell
    assert at_fall.rms_cop_error_m < walk(FIXED, survived, 0.0, 0.7).rms_cop_error_m
