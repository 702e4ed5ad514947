"""One walk through the whole stack, in lockstep, in this process.

:func:`run_sim_walk` builds

- the simulated robot (:class:`sim_bus.robot.RobotSim`: the PyBullet plant on the walk's
  bricks, three emulated DYNAMIXEL PRO chains on in-process wires, IMU and ankle F/T nodes on a
  python-can ``virtual`` channel), seeded;
- the application (:class:`firmware_py.app.Application` on a
  :class:`~firmware_py.app.SimBackend`): bus master start-up over Protocol 2.0, the CAN sensor
  reader, safety, the 200 Hz executive on the :class:`~firmware_py.runtime.clock.SimClock`,
  the telemetry ring (not published: the glue drains it in-process), with the walking stages
  (:mod:`tools.sim_walk.stages`);
- the glue (:class:`~tools.sim_walk.glue.WalkGlue`) as the backend's ``advance``;

runs BOOT -> CHECK -> READY -> STAND -> WALK -> (rest or fall) -> SAFE -> OFF and returns the
:class:`WalkRun`: the summary (:class:`~tools.sim_walk.result.WalkResult`), the runtime's own
:class:`~firmware_py.app.RunSummary` and the telemetry records. PyBullet prints to file
descriptor 1 at connect; callers whose stdout is data wrap this in
:func:`sim_bus.robot.stdio.c_stdout_to_stderr`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from firmware_py.app import AppConfig, Application, RunConfig, RunSummary, SimBackend
from firmware_py.app.config import TelemetryConfig
from firmware_py.busmaster import BusMasterConfig
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.joint import motor_current_limits_a
from protocol import tables
from protocol.robot import RobotDescription
from protocol.telemetry.schema import TelemetrySchema
from sim_bus.robot import RobotSim
from tools.sim_walk.config import SimWalkConfig, walk_terrain
from tools.sim_walk.glue import WalkGlue
from tools.sim_walk.live import LivePublisher
from tools.sim_walk.result import WalkResult, make_result
from tools.sim_walk.stages import WalkingStageFactory
from tools.sim_walk.wire import MeteredTransport

#: Sim time the runtime may spend before the walk command: CHECK, READY, the stand [s].
STARTUP_ALLOWANCE_S = 1.0


@dataclass
class WalkRun:
    """A finished walk: its summary, the runtime's summary, the telemetry records, and when
    the walk started in the runtime's (and the records') time [s] (None: it never did)."""

    result: WalkResult
    run_summary: RunSummary
    schema: TelemetrySchema
    records: list[bytes]
    walk_start_s: float | None


def current_limit_scale(description: RobotDescription, walking: WalkingConfig) -> float:
    """The bus master's Torque Limit scale (a multiple of each joint's rated current) that
    lets every motor give the current the walking controller's joint loop may command.

    The joint loop clamps its goal currents at ``joints.current_limit_scale`` (2) times the
    default Torque Limit register (:func:`~firmware_py.walking.joint.motor_current_limits_a`:
    20 A on an H54-200, twice its 9.3 A rating); the bus master writes ``current_limit_scale``
    times the rated current, 1 by default, so through the buses the motors would clip the
    controller at half its range (the hip rolls need more than their rating in a third of the
    walk's cycles in the direct harness, which has no such clip). The largest ratio over the
    joints is used; the bus master caps each register at its maximum.
    """
    walking_limit = motor_current_limits_a(description, walking.joints.current_limit_scale)
    ratios = []
    for joint, limit_a in zip(description.actuated_joints, walking_limit, strict=True):
        assert joint.motor is not None
        rated_a = joint.limits.effort_nm / tables.model(joint.motor.model.name).torque_constant()
        ratios.append(limit_a / rated_a)
    return max(1.0, max(ratios))


def app_config(config: SimWalkConfig, description: RobotDescription) -> AppConfig:
    """The runtime's configuration: defaults, the motors' Torque Limit as the walking
    controller needs it (:func:`current_limit_scale`), a duration that bounds the whole run,
    telemetry kept in-process (a ring the glue drains every cycle, nothing on Zenoh)."""
    duration = STARTUP_ALLOWANCE_S + config.harness_s + config.stand_s + config.budget_s()
    bus = BusMasterConfig(current_limit_scale=current_limit_scale(description, config.walking))
    return AppConfig(bus=bus, run=RunConfig(duration_s=duration),
                     telemetry=TelemetryConfig(enabled=False, ring_slots=64))


def run_sim_walk(config: SimWalkConfig,
                 on_cycle: Callable[[WalkGlue, int], None] | None = None,
                 live: LivePublisher | None = None) -> WalkRun:
    """Walk once (see the module docstring); ``on_cycle(glue, k)`` before every cycle ``k``;
    ``live`` (entered) also publishes every record on Zenoh."""
    wall_start = time.perf_counter()
    terrain = walk_terrain(config)
    sim = RobotSim(terrain=terrain, config=config.sim, seed=config.seed)
    try:
        runtime = app_config(config, sim.description)
        assert runtime.run.duration_s is not None
        max_cycles = math.ceil(runtime.run.duration_s / runtime.run.period_s) + 200
        factory = WalkingStageFactory(config.walking, terrain.start_support_height_m, max_cycles,
                                      config.sim.plant.rotor_momentum_correction)
        meters = [MeteredTransport(sim.transports[name]) for name in sim.description.chains]
        glue = WalkGlue(config, sim, factory, meters, max_cycles)
        glue.on_cycle = on_cycle
        glue.live = live
        backend = SimBackend(meters, f"virtual:{sim.can_channel}", glue.advance)
        app = Application(runtime, backend, description=sim.description, stages=factory)
        glue.attach(app)
        summary = app.run()
        glue.drain()
        result = make_result(config, glue, summary, time.perf_counter() - wall_start)
        return WalkRun(result, summary, app.schema, glue.records, glue.walk_start_s)
    finally:
        sim.close()
