"""The robot description: the single source of truth shared by the firmware and the simulator.

``load_robot_description()`` reads ``protocol/robot/data/strider.toml`` (or another file) into
frozen dataclasses (:mod:`protocol.robot.schema`); ``urdf_from_description()`` turns it into
URDF text for PyBullet and pinocchio. The checked-in ``data/strider.urdf`` is that text
(``strider urdf --check`` verifies it is current).
"""

from protocol.robot.loader import (
    DEFAULT_DESCRIPTION_PATH,
    load_robot_description,
    parse_robot_description,
)
from protocol.robot.schema import (
    KNOWN_MOTOR_MODELS,
    Foot,
    ForceTorqueSensor,
    Frame,
    Imu,
    Joint,
    Leg,
    Link,
    Motor,
    MotorModel,
    RobotDescription,
)
from protocol.robot.urdf import DEFAULT_URDF_PATH, urdf_from_description

__all__ = [
    "DEFAULT_DESCRIPTION_PATH",
    "DEFAULT_URDF_PATH",
    "KNOWN_MOTOR_MODELS",
    "Foot",
    "ForceTorqueSensor",
    "Frame",
    "Imu",
    "Joint",
    "Leg",
    "Link",
    "Motor",
    "MotorModel",
    "RobotDescription",
    "load_robot_description",
    "parse_robot_description",
    "urdf_from_description",
]
