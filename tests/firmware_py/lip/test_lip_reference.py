"""The DCM reference: backward recursion from rest, blends, consistency with the LIP."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from firmware_py.lip.dynamics import propagate_dcm
from firmware_py.lip.footsteps import make_footstep_plan
from firmware_py.lip.params import GaitParams, LipParams
from firmware_py.lip.reference import PhaseKind, dcm_reference, make_dcm_reference, sample_phase

GAIT = GaitParams()
OMEGA = LipParams().omega
PLAN = make_footstep_plan(GAIT)
REF = make_dcm_reference(PLAN, GAIT, OMEGA)


def test_phase_sequence_and_nominal_duration() -> None:
    kinds = [p.kind for p in REF.phases]
    assert kinds[0] is PhaseKind.TRANSFER and kinds[-1] is PhaseKind.REST
    assert kinds[1:-1] == [PhaseKind.SINGLE, PhaseKind.DOUBLE] * 11
    assert REF.nominal_duration_s == pytest.approx(0.6 + 11 * 0.75)
    assert REF.phases[REF.single_support_index(3)].step == 3


def test_starts_and_ends_at_rest() -> None:
    start = dcm_reference(REF, 0.0)
    assert start.dcm_in_world == pytest.approx(PLAN.start_point_in_world, abs=1e-12)
    assert start.dcm_velocity_in_world == pytest.approx((0.0, 0.0), abs=1e-12)
    end = dcm_reference(REF, REF.nominal_duration_s + 1.0)
    assert end.dcm_in_world == pytest.approx(PLAN.rest_point_in_world)
    assert end.cop_in_world == pytest.approx(PLAN.rest_point_in_world)


def test_dcm_is_continuous_with_continuous_velocity() -> None:
    for i, (a, b) in enumerate(itertools.pairwise(REF.phases)):
        end, vel, _ = sample_phase(a, a.duration_s, OMEGA)
        start, vel_b, _ = sample_phase(b, 0.0, OMEGA)
        assert end == pytest.approx(start, abs=1e-12), i
        if b.kind is not PhaseKind.REST:
            assert vel == pytest.approx(vel_b, abs=1e-12), i


def test_reference_obeys_the_dcm_dynamics_and_its_cop_stays_in_the_support() -> None:
    for phase in REF.phases[:-1]:
        for s in np.linspace(0.0, phase.duration_s, 31):
            dcm, vel, cop = sample_phase(phase, float(s), OMEGA)
            assert vel == pytest.approx((OMEGA * (dcm[0] - cop[0]), OMEGA * (dcm[1] - cop[1])))
            assert phase.cop_region.contains(cop, 1e-12)


def test_single_support_is_eq4_about_the_stance_centre() -> None:
    for step in (1, 3, 11):
        phase = REF.phases[REF.single_support_index(step)]
        assert phase.cop_nominal == PLAN.stance_foot(step).center_in_world
        assert phase.cop_box == PLAN.stance_foot(step).cop_box_in_world
        end = propagate_dcm(phase.dcm_start, phase.cop_nominal, phase.duration_s, OMEGA)
        assert end == pytest.approx(phase.dcm_end, abs=1e-12)


def test_backward_recursion_lands_the_ideal_dcm_on_rest() -> None:
    # With instantaneous switching (no double support) each end-of-step DCM is the next
    # step's start, and the last one is the rest point.
    gait = GaitParams(double_support_s=0.0)
    ref = make_dcm_reference(make_footstep_plan(gait), gait, OMEGA)
    singles = [p for p in ref.phases if p.kind is PhaseKind.SINGLE]
    assert len(singles) == 11 and len(ref.phases) == 13
    for a, b in itertools.pairwise(singles):
        assert a.dcm_end == pytest.approx(b.dcm_start, abs=1e-12)
    assert singles[-1].dcm_end == pytest.approx(PLAN.rest_point_in_world, abs=1e-12)


def test_end_of_step_target_does_not_depend_on_that_steps_duration() -> None:
    longer = GaitParams(single_support_s=0.8)
    ref = make_dcm_reference(make_footstep_plan(longer), longer, OMEGA)
    # Only the last step's end target is a function of the later phases alone.
    last, last_long = REF.phases[-3], ref.phases[-3]
    assert last.kind is PhaseKind.SINGLE
    assert last.dcm_end == pytest.approx(last_long.dcm_end, abs=1e-12)
    assert not math.isclose(REF.phases[-5].dcm_end[0], ref.phases[-5].dcm_end[0])
