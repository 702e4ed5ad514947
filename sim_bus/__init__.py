"""Everything that stands in for hardware.

Emulated DYNAMIXEL PRO motors on a virtual RS-485 multi-drop bus, emulated IMU and ankle
force/torque sensors on a virtual CAN bus, and the PyBullet plant behind them. Never imported by
``firmware_py``.
"""

from sim_bus.errors import SimBusError

__all__ = ["SimBusError"]
