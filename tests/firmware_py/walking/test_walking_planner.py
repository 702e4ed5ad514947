"""The walking planner: fixed keeps the nominal plan, optimized re-times a disturbed step."""

from __future__ import annotations

import dataclasses
import math

import pytest

from firmware_py.lip import PhaseKind
from firmware_py.lipsim.config import Timing
from firmware_py.lipsim.controller import step_timing_problem
from firmware_py.runtime.state import RobotState
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.planner import (
    WalkingPlanner,
    plan_needs_retiming,
    swing_floored_problem,
)
from protocol.telemetry.codes import SupportPhase


def state_at(time_s: float, dcm: tuple[float, float], loaded: bool = True) -> RobotState:
    state = RobotState.create()
    state.time_ns = round(time_s * 1e9)
    state.estimate.dcm_in_world_m[:] = dcm
    force = 220.0 if loaded else 0.0
    state.sensors.ft_right.force_n[2] = force
    state.sensors.ft_left.force_n[2] = force
    return state


def into_single_support(planner: WalkingPlanner) -> float:
    """Advance the schedule to step 1's single support; returns when it began [s]."""
    t = 0.0
    loaded = (True, True)
    while planner.schedule.phase.kind is not PhaseKind.SINGLE:
        planner.schedule.advance(t, loaded)
        t += 0.005
    return planner.schedule.phase_start_s


def nominal_dcm(planner: WalkingPlanner, elapsed_s: float) -> tuple[float, float]:
    from firmware_py.lip.reference import sample_phase

    dcm, _, _ = sample_phase(planner.schedule.phase, elapsed_s, planner.config.omega)
    return dcm


@pytest.mark.parametrize(("offset_m", "shorter"), [(0.04, True), (-0.04, False)])
def test_optimized_planner_re_times_a_disturbed_step(offset_m: float, shorter: bool) -> None:
    planner = WalkingPlanner(WalkingConfig(timing=Timing.OPTIMIZED))
    start = into_single_support(planner)
    nominal_touchdown = planner.schedule.step_plan.touchdown_time_s
    now = start + 0.3
    dcm = nominal_dcm(planner, 0.3)
    state = state_at(now, (dcm[0] + offset_m, dcm[1]), loaded=False)
    out = state.plan
    planner.plan(state, out)
    touchdown = planner.schedule.step_plan.touchdown_time_s
    assert (touchdown < nominal_touchdown - 0.02) if shorter else (touchdown > nominal_touchdown
                                                                   + 0.02)
    assert planner.solves == 1
    assert out.remaining_step_time_s == pytest.approx(touchdown - now)
    assert out.support_phase is SupportPhase.LEFT and out.step_index == 1
    assert tuple(out.next_foothold_in_world_m) == (0.15, -0.08)
    assert out.step_timing_optimised
    # The DCM desired now: the one the stance centre carries to the end-of-step DCM in time.
    end = planner.schedule.step_plan.dcm_target_in_world
    u = planner.schedule.phase.cop_nominal
    decay = math.exp(-planner.config.omega * (touchdown - now))
    assert tuple(out.dcm_desired_in_world_m) == pytest.approx(
        (u[0] + (end[0] - u[0]) * decay, u[1] + (end[1] - u[1]) * decay), abs=1e-12)


def test_on_plan_the_optimized_planner_keeps_the_nominal_timing() -> None:
    planner = WalkingPlanner(WalkingConfig(timing=Timing.OPTIMIZED))
    start = into_single_support(planner)
    planner.plan(state_at(start + 0.2, nominal_dcm(planner, 0.2), loaded=False),
                 RobotState.create().plan)
    assert planner.solves == 0
    assert planner.schedule.step_plan.source == "nominal"


def test_a_detected_push_re_times_even_a_small_error() -> None:
    planner = WalkingPlanner(WalkingConfig(timing=Timing.OPTIMIZED))
    start = into_single_support(planner)
    state = state_at(start + 0.2, nominal_dcm(planner, 0.2), loaded=False)
    state.estimate.push_count = 1
    state.estimate.push_last_time_ns = state.time_ns - 50_000_000
    planner.plan(state, state.plan)
    assert planner.solves == 1


