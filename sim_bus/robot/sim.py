"""The whole robot in lockstep: PyBullet plant, three emulated motor chains, CAN sensor nodes.

A bus master sees only bytes and frames, exactly as on the real robot::

    from sim_bus.robot import RobotSim, RobotSimConfig
    with RobotSim(config=RobotSimConfig(), seed=0) as sim:
        wire = sim.transports["right_leg"]       # protocol.transport.Transport, in-process
        can_bus = can.Bus(interface="virtual", channel=sim.can_channel)
        ...                                      # write instructions, read replies
        sim.advance(5_000_000)                   # 5 ms: devices, physics, sensors at 1 kHz

:meth:`RobotSim.advance` runs whole 1 ms sub-steps (a remainder is carried to the next call).
Each sub-step: every motor runs its 1 kHz loop on the joint state now (its current becomes the
joint torque), the plant steps 1 ms, the sensor nodes sample the new state and send what is due
(500 Hz by default: the IMU's 3 frames and each F/T's 2 frames on every even millisecond).
Instructions written to a transport between two calls execute at once, against the state at
that simulated instant. After each call the transports' virtual wire clocks are moved up to
the simulated time (never back: a bus master that used more wire time than the cycle had
stays ahead, as an overrunning one would).

The harness (:mod:`sim_bus.robot.harness`, ``RobotSimConfig.hold_base``) is checked at the
start of each call: with ``"until_torque"`` it lets go once every leg motor has torque on.
``timing`` accumulates the wall time of the three parts (for ``strider bench plant``).
"""

from __future__ import annotations

import dataclasses
import time

import can

from protocol.robot import RobotDescription, load_robot_description
from sim_bus.dxl import Chain, Device, InProcessTransport
from sim_bus.plant import Plant, Terrain, brick_terrain, flat_ground, paper_footholds
from sim_bus.robot.adapters import MotorJoint
from sim_bus.robot.assembly import build_motor_chains, build_sensor_suite, leg_devices
from sim_bus.robot.config import STEP_NS, RobotSimConfig
from sim_bus.robot.errors import RobotSimError
from sim_bus.robot.harness import Harness
from sim_bus.sensors import SensorSuite, new_virtual_channel

STEP_S = STEP_NS * 1e-9


@dataclasses.dataclass
class StepTiming:
    """Wall time [ns] spent in each part of the sub-steps run so far, and their count."""

    devices_ns: int = 0
    physics_ns: int = 0
    sensors_ns: int = 0
    steps: int = 0


def terrain_for(config: RobotSimConfig) -> Terrain:
    """Flat ground or the paper's bricks, as ``config.terrain`` says."""
    return brick_terrain(paper_footholds()) if config.terrain == "bricks" else flat_ground()


class RobotSim:
    """The simulated robot (see the module docstring).

    ``description``: the robot description (default: the checked-in Strider); ``terrain``
    overrides ``config.terrain``; ``seed`` fixes every random draw (plant, motors, sensors,
    faults). ``can_bus``: send the sensor frames on this bus (e.g. an SLCAN pty server)
    instead of a new python-can ``virtual`` channel; ``can_channel`` then is its
    ``channel_info``.
    """

    def __init__(
        self,
        description: RobotDescription | None = None,
        terrain: Terrain | None = None,
        config: RobotSimConfig | None = None,
        seed: int = 0,
        *,
        can_bus: can.BusABC | None = None,
    ) -> None:
        self.config = config if config is not None else RobotSimConfig()
        self.description = description if description is not None else load_robot_description()
        self.seed = seed
        plant_config = dataclasses.replace(
            self.config.plant,
            seed=seed,
            initial_joint_noise_rad=self.config.initial_joint_noise_rad,
        )
        terrain = terrain if terrain is not None else terrain_for(self.config)
        self.plant = Plant(self.description, plant_config, terrain)
        self._own_bus: can.BusABC | None = None
        self._closed = False
        try:
            self._build(can_bus)
        except BaseException:
            self.close()
            raise

    def _build(self, can_bus: can.BusABC | None) -> None:
        config, description = self.config, self.description
        chains, motor_joints = build_motor_chains(description, self.plant, config, self.seed)
        self.chains: dict[str, Chain] = chains
        self.motor_joints: dict[str, MotorJoint] = motor_joints
        self.transports: dict[str, InProcessTransport] = {
            name: InProcessTransport(chain) for name, chain in chains.items()
        }
        self.devices: dict[str, Device] = {}
        for joint in description.actuated_joints:
            assert joint.motor is not None
            self.devices[joint.name] = chains[joint.motor.chain].device(joint.motor.dxl_id)
        if can_bus is None:
            self.can_channel = new_virtual_channel("strider-robot")
            can_bus = self._own_bus = can.Bus(
                interface="virtual", channel=self.can_channel, receive_own_messages=False
            )
        else:
            self.can_channel = str(can_bus.channel_info)
        self.sensors: SensorSuite = build_sensor_suite(
            description, self.plant, can_bus, config, self.seed
        )
        self._chain_list = list(chains.values())
        self._legs = leg_devices(description, chains)
        self.harness = Harness(self.plant) if config.hold_base != "never" else None
        self.timing = StepTiming()
        self.step_count = 0
        self._pending_ns = 0

    # --- time ---------------------------------------------------------------------------
    @property
    def time_ns(self) -> int:
        """Simulated time [ns] (whole sub-steps run)."""
        return self.step_count * STEP_NS

    @property
    def time_s(self) -> float:
        """Simulated time [s]."""
        return self.step_count * STEP_S

    @property
    def base_held(self) -> bool:
        """Whether the harness still pins the pelvis."""
        return self.harness is not None and self.harness.holding

    def release_base(self) -> None:
        """Let go of the pelvis now, whatever ``hold_base`` says."""
        if self.harness is not None:
            self.harness.release()

    def advance(self, dt_ns: int) -> None:
        """Run ``dt_ns`` [ns] of simulated time in 1 ms sub-steps (see the module docstring)."""
        if self._closed:
            raise RobotSimError("advance on a closed RobotSim")
        if dt_ns < 0:
            raise RobotSimError(f"advance({dt_ns}): time runs forward only")
        steps, self._pending_ns = divmod(self._pending_ns + int(dt_ns), STEP_NS)
        if self._release_pending() and all(device.torque_on for device in self._legs):
            self.release_base()
        for _ in range(steps):
            self.step()
        now_s = self.time_s
        for transport in self.transports.values():
            if transport.now_s < now_s:
                transport.advance(now_s - transport.now_s)

    def _release_pending(self) -> bool:
        return self.config.hold_base == "until_torque" and self.base_held

    def step(self) -> None:
        """One 1 ms sub-step: motors, physics, sensors (no harness check, no wire clocks)."""
        clock = time.perf_counter_ns
        timing = self.timing
        t0 = clock()
        for chain in self._chain_list:
            chain.advance(STEP_S)
        t1 = clock()
        self.plant.step()
        t2 = clock()
        self.step_count += 1
        self.sensors.tick(self.step_count)
        t3 = clock()
        timing.devices_ns += t1 - t0
        timing.physics_ns += t2 - t1
        timing.sensors_ns += t3 - t2
        timing.steps += 1

    # --- lifecycle ------------------------------------------------------------------------
    def close(self) -> None:
        """Close the transports, the sensors' own bus and the plant (idempotent)."""
        if self._closed:
            return
        self._closed = True
        for transport in getattr(self, "transports", {}).values():
            transport.close()
        if self._own_bus is not None:
            self._own_bus.shutdown()
            self._own_bus = None
        self.plant.close()

    def __enter__(self) -> RobotSim:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
