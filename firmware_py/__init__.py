"""The controller as it runs on the robot's computer.

A deterministic 200 Hz cyclic runtime, allocation-free in steady state. It owns no physics and
never imports PyBullet or ``sim_bus``: it sees the robot only through a byte ``Transport``, a
python-can bus and a ``Clock``.
"""

from firmware_py.errors import FirmwareError

__all__ = ["FirmwareError"]
