"""The summary of one whole-stack walk: what happened, and the runtime's and bus's figures.

Times are seconds since the walk's start (the first cycle of the walking controller; its
double-support settle comes first). Compute times are this process's wall clock, measured by
the glue around the stages (the firmware never reads it); the lockstep real-time factor is
simulated time over elapsed wall time for the whole run, start-up included.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np

from firmware_py.app import RunSummary
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.referee import REST, RMS_COP_DEFINITION, STOP_AFTER

if TYPE_CHECKING:
    from tools.sim_walk.glue import WalkGlue


@dataclass(frozen=True)
class WalkResult:
    """One walk (module docstring; every key carries its unit)."""

    timing: str
    seed: int
    rotors: str
    steps_planned: int
    steps_taken: int
    fell: bool
    fall_reason: str
    fall_time_s: float | None
    survived: bool
    landing_errors_m: tuple[float, ...]
    max_landing_error_m: float
    unloaded_cycles: int
    unloaded_force_fraction: float
    ik_out_of_reach_cycles: int
    ik_out_of_reach_swing_cycles: int
    joint_speed_peak_rad_s: float
    joint_speed_peak_joint: str
    joint_speed_peak_over_limit: float
    joint_speed_over_limit_cycles: int
    motor_speed_torque_limit: bool
    step_durations_s: tuple[float, ...]
    touchdown_times_s: tuple[float, ...]
    early_touchdowns: int
    late_touchdowns: int
    rms_cop_error_m: float
    rms_cop_error_truth_m: float
    rms_cop_command_error_m: float
    pushes: tuple[str, ...]
    push_onsets_s: tuple[float | None, ...]
    push_detections: int
    push_detection_times_s: tuple[float, ...]
    push_detection_latencies_s: tuple[float | None, ...]
    solves: int
    controller_median_us: float
    controller_p99_us: float
    planner_median_us: float
    planner_p99_us: float
    runtime_cycle_median_us: float
    runtime_cycle_p99_us: float
    simulator_cycle_median_us: float
    realtime_factor: float
    sim_time_s: float
    wall_time_s: float
    cycles: int
    final_state: str
    runtime_fault: str
    cycle_exceptions: int
    bus_errors: int
    bus_timeouts: int
    wire_time_per_cycle_max_us: float
    wire_time_per_cycle_median_us: float
    sensor_problems: str
    rms_cop_error_definition: str = RMS_COP_DEFINITION

    def as_json(self) -> dict[str, object]:
        """One flat JSON object (tuples as lists)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}

    def text(self) -> str:
        """The human summary, one fact per line."""
        pushes = ", ".join(
            f"{p} from t = {o:.3f} s" if o is not None else f"{p} (never reached)"
            for p, o in zip(self.pushes, self.push_onsets_s, strict=True)) or "none"
        fell = f"yes at t = {self.fall_time_s:.2f} s ({self.fall_reason})" if self.fell else "no"
        latencies = ", ".join("-" if x is None else f"{x * 1e3:.0f} ms"
                              for x in self.push_detection_latencies_s) or "-"
        return "\n".join([
            f"strider sim walk: {self.timing} timing, seed {self.seed}, whole stack in lockstep "
            f"(Protocol 2.0 chains, CAN sensors, 200 Hz runtime, estimator)"
            + ("" if self.rotors == "lumped" else f"; {self.rotors} rotors"),
            f"  steps taken: {self.steps_taken}/{self.steps_planned}   fell: {fell}",
            f"  landing error (sole centre to brick centre): max "
            f"{self.max_landing_error_m * 1e3:.1f} mm over {len(self.landing_errors_m)} steps; "
            f"landing bounces: {self.unloaded_cycles} cycles with the feet carrying under "
            f"{self.unloaded_force_fraction:.2f} of the weight",
            f"  leg IK out of reach: {self.ik_out_of_reach_cycles} leg-cycles "
            f"({self.ik_out_of_reach_swing_cycles} on the swing leg; the hip-ankle distance "
            "clamped, the knee at its least bend)",
            f"  joint speed: peak {self.joint_speed_peak_rad_s:.2f} rad/s at "
            f"{self.joint_speed_peak_joint or '-'}, {self.joint_speed_peak_over_limit:.2f} x its "
            f"motor's rated speed; {self.joint_speed_over_limit_cycles} cycles above a rated "
            "speed " + ("(the emulated motors keep to their speed-torque line)"
                        if self.motor_speed_torque_limit else
                        "(the emulated motors do not limit it, the real ones do: "
                        "[sim.device] speed_torque_limit)"),
            "  single-support durations [s]: "
            + " ".join(f"{d:.3f}" for d in self.step_durations_s),
            f"  RMS CoP error: {self.rms_cop_error_m:.4f} m (measured CoP vs the plan's nominal "
            f"CoP; plant contact CoP {self.rms_cop_error_truth_m:.4f} m, CoP command "
            f"{self.rms_cop_command_error_m:.4f} m)",
            f"  pushes: {pushes}",
            f"  push detections: {self.push_detections} (first after each push: {latencies});"
            f" step-timing solves: {self.solves}",
            f"  controller compute: median {self.controller_median_us:.0f} us, p99 "
            f"{self.controller_p99_us:.0f} us; planner median {self.planner_median_us:.0f} us, "
            f"p99 {self.planner_p99_us:.0f} us",
            f"  cycle wall time: runtime median {self.runtime_cycle_median_us:.0f} us, p99 "
            f"{self.runtime_cycle_p99_us:.0f} us; simulator median "
            f"{self.simulator_cycle_median_us:.0f} us; {self.sim_time_s:.2f} s simulated in "
            f"{self.wall_time_s:.2f} s ({self.realtime_factor:.2f}x real time)",
            f"  buses: {self.bus_errors} errors, {self.bus_timeouts} timeouts; wire time per "
            f"cycle (busiest chain) median {self.wire_time_per_cycle_median_us:.0f} us, max "
            f"{self.wire_time_per_cycle_max_us:.0f} us of 5000 us",
            f"  runtime: {self.cycles} cycles, final state {self.final_state}"
            + (f", stopped by {self.runtime_fault}" if self.runtime_fault else "")
            + (f", {self.cycle_exceptions} cycle exceptions" if self.cycle_exceptions else "")
            + (f"; sensors: {self.sensor_problems}" if self.sensor_problems else ""),
        ])


