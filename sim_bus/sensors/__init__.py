"""Emulated CAN sensors: the pelvis IMU and the two ankle F/T sensors, and their buses.

- :mod:`~sim_bus.sensors.truth`: what the plant must provide (:class:`ImuTruth`,
  :class:`WrenchSource`) and still-standing stand-ins;
- :mod:`~sim_bus.sensors.nodes`: :class:`ImuNode`, :class:`FtNode` (rate as a decimation of
  the 1 kHz physics tick, seeded noise and bias, frames of :mod:`protocol.can`);
- :mod:`~sim_bus.sensors.suite`: :class:`SensorSuite`, all three on one bus, one seed;
- :mod:`~sim_bus.sensors.faults`: :class:`FaultInjector` (drop, corrupt a byte, freeze);
- :mod:`~sim_bus.sensors.slcan_server`: :class:`SlcanPtyServer`, the bus across processes.

In-process, the nodes send on ``can.Bus(interface="virtual", channel=new_virtual_channel())``.
"""

from sim_bus.sensors.errors import SensorSimError
from sim_bus.sensors.faults import FaultConfig, FaultInjector
from sim_bus.sensors.nodes import PHYSICS_RATE_HZ, FrameTap, FtNode, ImuNode, NodeTiming, SensorNode
from sim_bus.sensors.noise import FtNoise, ImuNoise
from sim_bus.sensors.slcan_server import SlcanPtyServer
from sim_bus.sensors.suite import SensorSuite, SensorSuiteConfig, new_virtual_channel
from sim_bus.sensors.truth import ConstantWrench, ImuTruth, StillImu, WrenchSource

__all__ = [
    "PHYSICS_RATE_HZ",
    "ConstantWrench",
    "FaultConfig",
    "FaultInjector",
    "FrameTap",
    "FtNode",
    "FtNoise",
    "ImuNode",
    "ImuNoise",
    "ImuTruth",
    "NodeTiming",
    "SensorNode",
    "SensorSimError",
    "SensorSuite",
    "SensorSuiteConfig",
    "SlcanPtyServer",
    "StillImu",
    "WrenchSource",
    "new_virtual_channel",
]
