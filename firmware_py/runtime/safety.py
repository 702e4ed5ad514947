"""Safety: the state machine, its fault monitor and the safe sequence, before any command leaves.

Each cycle, after the controller, :meth:`Safety.step` applies a pending operator stop, then the
newest posted operator/check event, then the fault monitor's event (each through the pure
:func:`~firmware_py.runtime.safety_table.transition`), and finally shapes the command by state:

- BOOT, CHECK, READY, OFF: torque off, goal currents zero;
- STAND, WALK: the controller's goal currents, clamped to the current limits;
- SAFE: damping (``-gain * velocity``, clamped, non-finite -> 0) for ``damping_cycles`` cycles
  counted from entry, then SAFE_SEQUENCE_DONE -> OFF and torque off.

Nothing here raises on any measurement (NaN included). :meth:`Safety.request_stop` only sets a
flag, so it is safe to call from a signal handler; :meth:`Safety.post` may be called from
another thread (one slot: the newest event wins; a stop is never lost, it has its own flag).
"""

from __future__ import annotations

import numpy as np

from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.fault_monitor import FaultMonitor, JointLimits, SafetyConfig
from firmware_py.runtime.safety_table import FAULTS, transition
from firmware_py.runtime.state import JointCommand, RobotState
from protocol.telemetry.codes import NO_BIT, NO_MOTOR, CommandMode, SafetyAction
from protocol.telemetry.codes import RuntimeState as S
from protocol.telemetry.codes import SafetyEvent as E

_TORQUE_STATES = (S.STAND, S.WALK)


class Safety:
    """The runtime's safety layer.

    Attributes:
        state: the current :class:`RuntimeState`.
        last_event / last_action: what caused the last state change, and its action.
        fault_event, faulty_motor_id, faulty_bit: the first fault that changed the state (latched).
        damping_sent: damping cycles sent since SAFE was entered.
    """

    def __init__(self, limits: JointLimits, config: SafetyConfig | None = None) -> None:
        self.config = config if config is not None else SafetyConfig()
        self.limits = limits
        self.monitor = FaultMonitor(self.config, limits)
        n = limits.lower_rad.shape[0]
        self._bad = np.zeros(n, dtype=bool)
        self._ok = np.zeros(n, dtype=bool)
        self._negative_limit_a = -limits.current_a
        self.state = S.BOOT
        self.last_event = E.NONE
        self.last_action = SafetyAction.NONE
        self.fault_event = E.NONE
        self.faulty_motor_id = NO_MOTOR
        self.faulty_bit = NO_BIT
        self.damping_sent = 0
        self._stop_requested = False
        self._posted_event = E.NONE
        self._posted_seq = 0
        self._taken_seq = 0

    def request_stop(self) -> None:
        """Operator stop (SIGINT, SIGTERM, console): applied at the next :meth:`step`."""
        self._stop_requested = True

    def post(self, event: E) -> None:
        """Queue an operator or start-up-check event for the next :meth:`step`."""
        if event == E.OPERATOR_STOP:
            self._stop_requested = True
            return
        self._posted_event = event
        self._posted_seq += 1  # written last: the loop sees the event once the count moves

    def handle(self, event: E) -> SafetyAction:
        """Apply one event now; returns the transition's action."""
        next_state, action = transition(self.state, event)
        if next_state is not self.state:
            if next_state is S.SAFE:
                self.damping_sent = 0
            if self.fault_event == E.NONE and event in FAULTS:
                self.fault_event = event
                self.faulty_motor_id = self.monitor.faulty_motor_id
                self.faulty_bit = self.monitor.faulty_bit
            self.state = next_state
            self.last_event = event
            self.last_action = action
        return action

    def step(self, robot: RobotState, command: JointCommand, timing: CycleTiming) -> None:
        """Events, checks, then the command shaped for the state (see the module doc)."""
        if self._stop_requested:
            self._stop_requested = False
            self.handle(E.OPERATOR_STOP)
        seq = self._posted_seq
        if seq != self._taken_seq:
            self._taken_seq = seq
            self.handle(self._posted_event)
        fault = self.monitor.check(robot, command, timing)
        if fault != E.NONE:
            self.handle(fault)
        self.shape(robot, command)

    def on_exception(
        self, robot: RobotState, command: JointCommand, event: E = E.CYCLE_EXCEPTION
    ) -> None:
        """The cycle broke off (an exception, or an interrupt as OPERATOR_STOP): the event, then
        the command for the resulting state."""
        self.handle(event)
        self.shape(robot, command)

    def shape(self, robot: RobotState, command: JointCommand) -> None:
        """Overwrite ``command`` with what the current state allows."""
        goal = command.goal_current_a
        if self.state in _TORQUE_STATES:
            # minimum/maximum rather than clip: a third of the cost for 20 joints.
            np.minimum(goal, self.limits.current_a, out=goal)
            np.maximum(goal, self._negative_limit_a, out=goal)
            command.mode = CommandMode.CURRENT
            return
        if self.state is S.SAFE:
            if self.damping_sent < self.config.damping_cycles:
                self._damping(robot.joints.velocity_rad_s, goal)
                command.mode = CommandMode.DAMP
                self.damping_sent += 1
                return
            self.handle(E.SAFE_SEQUENCE_DONE)
        goal.fill(0.0)
        command.mode = CommandMode.TORQUE_OFF

    def _damping(self, velocity_rad_s: np.ndarray, goal: np.ndarray) -> None:
        limit = self.config.damping_current_limit_a
        np.multiply(velocity_rad_s, -self.config.damping_gain_a_per_rad_s, out=goal)
        np.minimum(goal, limit, out=goal)
        np.maximum(goal, -limit, out=goal)
        np.isfinite(goal, out=self._ok)
        np.logical_not(self._ok, out=self._bad)
        np.copyto(goal, 0.0, where=self._bad)
