"""The PyBullet plant: Strider's body, the ground or bricks, pushes, ground-truth sensing.

:class:`Plant` steps PyBullet (DIRECT, 1 kHz, lockstep) with torque-driven joints exposed as
:class:`sim_bus.joint.Joint` objects; terrain helpers make the paper's brick layout.
"""

from sim_bus.plant.config import PlantConfig
from sim_bus.plant.joints import PlantJoint
from sim_bus.plant.plant import Plant, Push
from sim_bus.plant.sensing import ContactPoint, ImuReading
from sim_bus.plant.terrain import (
    Brick,
    Terrain,
    brick_terrain,
    flat_ground,
    paper_footholds,
)

__all__ = [
    "Brick",
    "ContactPoint",
    "ImuReading",
    "Plant",
    "PlantConfig",
    "PlantJoint",
    "Push",
    "Terrain",
    "brick_terrain",
    "flat_ground",
    "paper_footholds",
]
