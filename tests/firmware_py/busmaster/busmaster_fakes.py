"""Emulated chains for the bus master tests: the robot description's motors on sim_bus.dxl.

Every motor of the description becomes a :class:`sim_bus.dxl.Device` (its own joint model,
seeded) on the chain the description names, reached through an in-process, virtually timed
:class:`sim_bus.dxl.InProcessTransport`. ``models`` replaces a motor's model by ID (a wrong
motor at start-up).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from protocol.robot import RobotDescription, load_robot_description
from sim_bus.dxl import Chain, Device, FaultInjector, InProcessTransport

DT_S = 0.005


class HeldJoint:
    """A joint held where the test puts it (motor side: angle [rad], rate [rad/s])."""

    def __init__(self) -> None:
        self.angle_rad = 0.0
        self.rate_rad_s = 0.0
        self.torque_nm = 0.0

    def apply_torque(self, torque_nm: float) -> None:
        self.torque_nm = torque_nm

    def position(self) -> float:
        return self.angle_rad

    def velocity(self) -> float:
        return self.rate_rad_s


class EmulatedRobot:
    """Chains and transports for ``description`` (Strider's by default); with ``held`` every
    motor drives a :class:`HeldJoint` (``joints[ID]``) instead of its own joint model."""

    def __init__(
        self,
        description: RobotDescription | None = None,
        *,
        seed: int = 0,
        models: Mapping[int, str] | None = None,
        baud_bps: int = 1_000_000,
        held: bool = False,
    ) -> None:
        self.description = description or load_robot_description()
        models = dict(models or {})
        self.chains: dict[str, Chain] = {}
        self.joints: dict[int, HeldJoint] = {}
        for k, name in enumerate(self.description.chains):
            faults = FaultInjector(np.random.default_rng([seed, k, 1000]))
            self.chains[name] = Chain(baud_bps=baud_bps, faults=faults, name=name)
        for joint in self.description.actuated_joints:
            motor = joint.motor
            assert motor is not None
            model = models.get(motor.dxl_id, motor.model.name)
            rng = np.random.default_rng([seed, motor.dxl_id])
            joint_model = self.joints.setdefault(motor.dxl_id, HeldJoint()) if held else None
            device = Device(model, motor.dxl_id, rng=rng, baud_bps=baud_bps, joint=joint_model)
            self.chains[motor.chain].add(device)
        self.transports = [InProcessTransport(c) for c in self.chains.values()]

    def device(self, dxl_id: int) -> Device:
        for chain in self.chains.values():
            if dxl_id in chain.ids():
                return chain.device(dxl_id)
        raise KeyError(dxl_id)

    def chain_of(self, dxl_id: int) -> Chain:
        return next(c for c in self.chains.values() if dxl_id in c.ids())

    def advance(self, dt_s: float = DT_S) -> None:
        """The motors' loops and the virtual wires move on by ``dt_s`` [s]."""
        for chain, transport in zip(self.chains.values(), self.transports, strict=True):
            chain.advance(dt_s)
            transport.advance(dt_s)

    def torque_enabled(self) -> dict[int, bool]:
        return {d.dxl_id: d.torque_on for c in self.chains.values() for d in c.devices}
