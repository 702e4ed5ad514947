"""The harness's plant and state plumbing: configuration, the plant on the bricks, one cycle's
reading and actuation, the fall test (used by :mod:`tools.harness.direct`)."""

from __future__ import annotations

import contextlib
import gc
import math
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from firmware_py.lipsim.config import Push
from firmware_py.model import RobotModel
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.walking.config import WalkingConfig
from sim_bus.plant import Plant, PlantConfig, brick_terrain, paper_footholds
from sim_bus.plant.frames import rotation_from_quaternion
from sim_bus.robot.stdio import c_stdout_to_stderr
from tools.harness.estimate import GroundTruthEstimator
from tools.harness.plant_model import plant_matched_model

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
    # PyBullet prints argv[0]= to fd 1 when it connects: keep a --json stdout clean.
    with c_stdout_to_stderr():
        return Plant(config=plant_config, terrain=brick_terrain(footholds, config.brick_height_m))


class Loop:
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


@contextlib.contextmanager
def collector_paused() -> Iterator[None]:
    """``gc.collect(); gc.freeze(); gc.disable()`` for the cycles, as the executive does."""
    was_enabled = gc.isenabled()
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        yield
    finally:
        gc.unfreeze()
        if was_enabled:
            gc.enable()


def schedule_push(plant: Plant, push: Push, start_s: float) -> None:
    fx, fy = push.force_in_world_n
    plant.push((fx, fy, 0.0), push.duration_s, start_s=max(start_s, plant.time_s))


def pushes_for(specs: Sequence[Push]) -> tuple[Push, ...]:
    """Validated pushes as a tuple (a harness config field)."""
    for push in specs:
        push.validate()
    return tuple(specs)