def test_fixed_planner_never_re_times() -> None:
    planner = WalkingPlanner(WalkingConfig(timing=Timing.FIXED))
    start = into_single_support(planner)
    nominal = planner.schedule.step_plan
    dcm = nominal_dcm(planner, 0.3)
    state = state_at(start + 0.3, (dcm[0] + 0.05, dcm[1]), loaded=False)
    planner.plan(state, state.plan)
    assert planner.schedule.step_plan is nominal and planner.solves == 0
    assert not state.plan.step_timing_optimised
    # Its CoP target is eq. 5 for the nominal plan: towards the toe for a DCM ahead.
    assert state.plan.cop_desired_in_world_m[0] > 0.05


def test_plan_needs_retiming_only_beyond_the_fraction_of_the_box() -> None:
    planner = WalkingPlanner()
    start = into_single_support(planner)
    phase, plan = planner.schedule.phase, planner.schedule.step_plan
    now = start + 0.3
    on_plan = nominal_dcm(planner, 0.3)
    assert not plan_needs_retiming(phase, plan, now, on_plan, planner.config.omega, 0.5)
    assert plan_needs_retiming(phase, plan, now, on_plan, planner.config.omega, 0.0)
    off = (on_plan[0] + 0.04, on_plan[1])  # eq. 5 then needs ~5.8 cm of the 9 cm
    assert plan_needs_retiming(phase, plan, now, off, planner.config.omega, 0.5)


def test_swing_floor_raises_the_lower_bound_but_never_past_the_upper() -> None:
    planner = WalkingPlanner()
    into_single_support(planner)
    phase = planner.schedule.phase
    problem = step_timing_problem(phase, 0.1, (0.05, 0.07), planner.walk_config)
    assert problem.remaining_time_bounds == pytest.approx((0.25, 0.9))
    floored = swing_floored_problem(problem, 0.1, 0.6, 0.55)
    assert floored.remaining_time_bounds == pytest.approx((0.55 * (1 - 0.1 / 0.6), 0.9))
    late = step_timing_problem(phase, 0.95, (0.05, 0.07), planner.walk_config)
    capped = swing_floored_problem(late, 0.95, 1.0, 0.55)
    assert capped.remaining_time_bounds[0] <= capped.remaining_time_bounds[1]
    assert capped.remaining_time_bounds[1] == pytest.approx(late.remaining_time_bounds[1])


def end_of_step_error_at_the_swing_floor(weights: tuple[float, float] | None) -> float:
    """The planned end-of-step DCM's distance from the nominal one [m], when the DCM is 4 cm
    ahead half-way through step 1 (the swing floor then keeps the step within 25 ms of its
    nominal end)."""
    config = WalkingConfig(timing=Timing.OPTIMIZED)
    if weights is not None:
        config = dataclasses.replace(config, weights=weights)
    planner = WalkingPlanner(config)
    start = into_single_support(planner)
    nominal = planner.schedule.step_plan.dcm_target_in_world
    dcm = nominal_dcm(planner, 0.3)
    state = state_at(start + 0.3, (dcm[0] + 0.04, dcm[1]), loaded=False)
    planner.plan(state, state.plan)
    assert planner.solves == 1
    assert planner.last_problem.remaining_time_bounds[0] == pytest.approx(0.275)
    end = planner.schedule.step_plan.dcm_target_in_world
    return math.hypot(end[0] - nominal[0], end[1] - nominal[1])


def test_at_the_swing_floor_the_cop_takes_the_error_the_timing_cannot() -> None:
    # Equal weights would leave the next step more than half of it (and it would be
    # shortened again); the default weights leave it under half a millimetre.
    assert end_of_step_error_at_the_swing_floor((1.0, 1.0)) > 0.02
    assert end_of_step_error_at_the_swing_floor(None) < 5e-4
