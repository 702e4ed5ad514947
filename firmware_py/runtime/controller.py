"""The controller interface: the cycle's control stage, writing goal currents in place.

A controller reads the shared :class:`~firmware_py.runtime.state.RobotState` (measurements,
estimate, plan) and writes one goal current per joint [A] into the preallocated
``command_out.goal_current_a`` (``out=`` / ``np.copyto``; never rebinding the array). It does
not choose the command mode or enforce limits: :class:`~firmware_py.runtime.safety.Safety`
does both right after it, before anything leaves.
"""

from __future__ import annotations

from typing import Protocol

from firmware_py.runtime.state import JointCommand, RobotState


class Controller(Protocol):
    """CoP loop, CoM integration, IK, feed-forward and joint loop: state -> goal currents."""

    def compute(self, state: RobotState, command_out: JointCommand, dt_s: float) -> None:
        """Write this cycle's goal currents [A] into ``command_out.goal_current_a``.

        Args:
            state: everything measured, estimated and planned so far this cycle.
            command_out: the preallocated command; only ``goal_current_a`` is the controller's.
            dt_s: the nominal control period [s] (0.005 at 200 Hz).
        """
        ...


class ZeroController:
    """Commands zero current on every joint: the controller before there is one, and a fake."""

    def compute(self, state: RobotState, command_out: JointCommand, dt_s: float) -> None:
        command_out.goal_current_a.fill(0.0)
