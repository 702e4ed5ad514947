"""The cyclic executive: one fixed sequence of stages per 5 ms cycle.

The tick, in this order, every cycle (:data:`TICK_SEQUENCE`):

1. ``bus_read``   -- ``BusMaster.read``: Sync Read of every chain into ``state.joints``;
2. ``sensors``    -- ``SensorReader.drain``: CAN frames into ``state.sensors``;
3. ``estimate``   -- ``Estimator.update``: CoM, DCM, CoP, push detection;
4. ``plan``       -- ``Planner.plan``, only in the 10 Hz slot (cycle index a multiple of
   ``plan_every_cycles``, 20 at 200 Hz) or on demand (:meth:`Executive.request_plan`, or the
   estimator's ``replan_requested`` on a push);
5. ``control``    -- ``Controller.compute``: goal currents;
6. ``safety``     -- ``Safety.step``: events, fault checks, command shaped by state;
7. ``bus_write``  -- ``BusMaster.write``: the command leaves;
8. ``telemetry``  -- ``Telemetry.publish``: the record is copied into the ring.

The cycle boundary (:meth:`Executive.tick`) is the only place that catches exceptions: any
exception from a stage sends the runtime to the safe state, and the safe command is written at
once (a ``KeyboardInterrupt`` there counts as an operator stop). :meth:`Executive.run` warms
up with the collector on, then ``gc.collect(); gc.freeze(); gc.disable()`` once, so no
collection ever runs inside the steady loop; it ends when safety reaches OFF (after the
torque-off command was written) or after ``max_cycles``.
"""

from __future__ import annotations

import gc
import signal
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass

from firmware_py.errors import FirmwareError
from firmware_py.runtime.clock import Clock, CycleTiming
from firmware_py.runtime.controller import Controller
from firmware_py.runtime.interfaces import BusMaster, Estimator, Planner, SensorReader, Telemetry
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import JointCommand, RobotState
from protocol.telemetry.codes import RuntimeState, SafetyEvent

TICK_SEQUENCE = (
    "bus_read",
    "sensors",
    "estimate",
    "plan",
    "control",
    "safety",
    "bus_write",
    "telemetry",
)
"""The stages of one cycle, in order (``plan`` only in its slot or on demand)."""


@dataclass(frozen=True, slots=True)
class ExecutiveConfig:
    """How the executive runs.

    Attributes:
        plan_every_cycles: cycles between planner slots (20 -> 10 Hz at 200 Hz).
        warmup_cycles: cycles run before the collector is frozen and disabled.
        manage_gc: freeze and disable the collector after warm-up (restored when ``run`` ends).
    """

    plan_every_cycles: int = 20
    warmup_cycles: int = 50
    manage_gc: bool = True


