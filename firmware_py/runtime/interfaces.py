"""The plug-in interfaces of the cyclic executive, one per stage of the cycle.

Each stage works in place on the preallocated :class:`~firmware_py.runtime.state.RobotState`
and must not allocate per cycle in steady state. The controller's interface is in
:mod:`firmware_py.runtime.controller`. Implementations: the bus master (DYNAMIXEL chains over a
``Transport``), the CAN sensor reader, the estimator, the step-timing planner, the telemetry
writer; the tests use fakes.
"""

from __future__ import annotations

from typing import Protocol

from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import ChainStatus, JointCommand, JointState, PlanState, RobotState


class BusMaster(Protocol):
    """The RS-485 chains: one read and one write per cycle."""

    def read(self, joints: JointState, chains: ChainStatus, cycle: int) -> None:
        """Sync Read every chain into ``joints`` (``missing`` set per motor) and ``chains``."""
        ...

    def write(self, command: JointCommand, cycle: int) -> None:
        """Send ``command``: torque off, damping or goal currents, by ``command.mode``."""
        ...


class SensorReader(Protocol):
    """The CAN sensors (IMU, ankle F/T)."""

    def drain(self, state: RobotState, cycle: int) -> None:
        """Decode every frame that arrived since the last call into ``state.sensors``.

        Sets ``last_update_cycle = cycle`` on each sensor that had a fresh frame; never waits.
        """
        ...


class Estimator(Protocol):
    """Attitude, kinematics, CoM/DCM, measured CoP, push detection."""

    def update(self, state: RobotState, dt_s: float) -> None:
        """Write ``state.estimate``; set ``estimate.replan_requested`` on a detected push."""
        ...


class Planner(Protocol):
    """The step-timing planner, run at 10 Hz and on demand."""

    def plan(self, state: RobotState, plan_out: PlanState) -> None:
        """Write the new plan (DCM/CoP targets, remaining step time, foothold) into ``plan_out``."""
        ...


class Telemetry(Protocol):
    """The last stage: hand the cycle's record on without ever blocking."""

    def publish(
        self,
        state: RobotState,
        command: JointCommand,
        timing: CycleTiming,
        safety: Safety,
        compute_ns: int,
    ) -> None:
        """Copy the cycle into a record and hand it to the publisher (drop rather than wait)."""
        ...
