"""The whole-robot simulator benchmark behind ``strider bench plant``.

What is timed: :class:`sim_bus.robot.RobotSim` in lockstep, the PyBullet plant at 1 kHz with
the 20 emulated motors on their three chains and the three CAN sensor nodes, driven the way the
firmware drives the real robot. A minimal bus master (:class:`BenchMaster`, protocol hot-path
encoders only) starts the motors over the bus (Return Delay 0, current mode, torque on; the
harness then lets go) and then, every 5 ms cycle, sends one Sync Write of goal currents and one
Sync Read of the 611..622 block per chain, decodes the replies and drains the CAN frames; the
goal currents come from a joint PD holding the standing posture, so the robot stands on its
own feet (contacts and all) for the run.

Figures (wall time from ``time.perf_counter_ns``):

* ``realtime_factor``: simulated seconds per wall second of the simulator alone (motor loops,
  physics, sensor nodes, and the instructions executed on the emulated chains), the goal being
  >= 5; ``realtime_factor_with_host`` includes the bench's bus master;
* the simulator's time split: ``physics_share`` (Plant.step), ``devices_share`` (motor loops
  plus executing bus instructions), ``can_share`` (sensor sampling, encoding, sending),
  ``other_share`` (the lockstep loop itself);
* a baseline measured in the same run: the bare plant stepped with the robot held and no
  devices or sensors (``plant_only_realtime_factor``), and the ratio of the two.
"""

from __future__ import annotations

import gc
import time

import can
import numpy as np

from protocol import tables
from protocol.dxl import (
    Field,
    Packet,
    StreamParser,
    SyncReadRequest,
    SyncWriteEncoder,
    build_read,
    build_write,
)
from sim_bus.errors import SimBusError
from sim_bus.plant import Plant
from sim_bus.robot import RobotSim, RobotSimConfig, StepTiming
from sim_bus.robot.harness import Harness
from sim_bus.robot.sim import terrain_for

CYCLE_NS = 5_000_000
GOAL_REALTIME_FACTOR = 5.0
#: Joint PD gains [N m/rad, N m s/rad] by motor model (legs stiff, arms soft).
GAINS = {
    "H54-200-S500-R": (900.0, 12.0),
    "H54-100-S500-R": (600.0, 8.0),
    "H42-20-S300-R": (30.0, 0.8),
    "M42-10-S260-R": (15.0, 0.3),
}
PRESENT = (Field("position", 0, 4, True), Field("velocity", 4, 4, True))
FELL_BELOW_M = 0.5  # pelvis height under which the robot counts as fallen [m]


