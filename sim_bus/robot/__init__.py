"""The whole simulated robot: the PyBullet plant behind emulated motor chains and CAN sensors.

* :mod:`~sim_bus.robot.sim` — :class:`RobotSim`, lockstep: ``transports`` (one in-process
  :class:`protocol.transport.Transport` per chain), ``can_channel`` (python-can ``virtual``),
  ``advance(dt_ns)`` in 1 ms sub-steps;
* :mod:`~sim_bus.robot.config` — :class:`RobotSimConfig` (baud rates, noise, terrain, harness);
* :mod:`~sim_bus.robot.assembly`, :mod:`~sim_bus.robot.adapters` — chains of devices built
  from the robot description, motor/joint mapping, plant truth for the sensor nodes;
* :mod:`~sim_bus.robot.harness` — the pelvis held until the legs have torque;
* :mod:`~sim_bus.robot.server` — the robot served in real time on ptys / TCP and an SLCAN pty.
"""

from sim_bus.robot.config import RobotSimConfig
from sim_bus.robot.errors import RobotSimError
from sim_bus.robot.sim import RobotSim, StepTiming

__all__ = ["RobotSim", "RobotSimConfig", "RobotSimError", "StepTiming"]
