"""The plan of standing still: double support, no step, targets held at the standing CoM.

While the robot stands there is nothing to plan, but the rest of the cycle reads a plan: push
detection compares the measured DCM with ``plan.dcm_desired_in_world_m``, telemetry records
the targets. :class:`StandingPlanner` (a runtime ``Planner``) holds the DCM and CoP targets at
the ground projection of the first CoM the estimator reports (a standing robot's DCM rests
there); until then it follows it.
"""

from __future__ import annotations

import numpy as np

from firmware_py.runtime.state import PlanState, RobotState
from protocol.telemetry.codes import SupportPhase


class StandingPlanner:
    """Double support in place (see the module docstring)."""

    def __init__(self) -> None:
        self.held = False
        self.target_in_world_m = np.zeros(2)

    def plan(self, state: RobotState, plan_out: PlanState) -> None:
        """Write the standing plan into ``plan_out`` (in place)."""
        com = state.estimate.com_position_in_world_m
        if not self.held:
            self.target_in_world_m[0] = com[0]
            self.target_in_world_m[1] = com[1]
            self.held = bool(com[2] > 0.0)  # the estimator has run: a CoM above the ground
        np.copyto(plan_out.dcm_desired_in_world_m, self.target_in_world_m)
        np.copyto(plan_out.cop_desired_in_world_m, self.target_in_world_m)
        np.copyto(plan_out.next_foothold_in_world_m, self.target_in_world_m)
        plan_out.step_index = 0
        plan_out.support_phase = SupportPhase.DOUBLE
        plan_out.remaining_step_time_s = 0.0
        plan_out.step_timing_optimised = False
