"""Rigid-body kinematics and dynamics of the robot for the controller (pinocchio).

:class:`RobotModel` loads the URDF generated from the robot description (the same one the
plant uses) with a free-flyer pelvis, and gives frame poses and Jacobians, the whole-body CoM
and its Jacobian, inverse dynamics, gravity torques and the mass matrix. Conventions (world
x forward, y left, z up; quaternions x, y, z, w; base velocity in pelvis axes) are documented in
:mod:`firmware_py.model.robot_model` and :mod:`firmware_py.model.indexing`.
"""

from firmware_py.model.indexing import JointIndexMap, base_into_q, base_twist_into_v
from firmware_py.model.robot_model import RobotModel

__all__ = ["JointIndexMap", "RobotModel", "base_into_q", "base_twist_into_v"]
