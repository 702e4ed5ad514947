"""A controller model that matches the PyBullet plant's approximation of the rotor inertia.

The firmware's :class:`~firmware_py.model.RobotModel` puts the reflected rotor inertia
``N^2 J_rotor`` where the real robot has it, on each joint's diagonal (pinocchio's armature).
The plant cannot: it lumps the same inertia into the driven link about the joint axis
(:mod:`sim_bus.plant.body`), so in the plant a swinging leg also pushes its rotor inertia against
the trunk, and the trunk's own pitch inertia is larger. Against the plant, the harness gives
the controller the plant's model instead: no armature, and ``N^2 J_rotor`` added to each driven
body's rotational inertia about its joint axis. (A rotor geared to each joint in the plant would
make the firmware's default model the right one; see the report.)
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from firmware_py.model import RobotModel
from protocol.robot import RobotDescription


def plant_matched_model(description: RobotDescription) -> RobotModel:
    """A :class:`RobotModel` with the plant's lumped reflected inertia (see module docstring)."""
    model = RobotModel(description, include_armature=False)
    pm = model.model
    for joint in description.actuated_joints:
        assert joint.motor is not None
        joint_id = pm.getJointId(joint.name)
        axis = np.asarray(joint.axis, dtype=float)
        inertia = pm.inertias[joint_id]
        rotational = inertia.inertia.copy()
        rotational += joint.motor.model.reflected_inertia_kgm2 * np.outer(axis, axis)
        pm.inertias[joint_id] = pin.Inertia(inertia.mass, inertia.lever, rotational)
    model.data = pm.createData()
    return model