class Executive:
    """Runs the stages on the clock. ``state`` and ``command`` are preallocated and shared.

    ``command`` (the goal currents the controller writes and the bus master sends) is made here
    unless given, e.g. by :meth:`firmware_py.telemetry.writer.RingTelemetry.state_in_record`.
    """

    def __init__(
        self,
        clock: Clock,
        bus: BusMaster,
        sensors: SensorReader,
        estimator: Estimator,
        planner: Planner,
        controller: Controller,
        safety: Safety,
        state: RobotState,
        telemetry: Telemetry | None = None,
        config: ExecutiveConfig | None = None,
        command: JointCommand | None = None,
    ) -> None:
        self.config = config if config is not None else ExecutiveConfig()
        if self.config.plan_every_cycles < 1:
            raise FirmwareError("ExecutiveConfig.plan_every_cycles must be >= 1")
        self.clock = clock
        self.bus = bus
        self.sensors = sensors
        self.estimator = estimator
        self.planner = planner
        self.controller = controller
        self.safety = safety
        self.state = state
        self.telemetry = telemetry
        self.command = command if command is not None else JointCommand.create(state.joint_count)
        if self.command.goal_current_a.shape != (state.joint_count,):
            raise FirmwareError(
                f"command has {self.command.goal_current_a.shape[0]} goal currents "
                f"for {state.joint_count} joints"
            )
        self.dt_s = clock.period_ns / 1e9
        self.plans = 0
        self.exceptions = 0
        self.last_exception = ""
        self._plan_requested = False

    def request_plan(self) -> None:
        """Run the planner in the next cycle, whatever the slot."""
        self._plan_requested = True

    def run(self, max_cycles: int | None = None) -> int:
        """Start the clock and run cycles until OFF or ``max_cycles``; returns cycles run."""
        self.clock.start()
        was_enabled = gc.isenabled()
        managed = False
        ran = 0
        try:
            warmup = self.config.warmup_cycles if self.config.manage_gc else -1
            while max_cycles is None or ran < max_cycles:
                if ran == warmup:
                    gc.collect()  # once, between warm-up and the steady loop
                    gc.freeze()
                    gc.disable()
                    managed = True
                try:
                    timing = self.clock.wait_next()
                except KeyboardInterrupt:  # Ctrl-C while waiting: stop from the next cycle
                    self.safety.request_stop()
                    continue
                self.tick(timing)
                ran += 1
                if self.safety.state is RuntimeState.OFF:
                    break
        finally:
            if managed:
                gc.unfreeze()
            if was_enabled:
                gc.enable()
        return ran

    def tick(self, timing: CycleTiming) -> None:
        """One cycle; the cycle boundary: an exception goes to the safe state."""
        try:
            self._stages(timing)
        except Exception as exc:  # the one broad catch of the runtime (see DEVELOPING.md)
            self.exceptions += 1
            self.last_exception = f"cycle {timing.cycle}: {type(exc).__name__}: {exc}"
            self._recover(timing, SafetyEvent.CYCLE_EXCEPTION)
        except KeyboardInterrupt:  # Ctrl-C without install_stop_signals: still a clean stop
            self._recover(timing, SafetyEvent.OPERATOR_STOP)

    def _stages(self, timing: CycleTiming) -> None:
        state = self.state
        cycle = timing.cycle
        state.cycle = cycle
        state.time_ns = timing.wake_ns
        self.bus.read(state.joints, state.chains, cycle)
        self.sensors.drain(state, cycle)
        self.estimator.update(state, self.dt_s)
        if (
            cycle % self.config.plan_every_cycles == 0
            or self._plan_requested
            or state.estimate.replan_requested
        ):
            self._plan_requested = False
            state.estimate.replan_requested = False
            self.plans += 1
            self.planner.plan(state, state.plan)
        self.controller.compute(state, self.command, self.dt_s)
        self.safety.step(state, self.command, timing)
        self.bus.write(self.command, cycle)
        if self.telemetry is not None:
            compute_ns = self.clock.now_ns() - timing.wake_ns
            self.telemetry.publish(state, self.command, timing, self.safety, compute_ns)

    def _recover(self, timing: CycleTiming, event: SafetyEvent) -> None:
        """The cycle broke off: apply ``event`` and write the command safety allows, at once."""
        self.safety.on_exception(self.state, self.command, event)
        try:
            self.bus.write(self.command, timing.cycle)
        except Exception as write_exc:  # still the boundary: retried next cycle
            self.exceptions += 1
            self.last_exception += f"; safe write failed: {type(write_exc).__name__}: {write_exc}"
        if self.telemetry is not None:
            try:
                compute_ns = self.clock.now_ns() - timing.wake_ns
                self.telemetry.publish(self.state, self.command, timing, self.safety, compute_ns)
            except Exception:  # telemetry must not stop the safe sequence
                self.exceptions += 1


def install_stop_signals(
    safety: Safety, signals: Iterable[int] = (signal.SIGINT, signal.SIGTERM)
) -> Callable[[], None]:
    """Route SIGINT/SIGTERM to an operator stop; returns a function restoring the old handlers.

    Must be called from the main thread (Python runs signal handlers there only). The handler
    only sets a flag; the stop is applied at the next cycle's safety stage.
    """
    if threading.current_thread() is not threading.main_thread():
        raise FirmwareError("install_stop_signals: must be called from the main thread")

    def on_signal(signum: int, frame: object) -> None:
        safety.request_stop()

    previous = {}
    for sig in signals:
        previous[sig] = signal.getsignal(sig)
        signal.signal(sig, on_signal)

    def restore() -> None:
        for sig, handler in previous.items():
            signal.signal(sig, handler)

    return restore
