"""The walking stages of the runtime: estimator, planner and controller for ``strider sim walk``.

The application (:class:`firmware_py.app.Application`) builds its three plug-in stages with a
:data:`~firmware_py.app.StageFactory`; :func:`walking_stages` gives it

- the :class:`~firmware_py.estimation.StateEstimator` (start-up feet on the bricks' top, the
  description's foot midpoint at the origin, as the plant spawns them);
- a :class:`GatedPlanner`: the standing plan until the walk is switched on, then the
  :class:`~firmware_py.walking.planner.WalkingPlanner` (10 Hz and on a detected push, the
  executive's slots);
- a :class:`GatedController`: the :class:`~firmware_py.walking.standing.StandingController`
  until the walk is switched on, then the
  :class:`~firmware_py.walking.controller.WalkingController`, whose gait schedule starts at
  its first cycle (double-support settle, then the steps). From then on it also refreshes the
  plan's targets (``WalkingPlanner.write``: no solve) every cycle, so that telemetry and the
  estimator's push detector see the current phase and step rather than the state of the last
  10 Hz slot (a step boundary would otherwise be recorded up to 100 ms late).

The switch (:class:`WalkSwitch`) is thrown by the lockstep glue once the runtime is in WALK
(the operator's OPERATOR_WALK after standing): the firmware parts never learn who threw it.
Both gated stages share one pinocchio model with the estimator (kinematics are identical);
the controller's dynamics use the plant-matched model of the direct harness
(:func:`tools.harness.plant_model.plant_matched_model`: the reflected rotor inertia lumped into
the driven links, as the PyBullet plant has it), or the firmware's own model when the plant
cancels its rotors' fake momentum (``PlantConfig.rotor_momentum_correction``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from firmware_py.app import AppConfig, Stages
from firmware_py.app.standing_plan import StandingPlanner
from firmware_py.estimation import StateEstimator
from firmware_py.estimation.config import EstimatorConfig, OdometryConfig, PushConfig
from firmware_py.model import RobotModel
from firmware_py.runtime.state import JointCommand, PlanState, RobotState
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.controller import StandingController, WalkingController
from firmware_py.walking.planner import WalkingPlanner
from protocol.robot import RobotDescription
from tools.harness.plant_model import plant_matched_model


@dataclass
class WalkSwitch:
    """Whether the walking stages are in charge (False: standing)."""

    walking: bool = False


class GatedPlanner:
    """The standing plan until the switch, then the walking planner (runtime ``Planner``).

    ``plan_ns[:plans]``: the wall time of each walking ``plan`` call [ns] (a measurement of
    the glue, not of the firmware, which never reads the wall clock).
    """

    def __init__(self, switch: WalkSwitch, walking: WalkingPlanner, capacity: int) -> None:
        self.switch = switch
        self.walking = walking
        self.standing = StandingPlanner()
        self.plan_ns = np.zeros(capacity, dtype=np.int64)
        self.plans = 0

    def plan(self, state: RobotState, plan_out: PlanState) -> None:
        if not self.switch.walking:
            self.standing.plan(state, plan_out)
            return
        start = time.perf_counter_ns()
        self.walking.plan(state, plan_out)
        if self.plans < len(self.plan_ns):
            self.plan_ns[self.plans] = time.perf_counter_ns() - start
            self.plans += 1


class GatedController:
    """The standing controller until the switch, then the walking controller (runtime
    ``Controller``); while walking, the plan's targets are refreshed every cycle.

    ``compute_ns[:walk_cycles]``: the wall time of each walking ``compute`` [ns] (the
    controller alone, without the refresh of the targets).
    """

    def __init__(self, switch: WalkSwitch, walking: WalkingController,
                 standing: StandingController, capacity: int) -> None:
        self.switch = switch
        self.walking = walking
        self.standing = standing
        self.compute_ns = np.zeros(capacity, dtype=np.int64)
        self.walk_cycles = 0

    def compute(self, state: RobotState, command_out: JointCommand, dt_s: float) -> None:
        if not self.switch.walking:
            self.standing.compute(state, command_out, dt_s)
            return
        start = time.perf_counter_ns()
        self.walking.compute(state, command_out, dt_s)
        if self.walk_cycles < len(self.compute_ns):
            self.compute_ns[self.walk_cycles] = time.perf_counter_ns() - start
        self.walk_cycles += 1
        dcm = state.estimate.dcm_in_world_m
        self.walking.planner.write(state.time_ns * 1e-9, (float(dcm[0]), float(dcm[1])),
                                   state.plan)


@dataclass
class WalkingStages:
    """What :func:`walking_stages` built, for the glue to read (plan, switch, parts)."""

    switch: WalkSwitch
    estimator: StateEstimator
    planner: WalkingPlanner
    controller: WalkingController
    gated_controller: GatedController
    gated_planner: GatedPlanner


def estimator_config(support_height_m: float) -> EstimatorConfig:
    """The estimator's defaults with the start-up feet at ``support_height_m`` [m], and push
    detection by the external force alone (``PushConfig.dcm_criteria`` off: walking)."""
    return EstimatorConfig(odometry=OdometryConfig(ground_height_m=support_height_m),
                           push=PushConfig(dcm_criteria=False))


class WalkingStageFactory:
    """A :data:`~firmware_py.app.StageFactory` for the walk; ``built`` after the app called it."""

    def __init__(self, walking: WalkingConfig, support_height_m: float, capacity: int,
                 realistic_rotors: bool = False) -> None:
        self.walking = walking
        self.support_height_m = support_height_m
        self.capacity = capacity
        self.realistic_rotors = realistic_rotors
        self.built: WalkingStages | None = None

    def __call__(self, description: RobotDescription, config: AppConfig) -> Stages:
        # Against a plant that cancels its lumped rotors' fake momentum the firmware's own
        # model (the reflected inertia as each joint's armature, the real robot's) matches it.
        model = (RobotModel(description) if self.realistic_rotors
                 else plant_matched_model(description))
        switch = WalkSwitch()
        estimator = StateEstimator(model, description, estimator_config(self.support_height_m))
        planner = WalkingPlanner(self.walking)
        controller = WalkingController(planner, model, attitude=estimator)
        standing = StandingController(self.walking, model)
        gated = GatedController(switch, controller, standing, self.capacity)
        gated_planner = GatedPlanner(switch, planner, self.capacity)
        self.built = WalkingStages(switch, estimator, planner, controller, gated, gated_planner)
        return Stages(estimator, gated_planner, gated)
