"""The preallocated state the cycle's stages share, in SI units.

Every stage writes into these arrays in place (``out=``, ``np.copyto``, ``arr[i] = x``); none is
ever replaced after construction, so a stage may keep a reference to an array it uses.
``RobotState.create(joint_count, chain_count)`` builds all of it once, before the loop.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from protocol.telemetry.codes import CommandMode, SupportPhase


def _zeros(n: int, dtype: type = np.float64) -> np.ndarray:
    return np.zeros(n, dtype=dtype)


@dataclass(eq=False)
class JointState:
    """Per-joint measurements, written by the bus master each cycle.

    ``missing[i]`` is 1 when motor ``i`` gave no valid status this cycle (its other entries then
    keep their last values); ``error_flags[i]`` is the motor's hardware error status byte.
    """

    motor_id: np.ndarray  # uint8 DYNAMIXEL ID of each joint's motor
    position_rad: np.ndarray
    velocity_rad_s: np.ndarray
    current_a: np.ndarray
    temperature_degc: np.ndarray
    error_flags: np.ndarray  # uint8
    missing: np.ndarray  # uint8, 0 or 1

    @classmethod
    def create(cls, joint_count: int, motor_ids: np.ndarray | None = None) -> JointState:
        """Zeroed state; motor IDs 1..n unless given."""
        ids = np.arange(1, joint_count + 1) if motor_ids is None else motor_ids
        return cls(
            motor_id=np.asarray(ids, dtype=np.uint8).copy(),
            position_rad=_zeros(joint_count),
            velocity_rad_s=_zeros(joint_count),
            current_a=_zeros(joint_count),
            temperature_degc=_zeros(joint_count),
            error_flags=_zeros(joint_count, np.uint8),
            missing=_zeros(joint_count, np.uint8),
        )


@dataclass(eq=False)
class ChainStatus:
    """Per RS-485 chain: last round trip [ns] and counters since start."""

    round_trip_ns: np.ndarray  # int64
    errors: np.ndarray  # uint32, malformed or CRC-failed status packets
    timeouts: np.ndarray  # uint32
    alerts: np.ndarray  # uint32, status packets with the alert bit

    @classmethod
    def create(cls, chain_count: int) -> ChainStatus:
        return cls(
            _zeros(chain_count, np.int64),
            _zeros(chain_count, np.uint32),
            _zeros(chain_count, np.uint32),
            _zeros(chain_count, np.uint32),
        )


@dataclass(eq=False)
class ImuState:
    """The IMU: angular velocity and specific force in the IMU frame, orientation in world."""

    gyro_rad_s: np.ndarray = field(default_factory=lambda: _zeros(3))
    accel_m_s2: np.ndarray = field(default_factory=lambda: _zeros(3))
    quaternion_wxyz: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    last_update_cycle: int = -1  # cycle of the last fresh frame (-1: never)


@dataclass(eq=False)
class ForceTorqueState:
    """One ankle force/torque sensor, in its sensor frame."""

    force_n: np.ndarray = field(default_factory=lambda: _zeros(3))
    torque_nm: np.ndarray = field(default_factory=lambda: _zeros(3))
    last_update_cycle: int = -1


@dataclass(eq=False)
class SensorState:
    """What the sensor reader drains from the CAN bus."""

    imu: ImuState = field(default_factory=ImuState)
    ft_left: ForceTorqueState = field(default_factory=ForceTorqueState)
    ft_right: ForceTorqueState = field(default_factory=ForceTorqueState)


@dataclass(eq=False)
class EstimateState:
    """The estimator's output (world frame, horizontal x y unless 3 entries)."""

    com_position_in_world_m: np.ndarray = field(default_factory=lambda: _zeros(3))
    com_velocity_in_world_m_s: np.ndarray = field(default_factory=lambda: _zeros(3))
    dcm_in_world_m: np.ndarray = field(default_factory=lambda: _zeros(2))
    cop_measured_in_world_m: np.ndarray = field(default_factory=lambda: _zeros(2))
    cop_left_in_world_m: np.ndarray = field(default_factory=lambda: _zeros(2))
    cop_right_in_world_m: np.ndarray = field(default_factory=lambda: _zeros(2))
    push_count: int = 0
    push_last_size_m: float = 0.0  # DCM error magnitude at the last detected push
    push_last_time_ns: int = 0
    replan_requested: bool = False  # set on a detected push: the executive plans this cycle


@dataclass(eq=False)
class PlanState:
    """The planner's output, held between 10 Hz updates."""

    dcm_desired_in_world_m: np.ndarray = field(default_factory=lambda: _zeros(2))
    cop_desired_in_world_m: np.ndarray = field(default_factory=lambda: _zeros(2))
    next_foothold_in_world_m: np.ndarray = field(default_factory=lambda: _zeros(2))
    step_index: int = 0
    support_phase: SupportPhase = SupportPhase.DOUBLE
    remaining_step_time_s: float = 0.0
    step_timing_optimised: bool = False


@dataclass(eq=False)
class JointCommand:
    """What the bus master sends this cycle: a mode and one goal current per joint [A]."""

    goal_current_a: np.ndarray
    mode: CommandMode = CommandMode.TORQUE_OFF

    @classmethod
    def create(cls, joint_count: int) -> JointCommand:
        return cls(_zeros(joint_count))


@dataclass(eq=False)
class RobotState:
    """Everything one cycle reads and writes; ``cycle`` and ``time_ns`` come from the Clock."""

    joints: JointState
    chains: ChainStatus
    sensors: SensorState
    estimate: EstimateState
    plan: PlanState
    cycle: int = 0
    time_ns: int = 0

    @classmethod
    def create(
        cls, joint_count: int = 20, chain_count: int = 3, motor_ids: np.ndarray | None = None
    ) -> RobotState:
        """All state for ``joint_count`` joints on ``chain_count`` chains, zeroed."""
        return cls(
            JointState.create(joint_count, motor_ids),
            ChainStatus.create(chain_count),
            SensorState(),
            EstimateState(),
            PlanState(),
        )

    @property
    def joint_count(self) -> int:
        return int(self.joints.position_rad.shape[0])

    @property
    def chain_count(self) -> int:
        return int(self.chains.round_trip_ns.shape[0])
