"""Configuration of the PyBullet plant (frozen, SI defaults)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PlantConfig:
    """How the plant simulates the robot.

    - ``time_step_s``: Bullet's fixed step; the plant advances only when told (lockstep).
    - ``lateral_friction``: Coulomb friction coefficient of every robot link and of the ground
      and bricks (Bullet multiplies the two: 0.95 x 0.95 ~ 0.9, a rubber sole on wood or
      concrete). ``spinning_friction`` / ``rolling_friction`` are 0: a flat box sole touches
      at its corners, so yaw friction comes from the lateral friction at separate points.
    - ``contact_force_threshold_n``: a foot is "in contact" when the normal force on it is
      above this.
    - ``coulomb_velocity_scale_rad_s``: Coulomb joint friction is -F_c tanh(qdot / scale),
      a smooth sign so that explicit 1 kHz integration does not chatter (near zero speed it
      acts as damping F_c / scale; no static friction is modelled).
    - ``reflected_inertia`` / ``joint_friction``: model the gearbox's reflected rotor inertia
      and the joint friction (both from the robot description); off only for experiments.
    - ``rotor_momentum_correction``: cancel the lumped rotor inertia's fake whole-body angular
      momentum with a torque on the pelvis (:mod:`.rotor`); the joints keep their reflected
      inertia, as in the firmware's armature model. Off by default: the walking controller
      is tuned on the lumped plant (DEVELOPING.md, "Diagnosing the whole-stack walk").
    - ``spawn_clearance_m``: the soles start this far above the support surface.
    - ``initial_joint_noise_rad``: standard deviation of noise on the standing posture at
      spawn, drawn from the plant's seeded numpy Generator (0: none).
    """

    time_step_s: float = 0.001
    gravity_m_s2: float = 9.81
    lateral_friction: float = 0.95
    spinning_friction: float = 0.0
    rolling_friction: float = 0.0
    restitution: float = 0.0
    solver_iterations: int = 50
    contact_force_threshold_n: float = 1.0
    coulomb_velocity_scale_rad_s: float = 0.01
    reflected_inertia: bool = True
    joint_friction: bool = True
    rotor_momentum_correction: bool = False
    spawn_clearance_m: float = 0.0002
    initial_joint_noise_rad: float = 0.0
    seed: int = 0
