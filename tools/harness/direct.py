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

import contextlib
import math
import os
import sys
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from firmware_py.lip.reference import PhaseKind
from firmware_py.lipsim.config import Push
from firmware_py.model import RobotModel
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.controller import StandingController, WalkingController
from firmware_py.walking.planner import WalkingPlanner
from sim_bus.plant import Plant, PlantConfig, brick_terrain, paper_footholds
from sim_bus.plant.frames import rotation_from_quaternion
from tools.harness.estimate import GroundTruthEstimator
from tools.harness.plant_model import plant_matched_model
from tools.harness.record import Trajectory, WalkSummary

PHYSICS_STEPS_PER_CYCLE = 5
PLAN_EVERY_CYCLES = 20
FALL_TILT_RAD = math.radians(45.0)
LANDING_CHECK_DELAY_S = 0.1


@dataclass(frozen=True)
class HarnessConfig:
    """One harness run.

    Attributes:
        walking: the controller's configuration (timing mode, gait, gains).
        seed: seeds the spawn perturbation and the estimate noise.
        pushes: pushes on the pelvis (onset by time or by step and phase, as the LIP walker's).
        initial_joint_noise_rad: std of the noise on the standing posture at spawn [rad].
        com_noise_m / com_velocity_noise_m_s: std of white noise on the CoM estimate.
        push_force_threshold_n: push detector: estimated external force that asks for a
            re-plan [N].
        rest_s: simulated time at rest after the last step [s].
        brick_height_m: height of the bricks [m].
        plant_matched_model: give the controller the plant's lumped-rotor-inertia model
            (:mod:`tools.harness.plant_model`) instead of the firmware's armature model.
    """

    walking: WalkingConfig = field(default_factory=WalkingConfig)
    seed: int = 0
    pushes: tuple[Push, ...] = ()
    initial_joint_noise_rad: float = 0.003
    com_noise_m: float = 0.0
    com_velocity_noise_m_s: float = 0.0
    push_force_threshold_n: float = 30.0
    rest_s: float = 1.0
    brick_height_m: float = 0.05
    plant_matched_model: bool = True


def make_plant(config: HarnessConfig) -> Plant:
    """The plant on the paper's bricks, the robot standing on the first two."""
    gait = config.walking.gait
    footholds = paper_footholds(gait.step_count, gait.step_length_m, gait.step_width_m,
                                "left" if gait.first_swing_left else "right")
    plant_config = PlantConfig(seed=config.seed,
                               initial_joint_noise_rad=config.initial_joint_noise_rad)
    with _stdout_to_stderr():
        return Plant(config=plant_config, terrain=brick_terrain(footholds, config.brick_height_m))


