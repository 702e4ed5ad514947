"""The application: the runtime built from a configuration, run, and summarised.

:meth:`Application.run` does, in order:

1. BOOT: the robot description, the telemetry schema and the state (the record's own arrays),
   the clock and the transports from the backend, the bus master, safety with the joint
   limits (positions from the description, currents from the limits written to the motors);
2. CHECK: start-up of every chain (ping, models, settings, read back; torque stays off). Any
   problem ends the run here with :class:`~firmware_py.busmaster.StartupError` naming every
   motor and what is wrong; then the CAN sensor reader is opened and the stages built;
3. the loop (:class:`~firmware_py.runtime.executive.Executive`) on the backend's clock, with
   SIGINT/SIGTERM as operator stop; the sequencer moves CHECK -> READY -> STAND (torque on,
   the standing controller) and stops after ``run.duration_s``: SAFE (damping), then OFF
   (torque off), which ends the loop;
4. after the loop: torque off confirmed motor by motor, telemetry stopped, everything closed,
   and the :class:`~firmware_py.app.summary.RunSummary`.
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Callable

import numpy as np

from firmware_py.app.backends import PortsBackend, SimBackend
from firmware_py.app.config import AppConfig
from firmware_py.app.sequencer import Sequencer
from firmware_py.app.slcan import open_sensor_bus
from firmware_py.app.stages import StageFactory, standing_stages
from firmware_py.app.stats import CycleStats
from firmware_py.app.summarize import summarize
from firmware_py.app.summary import RunSummary
from firmware_py.app.tail import CycleTail
from firmware_py.busmaster import DxlBusMaster, StartupError
from firmware_py.runtime.executive import Executive, install_stop_signals
from firmware_py.runtime.fault_monitor import JointLimits
from firmware_py.runtime.safety import Safety
from firmware_py.sensors import CanSensorReader, parse_bus_spec
from firmware_py.telemetry.publisher import TelemetryPublisher
from firmware_py.telemetry.ring import DropPolicy, Ring
from firmware_py.telemetry.writer import RingTelemetry
from protocol.robot import RobotDescription, load_robot_description
from protocol.telemetry.codes import SafetyEvent
from protocol.telemetry.schema import TelemetrySchema

Backend = SimBackend | PortsBackend


def _ignore(line: str) -> None:
    """The default log: say nothing."""


class Application:
    """Strider's runtime as one object (see the module docstring).

    ``stages`` builds the estimator, planner and controller (default: the state estimator,
    the standing plan and the standing controller); ``log`` receives one line at a time
    (start-up report, real-time settings). After :meth:`run`, the parts stay inspectable:
    ``bus``, ``sensors``, ``safety``, ``executive``, ``records`` (the telemetry ring stage).
    """

    def __init__(
        self,
        config: AppConfig,
        backend: Backend,
        *,
        description: RobotDescription | None = None,
        stages: StageFactory = standing_stages,
        log: Callable[[str], None] = _ignore,
    ) -> None:
        self.config = config
        self.backend = backend
        self.description = description if description is not None else load_robot_description()
        self.stage_factory = stages
        self.log = log
        d = self.description
        self.joint_count = len(d.actuated_joints)
        self.schema = TelemetrySchema(self.joint_count, len(d.chains))
        self.clock = backend.clock(config)
        ring = Ring(self.schema.record_size, config.telemetry.ring_slots, DropPolicy.OLDEST)
        self.records = RingTelemetry(self.schema, self.clock.time_base, ring)
        ids = np.array([j.motor.dxl_id for j in d.actuated_joints if j.motor is not None])
        self.state, self.command = self.records.state_in_record(ids)
        self.bus: DxlBusMaster | None = None
        self.sensors: CanSensorReader | None = None
        self.executive: Executive | None = None
        self.publisher: TelemetryPublisher | None = None
        self.sequencer: Sequencer | None = None
        self.stats = CycleStats(self._stats_capacity(), len(d.chains), config.run.period_ns)
        self.safety: Safety | None = None
        self.startup_lines: tuple[str, ...] = ()
        self.shutdown_failures: tuple[str, ...] = ()

    def _stats_capacity(self) -> int:
        run = self.config.run
        if run.duration_s is None:
            return run.stats_cycles
        expected = round((run.duration_s + run.check_timeout_s) / run.period_s)
        return min(run.stats_cycles, expected + self.config.safety.damping_cycles + 64)

    def _limits(self, bus: DxlBusMaster) -> JointLimits:
        lower = np.array([j.limits.lower_rad for j in self.description.actuated_joints])
        upper = np.array([j.limits.upper_rad for j in self.description.actuated_joints])
        current = np.zeros(self.joint_count)
        for layout in bus.layouts:
            for motor in layout.motors:
                current[motor.joint_index] = motor.current_limit_a
        return JointLimits(lower, upper, current * self.config.run.current_fault_margin)

    def _max_cycles(self) -> int | None:
        run = self.config.run
        if run.duration_s is None:
            return None
        extra = self.config.safety.damping_cycles + self.config.run.check_cycles + 10
        return round((run.duration_s + run.check_timeout_s) / run.period_s) + extra

    def _start(self) -> DxlBusMaster:
        """BOOT -> CHECK and the buses' start-up; StartupError after cleaning up."""
        config, backend = self.config, self.backend
        transports, margin = backend.open(config, self.description.chains)
        bus_config = dataclasses.replace(config.bus, reply_margin_s=margin)
        if bus_config.request_ahead is None:
            bus_config = dataclasses.replace(bus_config, request_ahead=backend.request_ahead)
        bus = DxlBusMaster(
            self.description,
            transports,
            self.clock.now_ns,
            bus_config,
            read_only=config.run.read_only,
        )
        self.bus = bus
        self.safety = Safety(self._limits(bus), config.safety)
        self.sequencer = Sequencer(config.run, self.safety, config.safety)
        self.safety.handle(SafetyEvent.OPERATOR_START)
        for line in backend.lines:
            self.log(line)
        if backend.problems:
            raise StartupError(tuple(backend.problems))
        report = bus.start()
        self.startup_lines = report.lines
        for line in report.lines:
            self.log(line)
        return bus

    def run(self) -> RunSummary:
        """Run the whole sequence (module docstring); the summary. StartupError on refusal."""
        bus = None
        try:
            bus = self._start()
        finally:
            if bus is None:  # refused, or a port that would not open: close what did open
                if self.safety is not None:
                    self.safety.handle(SafetyEvent.CHECKS_FAILED)
                self.backend.close()
        restore = None
        try:
            self._build(bus)
            assert self.executive is not None
            if self.publisher is not None:
                self.publisher.start()
            if threading.current_thread() is threading.main_thread():
                restore = install_stop_signals(self.executive.safety)
            line = self.backend.enter_realtime(self.config)  # after every other thread
            if line is not None:
                self.log(line)
            self.executive.run(max_cycles=self._max_cycles())
        finally:
            if restore is not None:
                restore()
            self._close()
        return summarize(self)

    def _build(self, bus: DxlBusMaster) -> None:
        config = self.config
        np.copyto(self.state.joints.temperature_degc, bus.temperature_degc)
        stages = self.stage_factory(self.description, config)
        # Opened last: an SLCAN adapter sends frames from its open on, and a backlog built up
        # while the stages load would be the loop's first cycles' work.
        spec = parse_bus_spec(self.backend.can_spec, config.run.can_bitrate_bps)
        self.sensors = CanSensorReader(open_sensor_bus(spec), config.sensors, owns_bus=True)
        assert self.safety is not None and self.sequencer is not None
        tail = CycleTail(self.records, self.stats, self.sequencer, bus)
        self.executive = Executive(
            self.clock,
            bus,
            self.sensors,
            stages.estimator,
            stages.planner,
            stages.controller,
            self.safety,
            self.state,
            telemetry=tail,
            config=config.executive,
            command=self.command,
        )
        t = config.telemetry
        if t.enabled:
            self.publisher = TelemetryPublisher(
                self.records.ring, self.schema, t.robot, t.listen, t.connect
            )

    def _close(self) -> None:
        """Torque off confirmed, telemetry stopped, sensors and ports closed (all attempted)."""
        try:
            if self.bus is not None:
                self.shutdown_failures = self.bus.shutdown()
        finally:
            try:
                if self.publisher is not None:
                    self.publisher.stop()
            finally:
                if self.sensors is not None:
                    self.sensors.close()
                self.backend.close()