def _percentiles_us(values_ns: np.ndarray) -> tuple[float, float]:
    if values_ns.size == 0:
        return 0.0, 0.0
    p50, p99 = np.percentile(values_ns, (50.0, 99.0))
    return float(p50) / 1e3, float(p99) / 1e3


def _latencies(onsets: tuple[float | None, ...], detections: list[float]
               ) -> tuple[float | None, ...]:
    """Per push, the time from its onset to the first detection within 0.3 s [s]."""
    out: list[float | None] = []
    for onset in onsets:
        found = [t - onset for t in detections if onset is not None and 0.0 <= t - onset <= 0.3]
        out.append(min(found) if found else None)
    return tuple(out)


def make_result(config: SimWalkConfig, glue: WalkGlue, summary: RunSummary,
                wall_s: float) -> WalkResult:
    """The summary of a finished walk from the glue, its stages and the runtime's summary."""
    stages, referee = glue.stages, glue.referee
    schedule = stages.planner.schedule
    t0 = glue.walk_start_s if glue.walk_start_s is not None else 0.0
    since = tuple(round(t - t0, 6) for t in schedule.touchdown_times_s)
    onsets = tuple(None if o is None else round(o - t0, 6) for o in glue.push_onsets_s)
    detections = [t - t0 for t in referee.detections_s] if referee is not None else []
    gated, planner = stages.gated_controller, stages.gated_planner
    control = _percentiles_us(gated.compute_ns[: min(gated.walk_cycles, len(gated.compute_ns))])
    plans = _percentiles_us(planner.plan_ns[: planner.plans])
    n = min(glue.cycles, len(glue.sim_ns)) - 1
    runtime = _percentiles_us(glue.runtime_ns[:n])
    simulator = _percentiles_us(glue.sim_ns[:n])
    wire = glue.wire_s[:n].max(axis=1) if n > 0 else np.zeros(1)
    fell = referee is not None and bool(referee.fall_reason)
    fault = "" if glue.stop_reason else summary.fault
    if not fell and glue.walk_start_s is not None and glue.stop_reason not in (REST, STOP_AFTER):
        fell = True  # the runtime stopped the walk by itself (e.g. its tilt FALL)
    steps = len(schedule.touchdown_times_s)
    sim_time = glue.cycles * 0.005
    return WalkResult(
        timing=str(config.timing), seed=config.seed,
        rotors=config.rotors,
        steps_planned=config.walking.gait.step_count, steps_taken=steps, fell=fell,
        fall_reason=(referee.fall_reason if referee is not None and referee.fall_reason
                     else (summary.fault or "walk never started" if fell else "")),
        fall_time_s=_fall_time(glue, t0) if fell else None,
        survived=not fell and steps == config.walking.gait.step_count,
        landing_errors_m=tuple(referee.landing_errors_m) if referee is not None else (),
        max_landing_error_m=max(referee.landing_errors_m, default=0.0) if referee else 0.0,
        unloaded_cycles=referee.unloaded_cycles if referee is not None else 0,
        unloaded_force_fraction=config.unloaded_force_fraction,
        ik_out_of_reach_cycles=stages.controller.ik_clamped,
        ik_out_of_reach_swing_cycles=stages.controller.ik_clamped_swing,
        **_joint_speed(referee),
        motor_speed_torque_limit=config.sim.device.speed_torque_limit,
        step_durations_s=tuple(schedule.step_durations_s), touchdown_times_s=since,
        early_touchdowns=schedule.early_touchdowns, late_touchdowns=schedule.late_touchdowns,
        rms_cop_error_m=referee.rms_cop_error_m("measured") if referee else math.nan,
        rms_cop_error_truth_m=referee.rms_cop_error_m("truth") if referee else math.nan,
        rms_cop_command_error_m=referee.rms_cop_error_m("command") if referee else math.nan,
        pushes=tuple(push_text(p) for p in config.pushes), push_onsets_s=onsets,
        push_detections=len(detections), push_detection_times_s=tuple(detections),
        push_detection_latencies_s=_latencies(onsets, detections),
        solves=stages.planner.solves,
        controller_median_us=control[0], controller_p99_us=control[1],
        planner_median_us=plans[0], planner_p99_us=plans[1],
        runtime_cycle_median_us=runtime[0], runtime_cycle_p99_us=runtime[1],
        simulator_cycle_median_us=simulator[0],
        realtime_factor=sim_time / wall_s if wall_s > 0 else 0.0,
        sim_time_s=sim_time, wall_time_s=wall_s, cycles=summary.cycles,
        final_state=summary.final_state, runtime_fault=fault or glue.stop_reason,
        cycle_exceptions=summary.exceptions, bus_errors=summary.bus_errors,
        bus_timeouts=summary.bus_timeouts,
        wire_time_per_cycle_max_us=float(wire.max()) * 1e6,
        wire_time_per_cycle_median_us=float(np.median(wire)) * 1e6,
        sensor_problems="; ".join(summary.sensor_problems),
    )


