"""The gait schedule: settle, phases on the clock, touchdown by time and F/T contact."""

from __future__ import annotations

import numpy as np
import pytest

from firmware_py.lip import GaitParams, PhaseKind, make_dcm_reference, make_footstep_plan
from firmware_py.lip.params import LipParams
from firmware_py.lipsim.controller import StepPlan
from firmware_py.walking.config import TouchdownConfig
from firmware_py.walking.schedule import LEFT, RIGHT, GaitSchedule
from protocol.telemetry.codes import SupportPhase

NONE = np.array([False, False])
BOTH = np.array([True, True])


def make(settle_s: float = 0.5, **touchdown: float) -> GaitSchedule:
    gait = GaitParams(step_count=4)
    plan = make_footstep_plan(gait)
    reference = make_dcm_reference(plan, gait, LipParams().omega)
    return GaitSchedule(plan, reference, TouchdownConfig(**touchdown), settle_s)


def run_until(schedule: GaitSchedule, kind: PhaseKind, start: float, loaded=NONE) -> float:
    t = start
    while schedule.phase.kind is not kind:
        t += 0.005
        schedule.advance(t, loaded)
    return t


def test_settles_then_transfers_then_single_support_with_a_nominal_plan() -> None:
    schedule = make()
    schedule.advance(1.0, BOTH)  # the first call starts it
    assert schedule.walk_start_s == 1.5 and schedule.phase.kind is PhaseKind.TRANSFER
    assert schedule.time_in_phase(1.2) == 0.0  # settling: the reference holds its start
    t = run_until(schedule, PhaseKind.SINGLE, 1.0, BOTH)
    assert t == pytest.approx(1.5 + 0.6)
    assert schedule.step == 1 and schedule.single_support_starts_s == [pytest.approx(t)]
    assert schedule.step_plan is not None
    assert schedule.step_plan.touchdown_time_s == pytest.approx(t + 0.6)
    # Step 1 swings the right foot (GaitParams.first_swing_left False) from x = 0 to 0.15.
    assert schedule.stance_side == LEFT and schedule.swing_side == RIGHT
    assert schedule.support_phase is SupportPhase.LEFT
    lift, land = schedule.swing_footholds()
    assert lift.center_in_world == (0.0, -0.08) and land.center_in_world == (0.15, -0.08)


def test_touchdown_waits_for_contact_then_times_out() -> None:
    schedule = make(confirm_timeout_s=0.06)
    schedule.advance(0.0, BOTH)
    t = run_until(schedule, PhaseKind.SINGLE, 0.0, BOTH)
    planned = schedule.step_plan.touchdown_time_s
    assert not schedule.advance(planned + 0.03, NONE)  # no contact yet: still swinging
    assert schedule.phase.kind is PhaseKind.SINGLE
    assert schedule.advance(planned + 0.06, NONE)  # confirmation timeout
    assert schedule.phase.kind is PhaseKind.DOUBLE and schedule.late_touchdowns == 1
    assert schedule.step_durations_s == [pytest.approx(planned + 0.06 - t)]


def test_contact_confirms_the_planned_touchdown_and_an_early_one_in_its_window() -> None:
    schedule = make(early_window_s=0.03)
    schedule.advance(0.0, BOTH)
    run_until(schedule, PhaseKind.SINGLE, 0.0, BOTH)
    planned = schedule.step_plan.touchdown_time_s
    swing_loaded = np.array([True, False])  # the right foot swings in step 1
    assert not schedule.advance(planned - 0.1, swing_loaded)  # too early: a scuff
    assert schedule.advance(planned - 0.02, swing_loaded)
    assert schedule.early_touchdowns == 1
    assert schedule.touchdown_times_s == [pytest.approx(planned - 0.02)]


def test_a_completed_swing_ends_on_contact_whatever_the_plan() -> None:
    schedule = make()
    schedule.advance(0.0, BOTH)
    t = run_until(schedule, PhaseKind.SINGLE, 0.0, BOTH)
    schedule.set_step_plan(StepPlan(t + 0.9, (0.1, 0.0), "test"))
    schedule.swing_complete = True
    assert schedule.advance(t + 0.5, np.array([True, False]))
    assert schedule.phase.kind is PhaseKind.DOUBLE and not schedule.swing_complete


def test_re_timed_plans_bump_the_version_and_only_in_single_support() -> None:
    schedule = make()
    schedule.advance(0.0, BOTH)
    version = schedule.plan_version
    schedule.set_step_plan(StepPlan(1.0, (0.0, 0.0), "x"))  # in the transfer: ignored
    assert schedule.plan_version == version and schedule.step_plan is None
    t = run_until(schedule, PhaseKind.SINGLE, 0.0, BOTH)
    version = schedule.plan_version
    schedule.set_step_plan(StepPlan(t + 0.4, (0.1, 0.0), "optimal"))
    assert schedule.plan_version == version + 1


def test_feet_positions_follow_the_steps_to_rest() -> None:
    schedule = make(settle_s=0.0)
    out = np.zeros((2, 2))
    schedule.advance(0.0, BOTH)
    assert schedule.foot_positions_xy(out).tolist() == [[0.0, -0.08], [0.0, 0.08]]
    t = 0.0
    while schedule.phase.kind is not PhaseKind.REST and t < 20.0:
        t += 0.005
        schedule.advance(t, BOTH)
    assert len(schedule.touchdown_times_s) == 4
    assert np.allclose(schedule.foot_positions_xy(out), [[0.45, -0.08], [0.6, 0.08]])
    assert schedule.support_phase is SupportPhase.DOUBLE
