"""Whole-body walking on fixed footholds (paper section III): planner, swing, inner loops.

- :class:`WalkingPlanner` (runtime ``Planner``): the DCM plan on the bricks, re-timed by the
  step-timing solver every 100 ms and on a push (optimized) or kept nominal (fixed, eq. 5).
- :class:`WalkingController` (runtime ``Controller``): CoP loop, CoM integrator, swing foot,
  leg IK, dynamics feed-forward, ankle CoP feedback and the joint loop -> goal currents [A].
- :class:`StandingController` (runtime ``Controller``): posture hold with gravity compensation.
- :class:`WalkingConfig`: every gain and parameter, SI defaults.

Wiring (one robot model shared): ``planner = WalkingPlanner(config)``;
``controller = WalkingController(planner, model)``; the executive calls ``planner.plan(state,
state.plan)`` in its 10 Hz slot and when ``state.estimate.replan_requested`` is set, and
``controller.compute(state, command, dt)`` every cycle.
"""

from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.controller import StandingController, WalkingController
from firmware_py.walking.planner import WalkingPlanner

__all__ = ["StandingController", "WalkingConfig", "WalkingController", "WalkingPlanner"]
