"""The direct development harness: the walking controller on the PyBullet plant, no buses.

One 5 ms control cycle, in the runtime's order:

1. the plant's ground truth and F/T readings into a :class:`RobotState`
   (:class:`~tools.harness.estimate.GroundTruthEstimator`, which the real estimator replaces);
2. ``planner.plan`` every 20th cycle and whenever the push detector asks for it;
3. ``controller.compute`` -> goal currents [A];
4. the currents back to joint torques with the same torque constants (what an ideal current
   loop in the motor would produce), held for 5 physics steps of 1 ms;
5. pushes (``Plant.push`` on the pelvis), the fall check, the record.

The robot is spawned by the plant standing on the first two bricks of the paper's layout
(``brick_terrain(paper_footholds(...))``, the same footholds as the footstep plan). A seed
perturbs the standing posture at spawn (``initial_joint_noise_rad``) and, if asked, the CoM
estimate. ``run_standing`` holds the posture with the :class:`StandingController` instead.
"""

from __future__ import annotations

import math
import time

import numpy as np

from firmware_py.lip.reference import PhaseKind
from firmware_py.walking.controller import StandingController, WalkingController
from firmware_py.walking.planner import WalkingPlanner
from sim_bus.plant import Plant
from tools.harness.loop import (
    LANDING_CHECK_DELAY_S,
    PHYSICS_STEPS_PER_CYCLE,
    PLAN_EVERY_CYCLES,
    HarnessConfig,
    Loop,
    collector_paused,
    controller_model,
    make_plant,
    pushes_for,
    schedule_push,
)
from tools.harness.record import Trajectory, WalkSummary

__all__ = ["HarnessConfig", "make_plant", "pushes_for", "run_standing", "run_walk"]


def run_standing(config: HarnessConfig, duration_s: float, plant: Plant | None = None
                 ) -> tuple[Trajectory, Plant]:
    """Hold the standing posture for ``duration_s``; returns the record and the plant."""
    loop = Loop(config, plant)
    controller = StandingController(config.walking, controller_model(config, loop.plant))
    cycles = round(duration_s / loop.dt)
    record = Trajectory(cycles)
    for n in range(cycles):
        loop.read(n)
        controller.compute(loop.state, loop.command, loop.dt)
        loop.actuate(controller.joint_loop)
        record.append(loop.plant, loop.state, loop.sole_frames, n * loop.dt, None)
    return record, loop.plant


def run_walk(config: HarnessConfig, plant: Plant | None = None
             ) -> tuple[WalkSummary, Trajectory]:
    """Walk the footstep plan once (see the module docstring).

    As the runtime's executive does, the cycles run with the garbage collector frozen and off,
    so the compute times measured are the controller's, not the collector's.
    """
    wall_start = time.perf_counter()
    walk = _Walk(config, plant)
    n = 0
    with collector_paused():
        for n in range(walk.cycles):
            if walk.cycle(n):
                n += 1
                break
        else:
            n = walk.cycles
    return walk.summary(n, time.perf_counter() - wall_start), walk.record