@contextlib.contextmanager
def _stdout_to_stderr() -> Iterator[None]:
    """PyBullet's C library prints ``argv[0]=`` to file descriptor 1 when it connects, which
    would corrupt a ``--json`` stdout: send fd 1 to fd 2 meanwhile."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


class _Loop:
    """State shared by the harness runs: plant, runtime state, estimator, timing."""

    def __init__(self, config: HarnessConfig, plant: Plant | None) -> None:
        self.config = config
        self.plant = plant if plant is not None else make_plant(config)
        if plant is not None:
            self.plant.reset(config.seed)
        self.dt = config.walking.control_period_s
        self.state = RobotState.create(len(self.plant.joints), 3)
        self.command = JointCommand.create(len(self.plant.joints))
        self.torque = np.zeros(len(self.plant.joints))
        self.estimator = GroundTruthEstimator(
            self.plant, config.walking.omega,
            push_force_threshold_n=config.push_force_threshold_n,
            com_noise_m=config.com_noise_m, com_velocity_noise_m_s=config.com_velocity_noise_m_s,
            rng=np.random.default_rng(config.seed + 1), dt_s=self.dt)
        self.support_height_m = self.plant.terrain.start_support_height_m
        self.foot_links = {foot.side: foot.link for foot in self.plant.description.feet}
        self.sole_frames = {foot.side: foot.sole_frame for foot in self.plant.description.feet}
        self.plant_wall_s = 0.0

    def read(self, cycle: int) -> None:
        self.state.cycle = cycle
        self.state.time_ns = cycle * round(self.dt * 1e9)
        self.estimator.update(self.state)

    def actuate(self, joint_loop) -> None:
        joint_loop.currents_to_torques(self.command.goal_current_a, self.torque)
        for joint, torque in zip(self.plant.joints, self.torque, strict=True):
            joint.apply_torque(float(torque))
        start = time.perf_counter()
        for _ in range(PHYSICS_STEPS_PER_CYCLE):
            self.plant.step()
        self.plant_wall_s += time.perf_counter() - start

    def fall_reason(self) -> str:
        position, quaternion = self.plant.base_pose()
        z_c = self.config.walking.lip.com_height_m
        if position[2] - self.support_height_m < 0.6 * z_c:
            return "base height below 0.6 z_c"
        if math.acos(min(max(rotation_from_quaternion(quaternion)[2, 2], -1.0), 1.0)) \
                > FALL_TILT_RAD:
            return "trunk tilt beyond 45 deg"
        feet = set(self.foot_links.values())
        for contact in self.plant.contacts():
            if contact.link not in feet:
                return f"contact of {contact.link}"
        return ""


def controller_model(config: HarnessConfig, plant: Plant) -> RobotModel:
    """The dynamics model the controller gets (see ``plant_matched_model``)."""
    if config.plant_matched_model:
        return plant_matched_model(plant.description)
    return RobotModel(plant.description)


def run_standing(config: HarnessConfig, duration_s: float, plant: Plant | None = None
                 ) -> tuple[Trajectory, Plant]:
    """Hold the standing posture for ``duration_s``; returns the record and the plant."""
    loop = _Loop(config, plant)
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
    """Walk the footstep plan once (see the module docstring)."""
    wall_start = time.perf_counter()
    loop = _Loop(config, plant)
    walking = config.walking
    planner = WalkingPlanner(walking)
    controller = WalkingController(planner, controller_model(config, loop.plant))
    schedule = planner.schedule
    gait = walking.gait
    budget = (walking.settle_s + gait.initial_transfer_s + gait.step_count
              * (gait.single_support_max_s + gait.double_support_s + 0.1) + config.rest_s)
    cycles = math.ceil(budget / loop.dt)
    record = Trajectory(cycles)
    control_ns = np.zeros(cycles, dtype=np.int64)
    plan_ns: list[int] = []
    onsets: list[float | None] = [p.start_time_s for p in config.pushes]
    for push in config.pushes:
        if push.start_time_s is not None:
            _schedule_push(loop.plant, push, push.start_time_s)
    landings: list[float] = []
    pending: list[tuple[float, str, tuple[float, float]]] = []
    seen_single, seen_touchdowns = 0, 0
    fell, reason, fall_time = False, "", None
    err2 = cmd2 = 0.0
    err_cycles = 0
    n = 0
    for n in range(cycles):
        now = n * loop.dt
        loop.read(n)
        est = loop.state.estimate
        if n % PLAN_EVERY_CYCLES == 0 or est.replan_requested:
            est.replan_requested = False
            start = time.perf_counter_ns()
            planner.plan(loop.state, loop.state.plan)
            plan_ns.append(time.perf_counter_ns() - start)
        start = time.perf_counter_ns()
        controller.compute(loop.state, loop.command, loop.dt)
        control_ns[n] = time.perf_counter_ns() - start
        # Pushes given by step and phase start from that step's actual single support.
        while seen_single < len(schedule.single_support_starts_s):
            seen_single += 1
            ss_start = schedule.single_support_starts_s[seen_single - 1]
            for i, push in enumerate(config.pushes):
                if push.step == seen_single and onsets[i] is None:
                    onsets[i] = ss_start + float(push.phase) * gait.single_support_s
                    _schedule_push(loop.plant, push, max(onsets[i], now + loop.dt))
        while seen_touchdowns < len(schedule.touchdown_times_s):
            seen_touchdowns += 1
            foot = planner.footsteps.landing_foot(seen_touchdowns)
            pending.append((now + LANDING_CHECK_DELAY_S, "left" if foot.is_left else "right",
                            foot.center_in_world))
        phase = schedule.phase
        walking_now = schedule.started and now >= schedule.walk_start_s \
            and phase.kind is not PhaseKind.REST
        if walking_now:
            du_x = est.cop_measured_in_world_m[0] - controller.cop_nominal_in_world[0]
            du_y = est.cop_measured_in_world_m[1] - controller.cop_nominal_in_world[1]
            err2 += du_x * du_x + du_y * du_y
            dc_x = controller.cop_command_in_world[0] - controller.cop_nominal_in_world[0]
            dc_y = controller.cop_command_in_world[1] - controller.cop_nominal_in_world[1]
            cmd2 += dc_x * dc_x + dc_y * dc_y
            err_cycles += 1
        loop.actuate(controller.joint_loop)
        record.append(loop.plant, loop.state, loop.sole_frames, n * loop.dt, controller)
        while pending and pending[0][0] <= now + 1e-9:
            _, side, target = pending.pop(0)
            sole, _ = loop.plant.link_pose_in_world(loop.sole_frames[side])
            landings.append(math.hypot(sole[0] - target[0], sole[1] - target[1]))
        reason = loop.fall_reason()
        if reason:
            fell, fall_time = True, now + loop.dt
            n += 1
            break
        if phase.kind is PhaseKind.REST and now >= schedule.phase_start_s + config.rest_s:
            n += 1
            break
    else:
        n = cycles
    wall = time.perf_counter() - wall_start
    control_us = control_ns[:n] / 1e3
    plan_us = np.array(plan_ns) / 1e3 if plan_ns else np.zeros(1)
    summary = WalkSummary(
        timing=str(walking.timing), seed=config.seed, steps_planned=gait.step_count,
        steps_taken=len(schedule.touchdown_times_s), fell=fell, fall_reason=reason,
        fall_time_s=fall_time, landing_errors_m=tuple(landings),
        step_durations_s=tuple(schedule.step_durations_s),
        touchdown_times_s=tuple(schedule.touchdown_times_s),
        rms_cop_error_m=math.sqrt(err2 / err_cycles) if err_cycles else 0.0,
        rms_cop_command_error_m=math.sqrt(cmd2 / err_cycles) if err_cycles else 0.0,
        early_touchdowns=schedule.early_touchdowns, late_touchdowns=schedule.late_touchdowns,
        push_onsets_s=tuple(onsets), push_detections=loop.state.estimate.push_count,
        solves=planner.solves,
        controller_median_us=float(np.median(control_us)),
        controller_p99_us=float(np.percentile(control_us, 99)),
        planner_median_us=float(np.median(plan_us)),
        planner_p99_us=float(np.percentile(plan_us, 99)),
        plant_steps_per_s=n * PHYSICS_STEPS_PER_CYCLE / wall if wall > 0 else 0.0,
        physics_steps_per_s=(n * PHYSICS_STEPS_PER_CYCLE / loop.plant_wall_s
                             if loop.plant_wall_s > 0 else 0.0),
        sim_time_s=n * loop.dt, wall_time_s=wall,
    )
    return summary, record


def _schedule_push(plant: Plant, push: Push, start_s: float) -> None:
    fx, fy = push.force_in_world_n
    plant.push((fx, fy, 0.0), push.duration_s, start_s=max(start_s, plant.time_s))


def pushes_for(specs: Sequence[Push]) -> tuple[Push, ...]:
    """Validated pushes as a tuple (a harness config field)."""
    for push in specs:
        push.validate()
    return tuple(specs)