def _joint_speed(referee) -> dict[str, object]:
    """The walk's joint-speed fields (zeros without a referee)."""
    if referee is None:
        return {"joint_speed_peak_rad_s": 0.0, "joint_speed_peak_joint": "",
                "joint_speed_peak_over_limit": 0.0, "joint_speed_over_limit_cycles": 0}
    w = referee.joint_speed
    return {"joint_speed_peak_rad_s": w.peak_speed_rad_s, "joint_speed_peak_joint": w.peak_joint,
            "joint_speed_peak_over_limit": w.peak_ratio,
            "joint_speed_over_limit_cycles": w.over_limit_cycles}


def _fall_time(glue: WalkGlue, t0: float) -> float | None:
    """When the walk ended in a fall [s since the walk's start]: the referee's call, else the
    cycle the runtime left WALK by itself."""
    referee = glue.referee
    when = referee.fall_time_s if referee is not None else None
    when = glue.stop_requested_s if when is None else when
    return None if when is None else round(when - t0, 6)


def push_text(push) -> str:
    """``FORCE@WHEN:DIR/DURATION`` of a simulator push."""
    when = f"s{push.step}:{push.phase:g}" if push.step is not None else f"{push.start_time_s:g}"
    return f"{push.force_n:g}@{when}:{math.degrees(push.direction_rad):g}/{push.duration_s:g}"