class ChainMaster:
    """One chain's preallocated Sync Write / Sync Read and its joints' PD in raw units.

    ``bus_ns`` accumulates the wall time of the transport writes, i.e. of the emulated chain
    executing the instructions (device emulation, not host work).
    """

    def __init__(self, sim: RobotSim, chain: str) -> None:
        joints = [j for j in sim.description.actuated_joints if j.motor and j.motor.chain == chain]
        motors = [j.motor for j in joints if j.motor is not None]
        models = [tables.model(m.model.name) for m in motors]
        self.transport = sim.transports[chain]
        self.ids = [m.dxl_id for m in motors]
        self.joints = [j.name for j in joints]
        self.models = models
        self.writer = SyncWriteEncoder(models[0].goal_current_item.address, 2, self.ids)
        self.request = SyncReadRequest(611, 12, self.ids)
        self.decoder = self.request.decoder(PRESENT)
        self.buffer = bytearray(2 * self.request.reply_size + 64)
        direction = np.array([m.direction for m in motors], dtype=float)
        self.q_offset = np.array([m.zero_offset_ticks for m in motors], dtype=float)
        self.q_scale = direction * [tables.rad_per_tick(m.resolution) for m in models]
        self.qd_scale = direction * [m.si_scale("present_velocity") for m in models]
        nm_per_raw = [m.torque_constant() * m.si_scale(m.goal_current_name) for m in models]
        self.raw_per_nm = direction / (np.array(nm_per_raw) * sim.config.gear_efficiency)
        self.kp = np.array([GAINS[m.name][0] for m in models])
        self.kd = np.array([GAINS[m.name][1] for m in models])
        names = sim.description.joint_names
        standing = dict(zip(names, sim.description.standing_positions(), strict=True))
        self.q_ref = np.array([standing[name] for name in self.joints])
        self.limit = np.zeros(len(self.ids))
        self.goal = np.zeros(len(self.ids), dtype=np.int64)
        self._q = np.zeros(len(self.ids))
        self._tau = np.zeros(len(self.ids))
        self.bus_ns = 0

    def cycle(self) -> int:
        """Sync Write the goals of the last cycle, Sync Read, joint PD; fresh motor count."""
        transport, clock = self.transport, time.perf_counter_ns
        t0 = clock()
        transport.write(self.writer.encode(self.goal))
        transport.write(self.request.packet)
        self.bus_ns += clock() - t0
        count = transport.read_into(self.buffer, self.request.reply_size, 0.002)
        fresh = self.decoder.decode(self.buffer, count)
        q, tau = self._q, self._tau
        np.subtract(self.decoder.values["position"], self.q_offset, out=q)
        q *= self.q_scale
        np.subtract(self.q_ref, q, out=tau)
        tau *= self.kp
        tau -= self.kd * self.qd_scale * self.decoder.values["velocity"]
        tau *= self.raw_per_nm
        np.clip(np.rint(tau), -self.limit, self.limit, out=tau)
        self.goal[:] = tau
        return fresh

    def command(self, dxl_id: int, item: tables.Item, value: int | None = None) -> int:
        """Start-up: a Write (``value``) or a Read of one item; the value read or written."""
        if value is None:
            packet = build_read(dxl_id, item.address, item.size)
        else:
            packet = build_write(dxl_id, item.address, item.encode(value))
        self.transport.write(packet)
        count = self.transport.read_into(self.buffer, 11, 0.01)
        replies = [p for p in StreamParser().feed(self.buffer[:count]) if isinstance(p, Packet)]
        if len(replies) != 1 or replies[0].error:
            raise SimBusError(f"bench start-up: ID {dxl_id} {item.name}: reply {replies}")
        return item.decode(replies[0].params) if value is None else value


class BenchMaster:
    """A minimal bus master over every chain of ``sim`` (see the module docstring)."""

    def __init__(self, sim: RobotSim) -> None:
        self.chains = [ChainMaster(sim, name) for name in sim.transports]
        self.bus = can.Bus(interface="virtual", channel=sim.can_channel)
        self.frames = 0

    def start(self) -> None:
        """Every motor: Return Delay 0, current mode, Torque Limit read back, torque on."""
        for chain in self.chains:
            for k, (dxl_id, model) in enumerate(zip(chain.ids, chain.models, strict=True)):
                chain.command(dxl_id, model.item("return_delay_time"), 0)
                chain.command(dxl_id, model.item("operating_mode"), 0)
                chain.limit[k] = chain.command(dxl_id, model.item("torque_limit"))
                chain.command(dxl_id, model.item("torque_enable"), 1)

    def cycle(self) -> int:
        """One 5 ms cycle of bus and CAN work; fresh motor count."""
        fresh = 0
        for chain in self.chains:
            fresh += chain.cycle()
        while self.bus.recv(0.0) is not None:
            self.frames += 1
        return fresh

    @property
    def bus_ns(self) -> int:
        return sum(chain.bus_ns for chain in self.chains)

    def close(self) -> None:
        self.bus.shutdown()


