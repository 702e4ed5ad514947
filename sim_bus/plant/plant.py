"""The PyBullet plant: the robot on flat ground or bricks, stepped in lockstep at 1 kHz.

PyBullet in DIRECT mode, one physics step per :meth:`Plant.step` (never in real time).
Joints are torque-driven through :attr:`Plant.joints` (:class:`sim_bus.joint.Joint`), with
friction and reflected rotor inertia from the robot description (see :mod:`.joints`,
:mod:`.body`). External pushes are re-applied every step and recorded. Ground truth: base
pose and twist, whole-body CoM, contacts and centre of pressure, ankle F/T wrenches, IMU.
Anything random draws from the numpy Generator seeded by ``reset(seed)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from protocol.robot import RobotDescription, load_robot_description, urdf_from_description
from sim_bus.errors import SimBusError
from sim_bus.plant.body import BASE, RobotBody, whole_body_com
from sim_bus.plant.config import PlantConfig
from sim_bus.plant.joints import JointArrays, PlantJoint
from sim_bus.plant.rotor import RotorMomentumCorrection
from sim_bus.plant.sensing import (
    ContactPoint,
    ImuDifferentiator,
    ImuReading,
    center_of_pressure,
    contact_points,
    foot_on_leg_wrench_floats,
)
from sim_bus.plant.stdio import c_stdout_silenced
from sim_bus.plant.terrain import Terrain, flat_ground
from sim_bus.plant.world import (
    build_terrain,
    configure_physics,
    spawn_standing,
    standing_joint_positions,
)

Vector3 = tuple[float, float, float]


@dataclass(frozen=True)
class Push:
    """An external force [N], world axes, on ``link``'s CoM, applied for whole physics steps
    ``start_step`` <= k < ``end_step`` (from ``start_s`` for ``applied_duration_s``)."""

    link: str
    force_in_world_n: Vector3
    start_s: float
    applied_duration_s: float
    start_step: int
    end_step: int

    @property
    def impulse_in_world_n_s(self) -> np.ndarray:
        """Force times the applied duration [N s]."""
        return np.asarray(self.force_in_world_n) * self.applied_duration_s


class Plant:
    """The simulated robot. Create, then ``step()``; ``reset(seed)`` starts over.

    ``joints`` are the actuated joints in Strider's joint order; ``rng`` is the numpy
    Generator seeded at the last reset; ``body`` is the PyBullet multibody (names, indices)
    and ``terrain_body_ids`` the ground (first) and the bricks.
    """

    def __init__(
        self,
        description: RobotDescription | None = None,
        config: PlantConfig | None = None,
        terrain: Terrain | None = None,
    ) -> None:
        self.description = description if description is not None else load_robot_description()
        self.config = config if config is not None else PlantConfig()
        self.terrain = terrain if terrain is not None else flat_ground()
        self._urdf_text = urdf_from_description(self.description)
        with c_stdout_silenced():  # the connect's "argv[0]=" line
            self.client = BulletClient(connection_mode=pybullet.DIRECT)
        self.joint_arrays = JointArrays(self.description.joint_names)
        for i, joint in enumerate(self.description.actuated_joints):
            assert joint.motor is not None
            if self.config.joint_friction:
                model = joint.motor.model
                self.joint_arrays.viscous_nms_per_rad[i] = model.viscous_friction_nms_per_rad
                self.joint_arrays.coulomb_nm[i] = model.coulomb_friction_nm
        self.joints = tuple(
            PlantJoint(self.joint_arrays, i) for i in range(len(self.description.joint_names))
        )
        self._joint_by_name = {joint.name: joint for joint in self.joints}
        self._imu = ImuDifferentiator(self.config.gravity_m_s2, self.config.time_step_s)
        self.reset(self.config.seed)

    # Lifecycle ---------------------------------------------------------------------------

    def reset(self, seed: int | None = None) -> None:
        """Rebuild the world and stand the robot up again; time 0, no pushes, no torques."""
        self.rng = np.random.default_rng(self.config.seed if seed is None else seed)
        client = self.client
        client.resetSimulation()
        configure_physics(client, self.config)
        self.terrain_body_ids = build_terrain(client, self.terrain, self.config)
        self.body = RobotBody(client, self.description, self._urdf_text, self.config)
        self._link_names = {index: name for name, index in self.body.link_index.items()}
        self._foot_links = {foot.side: foot.link for foot in self.description.feet}
        self._imu_index = self.body.link_index[self.description.imu.frame]
        self._ft_joints: dict[str, tuple[int, tuple[float, ...]]] = {}
        for foot in self.description.feet:
            sensor = self.description.ft_sensor(foot.ft_sensor)
            child = self.body.link_index[sensor.frame]
            com = tuple(self.body.local_inertial_pos[child + 1])
            self._ft_joints[foot.side] = (self.body.joint_index[sensor.joint], com)
        positions = standing_joint_positions(self.description, self.config, self.rng)
        spawn_standing(self.body, self.terrain, self.config, positions)
        self._rotor = (RotorMomentumCorrection(self.body, self.description,
                                               self.config.time_step_s)
                       if self.config.rotor_momentum_correction and self.config.reflected_inertia
                       else None)
        self.joint_arrays.torque_command_nm[:] = 0.0
        self._pushes: list[Push] = []
        self._step_count = 0
        self._after_state_change()

    def close(self) -> None:
        """Disconnect from PyBullet (the plant is unusable afterwards)."""
        if self.client is not None:
            self.client.disconnect()
            self.client = None  # type: ignore[assignment]

    def __enter__(self) -> Plant:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def time_s(self) -> float:
        """Simulated time since the last reset [s]."""
        return self._step_count * self.config.time_step_s

    @property
    def step_count(self) -> int:
        """Physics steps since the last reset."""
        return self._step_count

    def joint(self, name: str) -> PlantJoint:
        """The actuated joint ``name``."""
        try:
            return self._joint_by_name[name]
        except KeyError:
            raise SimBusError(f"no actuated joint {name!r} in {self.description.name}") from None

    # Stepping ----------------------------------------------------------------------------

    @property
    def rotor_correction(self) -> RotorMomentumCorrection | None:
        """The rotor momentum correction (None unless ``rotor_momentum_correction``)."""
        return self._rotor

    def step(self) -> None:
        """Advance one physics step: joint torques (minus friction) and active pushes are
        applied for this step, then the joint state and the IMU are refreshed."""
        body = self.body
        body_id, client_id = body.body_id, body.client_id
        torques = self.joint_arrays.applied_torques(self.config.coulomb_velocity_scale_rad_s)
        pybullet.setJointMotorControlArray(
            body_id,
            body.actuated_indices,
            pybullet.TORQUE_CONTROL,
            forces=torques.tolist(),
            physicsClientId=client_id,
        )
        for push in self._pushes:
            if push.start_step <= self._step_count < push.end_step:
                index = body.link_index[push.link]
                self.client.applyExternalForce(
                    body_id,
                    index,
                    push.force_in_world_n,
                    body.link_com(index),
                    pybullet.WORLD_FRAME,
                )
        rotor = self._rotor
        if rotor is not None:
            rotor.apply()
        pybullet.stepSimulation(physicsClientId=client_id)
        if rotor is not None:
            rotor.update()
        self._step_count += 1
        self._read_joints()
        self._imu_state = body.frame_state_tuple(self._imu_index)
        self._imu.update(self._imu_state[2])

    def push(
        self,
        force_in_world_n: Vector3,
        duration_s: float,
        *,
        link: str | None = None,
        start_s: float | None = None,
    ) -> Push:
        """Schedule a force [N] (world axes) on ``link``'s CoM (default: the pelvis) for
        ``duration_s`` from ``start_s`` (default: the next step); returns its record."""
        link = self.description.root_link if link is None else link
        if link not in self.body.link_index:
            raise SimBusError(f"push: no link {link!r}")
        dt = self.config.time_step_s
        start_step = self._step_count if start_s is None else round(start_s / dt)
        if start_step < self._step_count:
            raise SimBusError(f"push: start {start_s} s is in the past (now {self.time_s} s)")
        steps = round(duration_s / dt)
        if steps <= 0:
            raise SimBusError(f"push: duration {duration_s} s is shorter than one step")
        force = (float(force_in_world_n[0]), float(force_in_world_n[1]), float(force_in_world_n[2]))
        record = Push(link, force, start_step * dt, steps * dt, start_step, start_step + steps)
        self._pushes.append(record)
        return record

    @property
    def pushes(self) -> tuple[Push, ...]:
        """Every push scheduled since the last reset, in order."""
        return tuple(self._pushes)

    def set_configuration(
        self,
        base_position_in_world_m: np.ndarray,
        base_quaternion_xyzw: np.ndarray,
        joint_positions_rad: np.ndarray,
        joint_velocities_rad_s: np.ndarray | None = None,
    ) -> None:
        """Teleport: pelvis link frame pose, joint angles (joint order), robot at rest
        unless joint velocities are given. Contacts are not resolved until the next step."""
        self.body.reset_base_link_pose(
            np.asarray(base_position_in_world_m), np.asarray(base_quaternion_xyzw)
        )
        self.client.resetBaseVelocity(self.body.body_id, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        velocities = (
            np.zeros(len(self.joints)) if joint_velocities_rad_s is None else joint_velocities_rad_s
        )
        for index, q, qd in zip(
            self.body.actuated_indices, joint_positions_rad, velocities, strict=True
        ):
            self.client.resetJointState(self.body.body_id, index, float(q), float(qd))
        self._after_state_change()

    def _after_state_change(self) -> None:
        if self._rotor is not None:
            self._rotor.restart()
        self._read_joints()
        self._imu_state = self.body.frame_state_tuple(self._imu_index)
        self._imu.reset(self._imu_state[2])

    def _read_joints(self) -> None:
        body = self.body
        states = pybullet.getJointStates(
            body.body_id, body.actuated_indices, physicsClientId=body.client_id
        )
        self.joint_arrays.position_rad[:] = [state[0] for state in states]
        self.joint_arrays.velocity_rad_s[:] = [state[1] for state in states]

    # Frames ------------------------------------------------------------------------------

    def link_pose_in_world(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """URDF frame of link or frame ``name``: origin [m] and quaternion (x, y, z, w)."""
        if name not in self.body.link_index:
            raise SimBusError(f"no link or frame {name!r}")
        origin, quaternion, _, _ = self.body.frame_state(self.body.link_index[name])
        return origin, quaternion

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Pelvis link frame: origin in world [m], quaternion pelvis -> world (x, y, z, w)."""
        return self.body.base_link_pose()

    def base_twist(self) -> tuple[np.ndarray, np.ndarray]:
        """Pelvis origin velocity [m/s] and angular velocity [rad/s], both in world axes."""
        _, _, velocity, omega = self.body.frame_state(BASE)
        return velocity, omega

    # Ground truth ------------------------------------------------------------------------

    def com_in_world(self) -> np.ndarray:
        """Whole-body centre of mass [m] (mass-weighted link CoMs)."""
        return whole_body_com(self.body)[0]

    def com_velocity_in_world(self) -> np.ndarray:
        """Whole-body CoM velocity [m/s] (total linear momentum / total mass)."""
        return whole_body_com(self.body)[1]

    def contacts(self) -> list[ContactPoint]:
        """Every contact between the robot and the ground or a brick, after the last step."""
        return contact_points(self.client.getContactPoints(), self.body.body_id, self._link_names)

    def foot_in_contact(self, side: str) -> bool:
        """Whether the normal force on the foot ``side`` exceeds the contact threshold."""
        link = self._foot_link(side)
        force = sum(p.normal_force_n for p in self.contacts() if p.link == link)
        return force > self.config.contact_force_threshold_n

    def contact_cop_in_world(self, side: str | None = None) -> np.ndarray | None:
        """Centre of pressure [m] of the contacts of one foot, or of both feet (None = both);
        None when there is no foot contact."""
        links = tuple(self._foot_links.values()) if side is None else (self._foot_link(side),)
        return center_of_pressure(self.contacts(), links)

    def ft_wrench(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """Ankle F/T of foot ``side``: force [N] and torque [N m] the foot exerts on the leg,
        at the sensor frame origin, in sensor axes (+z up the leg; standing: ~ +m g / 2)."""
        force, torque = self.ft_wrench_floats(side)
        return np.array(force), np.array(torque)

    def ft_wrench_floats(self, side: str) -> tuple[Vector3, Vector3]:
        """:meth:`ft_wrench` as tuples of floats (the sensor nodes' hot path)."""
        sensor = self._ft_joints.get(side)
        if sensor is None:
            self._foot_link(side)  # raises: no such foot
            raise SimBusError(f"foot {side!r} has no F/T sensor")
        joint, com = sensor
        body = self.body
        reading = pybullet.getJointState(body.body_id, joint, physicsClientId=body.client_id)[2]
        return foot_on_leg_wrench_floats(reading, com)

    def imu(self) -> ImuReading:
        """Ideal IMU: angular velocity and specific force in IMU axes, orientation (the IMU
        frame's state read at the last step, reset or teleport)."""
        _, quaternion, _, omega = self._imu_state
        return self._imu.reading(quaternion, omega)

    def imu_floats(self) -> tuple[Vector3, Vector3, tuple[float, ...]]:
        """:meth:`imu` as tuples: angular velocity, specific force, quaternion (x, y, z, w)."""
        _, quaternion, _, omega = self._imu_state
        gyro, force = self._imu.reading_floats(quaternion, omega)
        return gyro, force, tuple(quaternion)

    def _foot_link(self, side: str) -> str:
        if side not in self._foot_links:
            raise SimBusError(f"no foot {side!r} (feet: {sorted(self._foot_links)})")
        return self._foot_links[side]
