"""A synthetic walk as telemetry records: a stand-in stream for the host tools.

Until the whole-robot walk publishes, the monitor, recorder, plots and their tests run on this
fake walk: footholds every ``step_length_m`` alternating right/left, each step a single support
(``single_support_s``) then a double support (``double_support_s``); CoM moving forward at
constant speed and swaying sideways as a sinusoid, the DCM following from it exactly
(``dcm = com + com_velocity / omega``), the CoP on the stance foot in single support and
blended to the next foothold in double support, joints moving as sinusoids around the
standing posture, one push detected at ``push_time_s``. Every record is a pure function of
``(config, cycle)``: the same seed and cycle give the same bytes.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from protocol.robot import load_robot_description
from protocol.telemetry import (
    NO_BIT,
    NO_MOTOR,
    CommandMode,
    RuntimeState,
    SafetyEvent,
    SupportPhase,
    TelemetryRecord,
    TelemetrySchema,
    TimeBase,
)

GRAVITY_M_S2 = 9.81
OVERHEATING_BIT = 2  # DYNAMIXEL hardware error status bit 2: overheating


@dataclass(frozen=True)
class SyntheticWalkConfig:
    """The fake walk: gait [m, s], robot mass [kg], faults to show, seed and time base."""

    step_length_m: float = 0.15
    step_width_m: float = 0.16
    single_support_s: float = 0.60
    double_support_s: float = 0.15
    com_height_m: float = 0.65
    sway_m: float = 0.03
    mass_kg: float = 45.0
    period_ns: int = 5_000_000
    push_time_s: float | None = 2.0
    push_size_m: float = 0.04
    missing_joints: tuple[int, ...] = ()
    hot_joints: tuple[int, ...] = ()
    seed: int = 0
    time_base: TimeBase = TimeBase.SIM
    start_time_ns: int = 0

    @property
    def step_s(self) -> float:
        """Duration of one step, single plus double support [s]."""
        return self.single_support_s + self.double_support_s


class SyntheticWalk:
    """Makes the record of any cycle of the fake walk, for ``schema``'s joint and chain counts."""

    def __init__(
        self, config: SyntheticWalkConfig | None = None, schema: TelemetrySchema | None = None
    ) -> None:
        self.config = config or SyntheticWalkConfig()
        self.schema = schema or TelemetrySchema()
        self._record = TelemetryRecord(self.schema, self.config.time_base)
        self._omega = math.sqrt(GRAVITY_M_S2 / self.config.com_height_m)
        description = load_robot_description()
        standing = description.standing_positions()
        n = self.schema.joint_count
        self._standing = np.array(standing) if len(standing) == n else np.zeros(n)
        self._joint_phase = np.arange(n) * 0.7
        # Legs (the first 12 joints in Strider's order) carry the robot; arms draw less current.
        self._current_amplitude_a = np.where(np.arange(n) < 12, 1.2, 0.4)

    def foothold(self, step: int) -> tuple[float, float]:
        """Foothold of step ``step`` (0 = the first stance foot, on the right) [m]."""
        c = self.config
        side = 1.0 if step % 2 else -1.0
        return (step * c.step_length_m, side * c.step_width_m / 2.0)

    def records(self, count: int, start: int = 0) -> Iterator[bytes]:
        """The records of cycles ``start .. start + count - 1``."""
        for cycle in range(start, start + count):
            yield self.record(cycle)

    def record(self, cycle: int) -> bytes:
        """The record bytes of cycle ``cycle``."""
        c = self.config
        v = self._record.views
        t = cycle * c.period_ns * 1e-9
        rng = np.random.default_rng((c.seed, cycle))
        v["cycle"][0] = cycle
        v["time_ns"][0] = c.start_time_ns + cycle * c.period_ns
        v["runtime_state"][0] = RuntimeState.WALK
        v["command_mode"][0] = CommandMode.CURRENT
        self._timing(v, cycle, rng)
        self._joints(v, t, rng)
        stance_share, left_stance = self._walk(v, t)
        self._sensors(v, t, stance_share, left_stance)
        v["safety_last_event"][0] = SafetyEvent.OPERATOR_WALK
        v["safety_fault_event"][0] = SafetyEvent.NONE
        v["safety_faulty_motor_id"][0] = NO_MOTOR
        v["safety_faulty_bit"][0] = NO_BIT
        return bytes(self._record.buffer)

    def _timing(self, v: dict[str, np.ndarray], cycle: int, rng: np.random.Generator) -> None:
        jitter = rng.integers(-20_000, 20_000, size=4)
        v["timing_period_ns"][0] = self.config.period_ns + jitter[0]
        v["timing_slack_ns"][0] = 3_600_000 + 10 * jitter[1]
        v["timing_lateness_ns"][0] = 40_000 + jitter[2]
        v["timing_compute_ns"][0] = 1_150_000 + 5 * jitter[3]
        v["timing_overruns"][0] = cycle // 20_000
        v["timing_skipped_cycles"][0] = cycle // 20_000
        chains = self.schema.chain_count
        v["chain_round_trip_ns"][:] = 380_000 + 30_000 * np.arange(chains)
        v["chain_round_trip_ns"][:] += rng.integers(0, 10_000, size=chains)
        v["chain_errors"][:] = 0
        v["chain_timeouts"][:] = 0
        v["chain_timeouts"][-1] = cycle // 5_000
        v["chain_alerts"][:] = 0

    def _joints(self, v: dict[str, np.ndarray], t: float, rng: np.random.Generator) -> None:
        c = self.config
        rate = 2.0 * math.pi / (2.0 * c.step_s)  # one full swing per stride (two steps) [rad/s]
        angle = rate * t + self._joint_phase
        v["joint_position_rad"][:] = self._standing + 0.05 * np.sin(angle)
        v["joint_velocity_rad_s"][:] = 0.05 * rate * np.cos(angle)
        current_a = self._current_amplitude_a * np.sin(angle + 0.3)
        v["joint_current_a"][:] = current_a + rng.normal(0.0, 0.02, angle.size)
        v["joint_goal_current_a"][:] = current_a
        v["joint_temperature_degc"][:] = 36.0 + 0.25 * np.arange(angle.size) + t / 600.0
        v["joint_error_flags"][:] = 0
        v["joint_missing"][:] = 0
        for j in c.hot_joints:
            v["joint_temperature_degc"][j] = 85.0
            v["joint_error_flags"][j] = 1 << OVERHEATING_BIT
        for j in c.missing_joints:
            v["joint_missing"][j] = 1

    def _walk(self, v: dict[str, np.ndarray], t: float) -> tuple[float, bool]:
        """Write gait, estimate and plan fields; the stance foot's load share and side."""
        c = self.config
        step_ns = round(c.step_s * 1e9)
        step, into_ns = divmod(round(t * 1e9), step_ns)  # integers: exact step boundaries
        into = into_ns * 1e-9
        single = into < c.single_support_s
        here, there = np.array(self.foothold(step)), np.array(self.foothold(step + 1))
        blend = 0.0 if single else (into - c.single_support_s) / c.double_support_s
        cop = (1.0 - blend) * here + blend * there
        speed = c.step_length_m / c.step_s
        sway = math.pi / c.step_s
        com = np.array([speed * t, -c.sway_m * math.sin(sway * t)])
        com_velocity = np.array([speed, -c.sway_m * sway * math.cos(sway * t)])
        dcm = com + com_velocity / self._omega
        if c.push_time_s is not None and t >= c.push_time_s:
            dcm[0] += c.push_size_m * math.exp(-(t - c.push_time_s) / 0.3)
            v["push_count"][0] = 1
            v["push_last_size_m"][0] = c.push_size_m
            v["push_last_time_ns"][0] = c.start_time_ns + round(c.push_time_s * 1e9)
        else:
            v["push_count"][0] = 0
            v["push_last_size_m"][0] = 0.0
            v["push_last_time_ns"][0] = 0
        v["com_position_in_world_m"][:] = (com[0], com[1], c.com_height_m)
        v["com_velocity_in_world_m_s"][:] = (com_velocity[0], com_velocity[1], 0.0)
        v["dcm_in_world_m"][:] = dcm
        v["dcm_desired_in_world_m"][:] = com + com_velocity / self._omega
        v["cop_desired_in_world_m"][:] = cop
        v["cop_measured_in_world_m"][:] = cop + 0.004 * np.array([math.sin(9 * t), math.cos(7 * t)])
        left, right = (here, there) if step % 2 else (there, here)
        v["cop_left_in_world_m"][:] = left
        v["cop_right_in_world_m"][:] = right
        v["next_foothold_in_world_m"][:] = there
        v["plan_step_index"][0] = step
        stance = SupportPhase.LEFT if step % 2 else SupportPhase.RIGHT
        v["plan_support_phase"][0] = stance if single else SupportPhase.DOUBLE
        v["plan_remaining_step_time_s"][0] = c.single_support_s - into if single else 0.0
        v["plan_step_timing_optimised"][0] = 1
        return 1.0 - blend, bool(step % 2)

    def _sensors(
        self, v: dict[str, np.ndarray], t: float, stance_share: float, left_stance: bool
    ) -> None:
        weight = self.config.mass_kg * GRAVITY_M_S2
        v["imu_gyro_rad_s"][:] = (0.02 * math.sin(3 * t), 0.03 * math.cos(2 * t), 0.0)
        v["imu_accel_m_s2"][:] = (0.1 * math.sin(3 * t), -0.2 * math.cos(2 * t), GRAVITY_M_S2)
        roll, pitch = 0.01 * math.sin(3 * t), 0.005 * math.cos(2 * t)
        v["imu_quaternion_wxyz"][:] = (
            math.cos(roll / 2) * math.cos(pitch / 2),
            math.sin(roll / 2) * math.cos(pitch / 2),
            math.cos(roll / 2) * math.sin(pitch / 2),
            -math.sin(roll / 2) * math.sin(pitch / 2),
        )
        stance = weight * stance_share
        other = weight - stance
        left_z, right_z = (stance, other) if left_stance else (other, stance)
        v["ft_left_force_n"][:] = (2.0, 1.0, left_z)
        v["ft_right_force_n"][:] = (2.0, -1.0, right_z)
        v["ft_left_torque_nm"][:] = (0.01 * left_z * math.sin(t), 0.02 * left_z, 0.1)
        v["ft_right_torque_nm"][:] = (0.01 * right_z * math.sin(t), 0.02 * right_z, -0.1)
