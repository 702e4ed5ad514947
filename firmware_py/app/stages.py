"""The stages between sensing and safety: estimator, planner, controller.

A :data:`StageFactory` builds them for a robot description and a configuration; the
application calls it once, after start-up. :func:`standing_stages` is the default: the state
estimator, the standing plan and the standing controller (posture hold with gravity
compensation), sharing one pinocchio model of the robot.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from firmware_py.app.config import AppConfig
from firmware_py.app.standing_plan import StandingPlanner
from firmware_py.estimation import StateEstimator
from firmware_py.model import RobotModel
from firmware_py.runtime.controller import Controller
from firmware_py.runtime.interfaces import Estimator, Planner
from firmware_py.walking.standing import StandingController
from protocol.robot import RobotDescription


@dataclass
class Stages:
    """The three plug-in stages of the cycle."""

    estimator: Estimator
    planner: Planner
    controller: Controller


StageFactory = Callable[[RobotDescription, AppConfig], Stages]


def standing_stages(description: RobotDescription, config: AppConfig) -> Stages:
    """State estimator, standing plan, standing controller, on one model of ``description``."""
    model = RobotModel(description)
    return Stages(
        StateEstimator(model, description),
        StandingPlanner(),
        StandingController(model=model),
    )
