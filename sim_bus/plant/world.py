"""Building the PyBullet world: physics settings, ground, bricks, and the robot standing.

The robot is spawned in the description's standing posture (plus optional seeded noise) with
both soles level, their midpoint over the terrain's start point, just above the support
surface (the ground, or the first two bricks).
"""

from __future__ import annotations

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from protocol.robot import RobotDescription
from sim_bus.plant.body import RobotBody
from sim_bus.plant.config import PlantConfig
from sim_bus.plant.terrain import Terrain

IDENTITY_QUATERNION = (0.0, 0.0, 0.0, 1.0)


def configure_physics(client: BulletClient, config: PlantConfig) -> None:
    """Gravity, the fixed step (lockstep: no real-time stepping) and solver settings."""
    client.setGravity(0.0, 0.0, -config.gravity_m_s2)
    client.setPhysicsEngineParameter(
        fixedTimeStep=config.time_step_s,
        numSubSteps=0,
        numSolverIterations=config.solver_iterations,
        deterministicOverlappingPairs=1,
    )
    client.setRealTimeSimulation(0)


def build_terrain(client: BulletClient, terrain: Terrain, config: PlantConfig) -> list[int]:
    """Create the ground plane and the bricks; returns their body ids (ground first)."""
    plane = client.createCollisionShape(pybullet.GEOM_PLANE)
    ids = [client.createMultiBody(0.0, plane, basePosition=(0.0, 0.0, terrain.ground_height_m))]
    for brick in terrain.bricks:
        half = [0.5 * s for s in brick.size_m]
        shape = client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
        ids.append(client.createMultiBody(0.0, shape, basePosition=brick.center_in_world_m))
    for body in ids:
        client.changeDynamics(
            body,
            -1,
            lateralFriction=config.lateral_friction,
            spinningFriction=config.spinning_friction,
            rollingFriction=config.rolling_friction,
            restitution=config.restitution,
        )
    return ids


def standing_joint_positions(
    description: RobotDescription, config: PlantConfig, rng: np.random.Generator
) -> np.ndarray:
    """The standing posture [rad] (joint order), with seeded noise, inside the limits."""
    positions = np.array(description.standing_positions())
    if config.initial_joint_noise_rad > 0.0:
        positions += rng.normal(0.0, config.initial_joint_noise_rad, positions.shape)
    lower = np.array([j.limits.lower_rad for j in description.actuated_joints if j.limits])
    upper = np.array([j.limits.upper_rad for j in description.actuated_joints if j.limits])
    return np.clip(positions, lower, upper)


def spawn_standing(
    body: RobotBody, terrain: Terrain, config: PlantConfig, joint_positions: np.ndarray
) -> None:
    """Pose the robot at rest with its soles just above the start support surface."""
    client = body.client
    body.reset_base_link_pose(np.zeros(3), np.array(IDENTITY_QUATERNION))
    for index, angle in zip(body.actuated_indices, joint_positions, strict=True):
        client.resetJointState(body.body_id, index, float(angle), 0.0)
    soles = [body.link_index[foot.sole_frame] for foot in body.description.feet]
    sole_positions = np.array([body.frame_state(index)[0] for index in soles])
    midpoint = sole_positions.mean(axis=0)
    target = np.array(
        [
            terrain.start_midpoint_xy_m[0],
            terrain.start_midpoint_xy_m[1],
            terrain.start_support_height_m + config.spawn_clearance_m,
        ]
    )
    base = target - np.array([midpoint[0], midpoint[1], sole_positions[:, 2].min()])
    body.reset_base_link_pose(base, np.array(IDENTITY_QUATERNION))
    client.resetBaseVelocity(body.body_id, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
