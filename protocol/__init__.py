"""Wire formats and interface contracts, no I/O.

DYNAMIXEL Protocol 2.0 packets (``protocol.dxl``), per-model control tables as data
(``protocol.tables``), CAN sensor frame layouts, the telemetry schema and the robot description
shared by the firmware and the simulator. Nothing here opens a port or reads a clock.
"""

from protocol.errors import ProtocolError

__all__ = ["ProtocolError"]
