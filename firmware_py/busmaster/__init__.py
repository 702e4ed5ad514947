"""The bus master: the robot's DYNAMIXEL chains in the 200 Hz cycle, start-up and shutdown.

* :class:`DxlBusMaster` (:mod:`~firmware_py.busmaster.master`) — the runtime's ``BusMaster``:
  per chain one Sync Read of position/velocity/current and one Sync Write of goal currents per
  cycle, decoded to SI with each joint's direction and zero offset; start-up that refuses with
  every mismatch (:class:`StartupError`); a confirmed torque-off shutdown.
* :class:`BusMasterConfig` (:mod:`~firmware_py.busmaster.config`) — SI defaults.
* :mod:`~firmware_py.busmaster.layout` — motors per chain from the robot description;
  :mod:`~firmware_py.busmaster.chain` — one chain's allocation-free cycle;
  :mod:`~firmware_py.busmaster.startup` — ping, verify, configure, read back.
"""

from firmware_py.busmaster.chain import ALERT_UNREAD, ChainMaster
from firmware_py.busmaster.config import BusMasterConfig
from firmware_py.busmaster.errors import (
    BusMasterConfigError,
    BusMasterError,
    MotorProblem,
    StartupError,
)
from firmware_py.busmaster.layout import ChainLayout, MotorEntry, chain_layouts
from firmware_py.busmaster.master import DxlBusMaster, StartupReport

__all__ = [
    "ALERT_UNREAD",
    "BusMasterConfig",
    "BusMasterConfigError",
    "BusMasterError",
    "ChainLayout",
    "ChainMaster",
    "DxlBusMaster",
    "MotorEntry",
    "MotorProblem",
    "StartupError",
    "StartupReport",
    "chain_layouts",
]
