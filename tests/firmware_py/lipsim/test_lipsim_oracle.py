"""The oracle: the closed form equals the linear program, and it bounds the walkers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_py.lip.footsteps import make_footstep_plan
from firmware_py.lip.params import GaitParams, LipParams
from firmware_py.lip.reference import make_dcm_reference
from firmware_py.lipsim.config import Push, Timing, WalkConfig
from firmware_py.lipsim.oracle import (
    max_force,
    max_force_lp,
    oracle_max_force,
    oracle_model,
    push_gain,
)
from firmware_py.lipsim.walker import simulate_walk

GAIT, LIP = GaitParams(), LipParams()
REF = make_dcm_reference(make_footstep_plan(GAIT), GAIT, LIP.omega)


@pytest.mark.parametrize("double_support_s", [0.15, 0.0])
def test_closed_form_equals_the_linear_program(double_support_s: float) -> None:
    gait = GaitParams(double_support_s=double_support_s)
    reference = make_dcm_reference(make_footstep_plan(gait), gait, LIP.omega)
    rng = np.random.default_rng(0)
    outcomes = set()
    for onset in (0.03, 0.3, 0.57):
        model = oracle_model(reference, LIP, 3, onset)
        gain = push_gain(model, 0.1)
        for _ in range(12):
            durations = rng.uniform(0.0, 1.0, model.nominal_single_s)
            angle = rng.uniform(0.0, 2.0 * math.pi)
            direction = (math.cos(angle), math.sin(angle))
            closed = float(max_force(model, durations[None, :], direction, gain)[0])
            assert closed == pytest.approx(max_force_lp(model, durations, direction, gain),
                                           rel=1e-6, abs=1e-6)
            outcomes.add(math.isfinite(closed))
    assert outcomes == {True, False}  # both recoverable and unrecoverable timings were tried


def test_push_gain_is_the_impulse_shift_for_a_short_push() -> None:
    model = oracle_model(REF, LIP, 3, 0.3)
    assert push_gain(model, 1e-4) * 1e4 == pytest.approx(1.0 / (LIP.mass_kg * LIP.omega),
                                                         rel=1e-3)


def test_oracle_timing_is_within_bounds_and_goes_the_right_way() -> None:
    model = oracle_model(REF, LIP, 3, 0.3)
    forward = oracle_max_force(model, GAIT, 0.1, 0.0, grid=(8, 4))
    backward = oracle_max_force(model, GAIT, 0.1, math.pi, grid=(8, 4))
    for result in (forward, backward):
        assert all(0.35 - 1e-9 <= t <= 1.0 + 1e-9 for t in result.single_support_durations_s)
        assert result.single_support_durations_s[0] >= 0.3
    assert forward.single_support_durations_s[0] < 0.6 < backward.single_support_durations_s[0]
    assert forward.max_force_n > 200.0 and backward.max_force_n > 200.0


def test_walkers_do_not_beat_the_oracle() -> None:
    model = oracle_model(REF, LIP, 3, 0.5 * GAIT.single_support_s)
    limit = oracle_max_force(model, GAIT, 0.1, 0.0).max_force_n
    for timing in (Timing.FIXED, Timing.OPTIMIZED):
        result = simulate_walk(WalkConfig(timing=timing),
                               [Push(limit + 5.0, 0.0, 0.1, step=3, phase=0.5)])
        assert result.fell
