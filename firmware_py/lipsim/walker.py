"""The LIP walking simulation: 200 Hz CoP control, 10 Hz timing updates, pushes, falls.

One control cycle at ``t_n = n dt``:

1. phase bookkeeping: single support ends (touchdown, the support switches) when ``t_n``
   reaches the planned touchdown; blends end after their fixed duration;
2. measure the DCM (true DCM plus optional seeded white noise);
3. every ``update_period_s`` on the global clock, in single support, the optimized walker
   re-solves eq. 7 (:mod:`~firmware_py.lipsim.controller`); also at once when a push is
   detected (the measured DCM leaves its one-cycle prediction by ``push_detection_m``), and
   so on every cycle while the push lasts;
4. the CoP command (eq. 5 tracking of the plan, clamped to the support);
5. fall check on the true DCM (:mod:`~firmware_py.lipsim.fall`): the hull of the remaining
   regions every cycle, the timing-aware capture test at every update instant and phase
   change; a fall ends the run;
6. the pendulum is advanced exactly to ``t_{n+1}`` with the CoP held, split at push on/off
   instants so a push acts for exactly its duration.

The RMS CoP error is the paper's ``delta_u_RMS = sqrt(mean(du_x^2 + du_y^2))`` with
``du = u_command - u_nominal``, ``u_nominal`` the plan's nominal CoP (the stance centre in
single support, the blended reference CoP in double support), over every cycle from the start
to the beginning of rest (or to the fall).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from firmware_py.lip.dynamics import LipState, propagate_dcm, step_lip
from firmware_py.lip.footsteps import FootstepPlan, make_footstep_plan
from firmware_py.lip.reference import DcmReference, PhaseKind, make_dcm_reference
from firmware_py.lipsim.config import Push, Timing, WalkConfig
from firmware_py.lipsim.controller import (
    StepPlan,
    cop_command,
    nominal_step_plan,
    optimized_step_plan,
    solver_for,
    step_timing_problem,
)
from firmware_py.lipsim.fall import capture_margin_m, has_left_hull, make_fall_model

Vec2 = tuple[float, float]


@dataclass(frozen=True, slots=True)
class AppliedPush:
    """A push with its onset resolved [s from the start]; ``start_time_s`` None if never reached."""

    push: Push
    start_time_s: float | None


@dataclass(frozen=True)
class WalkResult:
    """The record of one walk (arrays have one row per control cycle simulated)."""

    config: WalkConfig
    plan: FootstepPlan
    reference: DcmReference
    time_s: np.ndarray
    com_in_world: np.ndarray
    dcm_in_world: np.ndarray
    cop_in_world: np.ndarray
    cop_nominal_in_world: np.ndarray
    phase_index: np.ndarray
    step_durations_s: tuple[float, ...]
    touchdown_times_s: tuple[float, ...]
    fell: bool
    fall_time_s: float | None
    pushes: tuple[AppliedPush, ...]
    rms_cop_error_m: float
    plan_sources: tuple[tuple[str, int], ...]

    @property
    def steps_taken(self) -> int:
        """Touchdowns completed."""
        return len(self.step_durations_s)

    @property
    def survived(self) -> bool:
        """All steps taken and no fall."""
        return not self.fell and self.steps_taken == self.plan.step_count


def simulate_walk(config: WalkConfig, pushes: Sequence[Push] = ()) -> WalkResult:
    """Run one walk (see the module docstring); deterministic for a given config and seed."""
    for push in pushes:
        push.validate()
    lip, gait, dt = config.lip, config.gait, config.control_period_s
    omega, mass = lip.omega, lip.mass_kg
    plan = make_footstep_plan(gait)
    reference = make_dcm_reference(plan, gait, omega)
    phases = reference.phases
    fall_model = make_fall_model(reference, gait)
    solve = solver_for(config.solver) if config.timing is Timing.OPTIMIZED else None
    rng = np.random.default_rng(config.seed)
    update_every = max(round(config.update_period_s / dt), 1)
    slack = gait.step_count * (gait.single_support_max_s - gait.single_support_s)
    max_cycles = math.ceil((reference.nominal_duration_s + slack + config.settle_s) / dt) + 2
    rec = {k: np.empty((max_cycles, 2)) for k in ("com", "dcm", "cop", "nom")}
    rec_phase = np.empty(max_cycles, dtype=np.int64)
    starts: list[float | None] = [p.start_time_s for p in pushes]
    state = LipState(plan.start_point_in_world, plan.start_point_in_world)
    walk = _Progress()
    sources: dict[str, int] = {}
    fell, fall_time, err2, err_cycles, n = False, None, 0.0, 0, 0
    predicted: Vec2 | None = None
    detection = config.detection_threshold_m
    for n in range(max_cycles):
        now = n * dt
        changed = _advance_phases(walk, reference, now, pushes, starts, gait.single_support_s)
        index, phase_start, phase = walk.index, walk.phase_start_s, phases[walk.index]
        if phase.kind is PhaseKind.REST and now >= phase_start + config.settle_s - 1e-9:
            break
        dcm_true = state.dcm_in_world
        dcm_meas = dcm_true
        if config.dcm_noise_m > 0.0:
            noise = rng.normal(0.0, config.dcm_noise_m, 2)
            dcm_meas = (dcm_true[0] + float(noise[0]), dcm_true[1] + float(noise[1]))
        jump = predicted is not None and max(
            abs(dcm_meas[0] - predicted[0]), abs(dcm_meas[1] - predicted[1])
        ) > detection
        if solve is not None and phase.kind is PhaseKind.SINGLE and (
            n % update_every == 0 or jump
        ):
            problem = step_timing_problem(phase, now - phase_start, dcm_meas, config)
            new_plan = optimized_step_plan(problem, solve(problem), now, dt)
            walk.step_plan = new_plan if new_plan is not None else walk.step_plan
            key = new_plan.source if new_plan is not None else "fallback"
            sources[key] = sources.get(key, 0) + 1
            if jump:
                sources["push-detected"] = sources.get("push-detected", 0) + 1
        cop, nominal = cop_command(phase, now - phase_start, now, dcm_meas, walk.step_plan,
                                   config)
        predicted = propagate_dcm(dcm_meas, cop, dt, omega)
        rec["com"][n], rec["dcm"][n], rec["cop"][n], rec["nom"][n] = (
            state.com_in_world, dcm_true, cop, nominal)
        rec_phase[n] = index
        if phase.kind is not PhaseKind.REST:
            err2 += (cop[0] - nominal[0]) ** 2 + (cop[1] - nominal[1]) ** 2
            err_cycles += 1
        if has_left_hull(phase, dcm_true) or (
            (changed or n % update_every == 0)
            and capture_margin_m(fall_model, index, now - phase_start, dcm_true) < -1e-9
        ):
            fell, fall_time = True, now
            n += 1
            break
        state = _advance(state, cop, now, dt, pushes, starts, omega, mass)
    else:
        n = max_cycles
    return WalkResult(
        config=config, plan=plan, reference=reference, time_s=np.arange(n) * dt,
        com_in_world=rec["com"][:n].copy(), dcm_in_world=rec["dcm"][:n].copy(),
        cop_in_world=rec["cop"][:n].copy(), cop_nominal_in_world=rec["nom"][:n].copy(),
        phase_index=rec_phase[:n].copy(), step_durations_s=tuple(walk.durations),
        touchdown_times_s=tuple(walk.touchdowns), fell=fell, fall_time_s=fall_time,
        pushes=tuple(AppliedPush(p, s) for p, s in zip(pushes, starts, strict=True)),
        rms_cop_error_m=math.sqrt(err2 / err_cycles) if err_cycles else 0.0,
        plan_sources=tuple(sorted(sources.items())),
    )


@dataclass
class _Progress:
    """Where the walk is: phase, its start [s], the step plan, the steps completed."""

    index: int = 0
    phase_start_s: float = 0.0
    step_plan: StepPlan | None = None
    durations: list[float] = field(default_factory=list)
    touchdowns: list[float] = field(default_factory=list)
    last_index: int = -1


def _advance_phases(walk: _Progress, reference: DcmReference, now: float,
                    pushes: Sequence[Push], starts: list[float | None],
                    nominal_single_s: float) -> bool:
    """Move on past every phase that has ended at ``now`` [s]; True if the phase changed.

    Single support ends at the planned touchdown (the support switches), the others after
    their duration; entering single support starts a nominal plan and resolves the onsets of
    the pushes given by step and phase.
    """
    while True:
        phase = reference.phases[walk.index]
        if phase.kind is PhaseKind.REST:
            break
        single = phase.kind is PhaseKind.SINGLE and walk.step_plan is not None
        end = walk.step_plan.touchdown_time_s if single else walk.phase_start_s + phase.duration_s
        if now < end - 1e-9:
            break
        if phase.kind is PhaseKind.SINGLE:
            walk.durations.append(round(now - walk.phase_start_s, 9))
            walk.touchdowns.append(now)
        walk.index, walk.phase_start_s, walk.step_plan = walk.index + 1, now, None
        nxt = reference.phases[walk.index]
        if nxt.kind is PhaseKind.SINGLE:
            walk.step_plan = nominal_step_plan(nxt, now)
            for i, push in enumerate(pushes):
                if push.step == nxt.step and starts[i] is None:
                    starts[i] = now + float(push.phase) * nominal_single_s
    changed, walk.last_index = walk.last_index != walk.index, walk.index
    return changed


def _advance(state: LipState, cop: Vec2, now: float, dt: float, pushes: Sequence[Push],
             starts: Sequence[float | None], omega: float, mass: float) -> LipState:
    """Integrate over ``[now, now + dt]``, split where a push switches on or off."""
    end = now + dt
    cuts = {now, end}
    for push, start in zip(pushes, starts, strict=True):
        if start is not None:
            cuts.update(c for c in (start, start + push.duration_s) if now < c < end)
    points = sorted(cuts)
    for a, b in itertools.pairwise(points):
        mid = 0.5 * (a + b)
        fx = fy = 0.0
        for push, start in zip(pushes, starts, strict=True):
            if start is not None and start <= mid < start + push.duration_s:
                f = push.force_in_world_n
                fx, fy = fx + f[0], fy + f[1]
        state = step_lip(state, cop, (fx, fy), b - a, omega, mass)
    return state
