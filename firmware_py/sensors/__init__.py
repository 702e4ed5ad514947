"""The firmware's CAN sensor reader: IMU and ankle F/T frames into preallocated state.

``CanSensorReader.open(parse_bus_spec("slcan:/dev/ttyACM0"))`` owns a python-can bus;
``reader.update(cycle)`` drains it each cycle into ``reader.state`` (values, per-frame
counters, staleness); ``reader.drain(robot_state, cycle)`` is the runtime's sensor stage.
Frame layouts are in :mod:`protocol.can`. Never imports ``sim_bus``; never reads a clock.
"""

from firmware_py.sensors.config import (
    CanBusConfig,
    ReaderConfig,
    SensorBusError,
    open_bus,
    parse_bus_spec,
)
from firmware_py.sensors.reader import CanSensorReader
from firmware_py.sensors.state import NEVER, CanSensorState

__all__ = [
    "NEVER",
    "CanBusConfig",
    "CanSensorReader",
    "CanSensorState",
    "ReaderConfig",
    "SensorBusError",
    "open_bus",
    "parse_bus_spec",
]