class _Walk:
    """One walk's bookkeeping: pushes by step, landing checks, the CoP error, timings."""

    def __init__(self, config: HarnessConfig, plant: Plant | None) -> None:
        self.config = config
        self.loop = Loop(config, plant)
        walking = config.walking
        self.planner = WalkingPlanner(walking)
        self.controller = WalkingController(self.planner, controller_model(config, self.loop.plant))
        self.schedule = self.planner.schedule
        gait = walking.gait
        budget = (walking.settle_s + gait.initial_transfer_s + gait.step_count
                  * (gait.single_support_max_s + gait.double_support_s + 0.1) + config.rest_s)
        self.cycles = math.ceil(budget / self.loop.dt)
        self.record = Trajectory(self.cycles)
        self.control_ns = np.zeros(self.cycles, dtype=np.int64)
        self.plan_ns: list[int] = []
        self.onsets: list[float | None] = [p.start_time_s for p in config.pushes]
        for push in config.pushes:
            if push.start_time_s is not None:
                schedule_push(self.loop.plant, push, push.start_time_s)
        self.landings: list[float] = []
        self.pending: list[tuple[float, str, tuple[float, float]]] = []
        self.seen_single = self.seen_touchdowns = 0
        self.fall_reason, self.fall_time_s = "", None
        self.err2 = self.cmd2 = 0.0
        self.err_cycles = 0

    def cycle(self, n: int) -> bool:
        """One control cycle; True when the walk is over (fall, or rest reached)."""
        loop, planner, controller, schedule = self.loop, self.planner, self.controller, \
            self.schedule
        now = n * loop.dt
        loop.read(n)
        est = loop.state.estimate
        if n % PLAN_EVERY_CYCLES == 0 or est.replan_requested:
            est.replan_requested = False
            start = time.perf_counter_ns()
            planner.plan(loop.state, loop.state.plan)
            self.plan_ns.append(time.perf_counter_ns() - start)
        start = time.perf_counter_ns()
        controller.compute(loop.state, loop.command, loop.dt)
        self.control_ns[n] = time.perf_counter_ns() - start
        self._events(now)
        phase = schedule.phase
        if schedule.started and now >= schedule.walk_start_s and phase.kind is not PhaseKind.REST:
            self._cop_error()
        loop.actuate(controller.joint_loop)
        self.record.append(loop.plant, loop.state, loop.sole_frames, now, controller)
        while self.pending and self.pending[0][0] <= now + 1e-9:
            _, side, target = self.pending.pop(0)
            sole, _ = loop.plant.link_pose_in_world(loop.sole_frames[side])
            self.landings.append(math.hypot(sole[0] - target[0], sole[1] - target[1]))
        self.fall_reason = loop.fall_reason()
        if self.fall_reason:
            self.fall_time_s = now + loop.dt
            return True
        return phase.kind is PhaseKind.REST and now >= schedule.phase_start_s + self.config.rest_s

    def _events(self, now: float) -> None:
        """Pushes given by step and phase start from that step's actual single support; each
        touchdown queues a landing check."""
        schedule, gait = self.schedule, self.config.walking.gait
        while self.seen_single < len(schedule.single_support_starts_s):
            self.seen_single += 1
            ss_start = schedule.single_support_starts_s[self.seen_single - 1]
            for i, push in enumerate(self.config.pushes):
                if push.step == self.seen_single and self.onsets[i] is None:
                    onset = ss_start + float(push.phase) * gait.single_support_s
                    self.onsets[i] = onset
                    schedule_push(self.loop.plant, push, max(onset, now + self.loop.dt))
        while self.seen_touchdowns < len(schedule.touchdown_times_s):
            self.seen_touchdowns += 1
            foot = self.planner.footsteps.landing_foot(self.seen_touchdowns)
            self.pending.append((now + LANDING_CHECK_DELAY_S,
                                 "left" if foot.is_left else "right", foot.center_in_world))

    def _cop_error(self) -> None:
        est, controller = self.loop.state.estimate, self.controller
        nominal = controller.cop_nominal_in_world
        du_x = est.cop_measured_in_world_m[0] - nominal[0]
        du_y = est.cop_measured_in_world_m[1] - nominal[1]
        self.err2 += du_x * du_x + du_y * du_y
        dc_x = controller.cop_command_in_world[0] - nominal[0]
        dc_y = controller.cop_command_in_world[1] - nominal[1]
        self.cmd2 += dc_x * dc_x + dc_y * dc_y
        self.err_cycles += 1

    def summary(self, n: int, wall: float) -> WalkSummary:
        schedule, walking = self.schedule, self.config.walking
        control_us = self.control_ns[:n] / 1e3
        plan_us = np.array(self.plan_ns) / 1e3 if self.plan_ns else np.zeros(1)
        steps = n * PHYSICS_STEPS_PER_CYCLE
        physics_wall = self.loop.plant_wall_s
        return WalkSummary(
            timing=str(walking.timing), seed=self.config.seed,
            steps_planned=walking.gait.step_count,
            steps_taken=len(schedule.touchdown_times_s), fell=bool(self.fall_reason),
            fall_reason=self.fall_reason, fall_time_s=self.fall_time_s,
            landing_errors_m=tuple(self.landings),
            step_durations_s=tuple(schedule.step_durations_s),
            touchdown_times_s=tuple(schedule.touchdown_times_s),
            rms_cop_error_m=math.sqrt(self.err2 / self.err_cycles) if self.err_cycles else 0.0,
            rms_cop_command_error_m=(math.sqrt(self.cmd2 / self.err_cycles)
                                     if self.err_cycles else 0.0),
            early_touchdowns=schedule.early_touchdowns,
            late_touchdowns=schedule.late_touchdowns,
            push_onsets_s=tuple(self.onsets),
            push_detections=self.loop.state.estimate.push_count,
            solves=self.planner.solves,
            controller_median_us=float(np.median(control_us)),
            controller_p99_us=float(np.percentile(control_us, 99)),
            planner_median_us=float(np.median(plan_us)),
            planner_p99_us=float(np.percentile(plan_us, 99)),
            plant_steps_per_s=steps / wall if wall > 0 else 0.0,
            physics_steps_per_s=steps / physics_wall if physics_wall > 0 else 0.0,
            sim_time_s=n * self.loop.dt, wall_time_s=wall,
        )