def plant_only_rate(config: RobotSimConfig, steps: int) -> float:
    """Baseline: simulated s per wall s of the bare plant stepping, robot held, no devices."""
    with Plant(config=config.plant, terrain=terrain_for(config)) as plant:
        Harness(plant)
        start = time.perf_counter_ns()
        for _ in range(steps):
            plant.step()
        wall_ns = time.perf_counter_ns() - start
    return steps * plant.config.time_step_s / (wall_ns * 1e-9)


def timed_cycles(sim: RobotSim, master: BenchMaster, cycles: int) -> tuple[int, int, int]:
    """Run ``cycles`` bus cycles + 5 ms advances, collector off: (wall, host, fresh motors)."""
    clock = time.perf_counter_ns
    sim.timing = StepTiming()
    host_ns = fresh = 0
    enabled = gc.isenabled()
    gc.disable()
    try:
        start = clock()
        for _ in range(cycles):
            t0 = clock()
            fresh += master.cycle()
            host_ns += clock() - t0
            sim.advance(CYCLE_NS)
        wall_ns = clock() - start
    finally:
        if enabled:
            gc.enable()
    return wall_ns, host_ns - master.bus_ns, fresh


def bench_plant(
    duration_s: float = 10.0, seed: int = 0, terrain: str = "flat", baseline_steps: int = 2000
) -> dict[str, object]:
    """Run the benchmark (see the module docstring); the figures as a flat dict."""
    config = RobotSimConfig(terrain=terrain)  # type: ignore[arg-type]
    cycles = max(1, round(duration_s * 1e9 / CYCLE_NS))
    with RobotSim(config=config, seed=seed) as sim:
        master = BenchMaster(sim)
        try:
            master.start()
            sim.advance(CYCLE_NS)  # the harness lets go: every leg motor has torque on
            z_start = float(sim.plant.base_pose()[0][2])
            wall_ns, host_ns, fresh = timed_cycles(sim, master, cycles)
            z_end = float(sim.plant.base_pose()[0][2])
            timing, bus_ns, frames = sim.timing, master.bus_ns, master.frames
        finally:
            master.close()
    sim_ns = wall_ns - host_ns  # the simulator's part of the loop
    sim_s = cycles * CYCLE_NS * 1e-9
    devices_ns = timing.devices_ns + bus_ns
    parts_ns = devices_ns + timing.physics_ns + timing.sensors_ns
    baseline = plant_only_rate(config, baseline_steps)
    rate = sim_s / (sim_ns * 1e-9)
    return {
        "realtime_factor": rate,
        "realtime_factor_with_host": sim_s / (wall_ns * 1e-9),
        "goal_realtime_factor": GOAL_REALTIME_FACTOR,
        "meets_goal": rate >= GOAL_REALTIME_FACTOR,
        "sim_s": sim_s,
        "wall_s": wall_ns * 1e-9,
        "simulator_wall_s": sim_ns * 1e-9,
        "host_wall_s": host_ns * 1e-9,
        "physics_share": timing.physics_ns / sim_ns,
        "devices_share": devices_ns / sim_ns,
        "can_share": timing.sensors_ns / sim_ns,
        "other_share": (sim_ns - parts_ns) / sim_ns,
        "physics_us_per_step": timing.physics_ns / timing.steps / 1e3,
        "devices_us_per_step": devices_ns / timing.steps / 1e3,
        "can_us_per_step": timing.sensors_ns / timing.steps / 1e3,
        "bus_instructions_us_per_cycle": bus_ns / cycles / 1e3,
        "plant_only_realtime_factor": baseline,
        "realtime_factor_ratio_to_plant_only": rate / baseline,
        "cycles": cycles,
        "motors": sum(len(chain.ids) for chain in master.chains),
        "fresh_replies_fraction": fresh / (cycles * sum(len(c.ids) for c in master.chains)),
        "can_frames_received": frames,
        "terrain": terrain,
        "seed": seed,
        "pelvis_height_start_m": z_start,
        "pelvis_height_end_m": z_end,
        "fell": z_end < FELL_BELOW_M,
    }
