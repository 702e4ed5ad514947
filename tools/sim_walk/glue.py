"""The lockstep glue of a walk: the world's advance, operator commands, pushes, the referee.

:meth:`WalkGlue.advance` is the ``advance(dt_ns)`` of the application's
:class:`~firmware_py.app.SimBackend` (its :class:`~firmware_py.runtime.clock.SimClock` calls it
at every cycle): it steps the simulated robot, then, before the runtime's cycle reads the
buses, acts as the operator and the experimenter, never as part of the controller:

- the operator: once the runtime is in STAND (torque on, the standing controller) for
  ``stand_s`` it posts OPERATOR_WALK; when the runtime is in WALK it throws the
  :class:`~tools.sim_walk.stages.WalkSwitch` and asks the executive for a plan, so the walking
  planner and controller take over in the same cycle; ``rest_s`` after the walk reached rest,
  or at a fall, it requests the stop (SAFE: damping, then OFF);
- the experimenter: pushes with a time onset are scheduled on the plant when the walk starts;
  an ``sK:P`` push when the controller's gait schedule (the planner's
  :class:`~firmware_py.walking.schedule.GaitSchedule`, read-only) has entered step K's single
  support: at that instant plus P times the nominal single support (as the direct harness and
  the LIP walker do);
- the referee (:class:`~tools.sim_walk.referee.Referee`) judges the cycle that just ran;
- the recorder: every telemetry record drained from the ring (raw bytes, in order; also put on
  Zenoh when a :class:`~tools.sim_walk.live.LivePublisher` is attached), the wall
  time of the runtime's part and of the simulator's part of each cycle, and the wire time each
  chain used (:class:`~tools.sim_walk.wire.MeteredTransport`).

Time: the runtime's clock is sim time since its loop started (cycle k wakes at (k+1) x 5 ms);
``plant_offset_s`` maps it onto the plant's time.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from firmware_py.app import Application
from firmware_py.lipsim.config import Push
from protocol.telemetry.codes import RuntimeState, SafetyEvent
from sim_bus.robot import RobotSim
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.live import LivePublisher
from tools.sim_walk.referee import STOP_AFTER, Referee
from tools.sim_walk.stages import WalkingStageFactory, WalkingStages
from tools.sim_walk.wire import MeteredTransport


class WalkGlue:
    """The walk's lockstep glue (see the module docstring)."""

    def __init__(self, config: SimWalkConfig, sim: RobotSim, factory: WalkingStageFactory,
                 meters: list[MeteredTransport], max_cycles: int) -> None:
        self.config = config
        self.sim = sim
        self.factory = factory
        self.meters = meters
        self.app: Application | None = None
        self.records: list[bytes] = []
        self._buffer = bytearray(0)
        self.runtime_ns = np.zeros(max_cycles, dtype=np.int64)  # wall time between advances
        self.sim_ns = np.zeros(max_cycles, dtype=np.int64)  # wall time of each advance
        self.wire_s = np.zeros((max_cycles, len(meters)))
        self.cycles = 0
        self._after_advance_ns = 0
        self.plant_offset_s = 0.0
        self.stand_since_s: float | None = None
        self.walk_posted = False
        self.walk_start_s: float | None = None  # runtime time of the first walking cycle
        self.stop_requested_s: float | None = None
        self.stop_reason = ""
        self.referee: Referee | None = None
        self._onsets: list[float | None] = [None] * len(config.pushes)
        self._single_seen = 0
        #: Called with the glue and the index of every cycle about to run (a benchmark's
        #: sampling).
        self.on_cycle: Callable[[WalkGlue, int], None] | None = None
        #: Also publishes every drained record (``strider sim walk --publish``).
        self.live: LivePublisher | None = None

    def attach(self, app: Application) -> None:
        self.app = app
        self._buffer = bytearray(app.schema.record_size)

    @property
    def stages(self) -> WalkingStages:
        assert self.factory.built is not None, "the application has not built its stages"
        return self.factory.built

    @property
    def push_onsets_s(self) -> tuple[float | None, ...]:
        """When each push began, in runtime time [s] (None: never applied)."""
        return tuple(self._onsets)

    def drain(self) -> None:
        """Take every record the telemetry ring holds (also once after the run)."""
        if self.app is None or not self.config.telemetry:
            return
        ring = self.app.records.ring
        while ring.pop_into(self._buffer):
            record = bytes(self._buffer)
            self.records.append(record)
            if self.live is not None:
                self.live.put(record)

    def advance(self, dt_ns: int) -> None:
        """The backend's advance: the world steps ``dt_ns`` [ns], then the glue acts."""
        start = time.perf_counter_ns()
        k = self.cycles
        if k < len(self.sim_ns):
            if k > 0:
                self.runtime_ns[k - 1] = start - self._after_advance_ns
            for c, meter in enumerate(self.meters):
                taken = meter.take()  # before cycle 0: the start-up's exchanges, not a cycle's
                self.wire_s[k, c] = taken if k > 0 else 0.0
        self.sim.advance(dt_ns)
        self._after_advance_ns = time.perf_counter_ns()
        if k < len(self.sim_ns):
            self.sim_ns[k] = self._after_advance_ns - start
        if k == 0 and self.app is not None:
            clock = self.app.clock
            self.plant_offset_s = self.sim.time_s - (clock.now_ns() + clock.period_ns) * 1e-9
        self.cycles += 1
        self.drain()
        self._act()
        if self.on_cycle is not None:
            self.on_cycle(self, k)

    def _act(self) -> None:
        app = self.app
        assert app is not None
        now_s = (app.clock.now_ns() + app.clock.period_ns) * 1e-9  # the coming cycle's wake
        safety = app.safety
        if safety is None:
            return
        state = safety.state
        if state is RuntimeState.STAND and self.sim.base_held:
            if now_s >= self.config.harness_s - 1e-9:
                self.sim.release_base()
        elif state is RuntimeState.STAND and not self.walk_posted:
            self.stand_since_s = now_s if self.stand_since_s is None else self.stand_since_s
            if now_s - self.stand_since_s >= self.config.stand_s - 1e-9:
                safety.post(SafetyEvent.OPERATOR_WALK)
                self.walk_posted = True
        elif state is RuntimeState.WALK and self.walk_start_s is None:
            self._begin_walk(now_s)
        if self.walk_start_s is not None:
            self._during_walk(now_s)
        stop = self.config.stop_after_s
        if stop is not None and now_s >= stop and self.stop_requested_s is None:
            safety.request_stop()
            self.stop_requested_s = now_s
            self.stop_reason = STOP_AFTER

    def _begin_walk(self, now_s: float) -> None:
        app = self.app
        assert app is not None and app.executive is not None
        stages = self.stages
        stages.switch.walking = True
        app.executive.request_plan()
        self.walk_start_s = now_s
        self.referee = Referee(self.config, stages, self.sim.plant, app.state)
        for i, push in enumerate(self.config.pushes):
            if push.start_time_s is not None:
                self._apply(i, push, now_s + push.start_time_s, now_s)

    def _during_walk(self, now_s: float) -> None:
        assert self.referee is not None and self.app is not None
        starts = self.stages.planner.schedule.single_support_starts_s
        while self._single_seen < len(starts):
            self._single_seen += 1
            start = starts[self._single_seen - 1]
            for i, push in enumerate(self.config.pushes):
                if push.step == self._single_seen and self._onsets[i] is None:
                    onset = start + float(push.phase) * self.config.walking.gait.single_support_s
                    self._apply(i, push, onset, now_s)
        if self.stop_requested_s is not None or self.app.safety is None:
            return
        if self.app.safety.state is not RuntimeState.WALK:
            self.stop_requested_s = now_s  # the runtime left WALK by itself (a fault)
            return
        reason = self.referee.after_cycle(now_s - self.app.clock.period_ns * 1e-9, now_s)
        if reason:
            self.app.safety.request_stop()
            self.stop_requested_s = now_s
            self.stop_reason = reason

    def _apply(self, index: int, push: Push, onset_s: float, now_s: float) -> None:
        """Schedule push ``index`` on the plant at runtime time ``onset_s`` (not before the
        coming cycle)."""
        onset_s = max(onset_s, now_s)
        self._onsets[index] = onset_s
        fx, fy = push.force_in_world_n
        plant = self.sim.plant
        plant.push((fx, fy, 0.0), push.duration_s,
                   start_s=max(onset_s + self.plant_offset_s, plant.time_s))
