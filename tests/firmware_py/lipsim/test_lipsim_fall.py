"""The fall criterion: sound (never calls a capturable DCM fallen) and not vacuous."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from firmware_py.lip.footsteps import make_footstep_plan
from firmware_py.lip.params import GaitParams, LipParams
from firmware_py.lip.reference import make_dcm_reference, sample_phase
from firmware_py.lipsim.fall import capture_margin_m, has_fallen, has_left_hull, make_fall_model
from firmware_py.lipsim.oracle import oracle_model, viability_slack

GAIT, LIP = GaitParams(), LipParams()
REF = make_dcm_reference(make_footstep_plan(GAIT), GAIT, LIP.omega)
MODEL = make_fall_model(REF, GAIT)
SS3 = REF.single_support_index(3)


def test_the_nominal_walk_is_never_fallen() -> None:
    for index, phase in enumerate(REF.phases[:-1]):
        for s in np.linspace(0.0, phase.duration_s, 7):
            dcm, _, _ = sample_phase(phase, float(s), LIP.omega)
            assert capture_margin_m(MODEL, index, float(s), dcm) > 0.0
            assert not has_fallen(MODEL, phase, index, float(s), dcm)


def test_sound_against_the_oracle_feasibility() -> None:
    # Any DCM the oracle's exact Minkowski test can capture for some timing is not fallen.
    rng = np.random.default_rng(1)
    onset = 0.3
    base = oracle_model(REF, LIP, 3, onset)
    captured = 0
    for _ in range(300):
        xi = base.dcm_start + rng.normal(0.0, 0.08, 2)
        model = dataclasses.replace(base, dcm_start=xi)
        durations = rng.uniform(0.05, 0.7, (1, model.nominal_single_s))
        durations[0, 1:] = rng.uniform(0.35, 1.0, model.nominal_single_s - 1)
        if viability_slack(model, durations).min() >= 0.0:
            captured += 1
            assert capture_margin_m(MODEL, SS3, onset, tuple(xi)) >= -1e-9
    assert captured > 50


def test_timing_bounds_make_it_stricter_than_the_hull() -> None:
    phase = REF.phases[SS3]
    ahead = (phase.cop_nominal[0] + 0.35, phase.cop_nominal[1])  # far ahead, inside the hull
    assert not has_left_hull(phase, ahead)
    assert capture_margin_m(MODEL, SS3, 0.3, ahead) < 0.0
    behind = (phase.cop_box[0][0] - 0.01, phase.cop_nominal[1])  # behind the stance box
    assert has_left_hull(phase, behind)
    assert has_fallen(MODEL, phase, SS3, 0.3, behind)


def test_margin_of_a_dcm_at_rest_is_its_distance_to_the_final_polygon() -> None:
    rest = len(REF.phases) - 1
    point = REF.phases[rest].dcm_end
    margin = capture_margin_m(MODEL, rest, 0.0, point)
    assert margin == pytest.approx(-REF.phases[rest].cop_region.violation(point))
