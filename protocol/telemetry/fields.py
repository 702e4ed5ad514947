"""The telemetry record layout, declared as data.

Each row is ``(name, type, count, unit, description)``. ``type`` is a little-endian numpy scalar
code (``u1`` .. ``u8``, ``i8``, ``f8``); ``count`` is a number of elements, or ``"joints"`` /
``"chains"`` for one element per joint / per RS-485 chain of the robot the schema is built for.
Units are SI (``rad``, ``rad/s``, ``A``, ``m``, ``m/s``, ``N``, ``N m``, ``ns``, ``s``) or
``degC`` for temperatures; ``""`` marks codes, flags and counters. Frames: ``_in_world`` is the
world frame (x forward, y left, z up); IMU fields are in the IMU frame, F/T fields in the sensor
frame. ``time_ns`` is sim time or CLOCK_MONOTONIC as ``time_base`` says.
"""

from __future__ import annotations

Count = int | str
FieldSpec = tuple[str, str, Count, str, str]

MAGIC = int.from_bytes(b"STRT", "little")
"""``magic`` of every record: the bytes ``STRT``."""

HEADER_FIELDS: tuple[FieldSpec, ...] = (
    ("magic", "u4", 1, "", "the bytes 'STRT'"),
    ("schema_version", "u2", 1, "", "layout version; a decoder must refuse any other"),
    ("record_size", "u4", 1, "B", "size of the whole record in bytes"),
    ("joint_count", "u2", 1, "", "joints the layout was built for"),
    ("chain_count", "u2", 1, "", "RS-485 chains the layout was built for"),
    ("cycle", "u8", 1, "", "index of the control cycle (0 = first cycle)"),
    ("time_ns", "i8", 1, "ns", "wake time of the cycle, in the time base below"),
    ("time_base", "u1", 1, "", "TimeBase: 0 sim time since start, 1 CLOCK_MONOTONIC"),
)
"""The header. Its first three fields keep their place in every version."""

BODY_FIELDS: tuple[FieldSpec, ...] = (
    ("runtime_state", "u1", 1, "", "RuntimeState code"),
    ("command_mode", "u1", 1, "", "CommandMode sent to the motors this cycle"),
    # timing of the cycle, from the Clock
    ("timing_slack_ns", "i8", 1, "ns", "deadline minus time when the previous cycle finished"),
    ("timing_lateness_ns", "i8", 1, "ns", "wake time minus scheduled time of this cycle"),
    ("timing_period_ns", "i8", 1, "ns", "measured wake-to-wake period"),
    ("timing_skipped_cycles", "u8", 1, "", "whole periods skipped by overruns since start"),
    ("timing_overruns", "u8", 1, "", "cycles that missed their deadline since start"),
    ("timing_compute_ns", "i8", 1, "ns", "wake to bus write of this cycle (0 in sim time)"),
    # per RS-485 chain, from the bus master
    ("chain_round_trip_ns", "i8", "chains", "ns", "Sync Read round trip of the chain"),
    ("chain_errors", "u4", "chains", "", "malformed or CRC-failed status packets since start"),
    ("chain_timeouts", "u4", "chains", "", "status packets not received in time since start"),
    ("chain_alerts", "u4", "chains", "", "status packets with the alert bit since start"),
    # per joint, from the bus master
    ("joint_position_rad", "f8", "joints", "rad", "joint angle"),
    ("joint_velocity_rad_s", "f8", "joints", "rad/s", "joint angular velocity"),
    ("joint_current_a", "f8", "joints", "A", "measured motor current"),
    ("joint_goal_current_a", "f8", "joints", "A", "goal current sent this cycle"),
    ("joint_temperature_degc", "f8", "joints", "degC", "motor temperature"),
    ("joint_error_flags", "u1", "joints", "", "hardware error status byte of the motor"),
    ("joint_missing", "u1", "joints", "", "1 if the motor gave no status this cycle"),
    # sensors, from the CAN bus
    ("imu_gyro_rad_s", "f8", 3, "rad/s", "angular velocity, IMU frame"),
    ("imu_accel_m_s2", "f8", 3, "m/s^2", "specific force, IMU frame"),
    ("imu_quaternion_wxyz", "f8", 4, "", "orientation of the IMU in world, w x y z"),
    ("ft_left_force_n", "f8", 3, "N", "left ankle force, sensor frame"),
    ("ft_left_torque_nm", "f8", 3, "N m", "left ankle torque, sensor frame"),
    ("ft_right_force_n", "f8", 3, "N", "right ankle force, sensor frame"),
    ("ft_right_torque_nm", "f8", 3, "N m", "right ankle torque, sensor frame"),
    # estimator
    ("com_position_in_world_m", "f8", 3, "m", "centre of mass position"),
    ("com_velocity_in_world_m_s", "f8", 3, "m/s", "centre of mass velocity"),
    ("dcm_in_world_m", "f8", 2, "m", "divergent component of motion, x y"),
    ("cop_measured_in_world_m", "f8", 2, "m", "measured centre of pressure, x y"),
    ("cop_left_in_world_m", "f8", 2, "m", "centre of pressure under the left foot, x y"),
    ("cop_right_in_world_m", "f8", 2, "m", "centre of pressure under the right foot, x y"),
    # planner
    ("dcm_desired_in_world_m", "f8", 2, "m", "DCM reference, x y"),
    ("cop_desired_in_world_m", "f8", 2, "m", "CoP reference, x y"),
    ("next_foothold_in_world_m", "f8", 2, "m", "next foothold, x y"),
    ("plan_step_index", "u4", 1, "", "index of the current step (0 = first)"),
    ("plan_support_phase", "u1", 1, "", "SupportPhase: 0 double, 1 left, 2 right"),
    ("plan_remaining_step_time_s", "f8", 1, "s", "remaining single-support time"),
    ("plan_step_timing_optimised", "u1", 1, "", "1 if the step timing came from the optimiser"),
    # push detection
    ("push_count", "u4", 1, "", "pushes detected since start"),
    ("push_last_size_m", "f8", 1, "m", "DCM error magnitude at the last detected push"),
    ("push_last_time_ns", "i8", 1, "ns", "time of the last detected push (time base above)"),
    # safety
    ("safety_last_event", "u1", 1, "", "SafetyEvent of the last state change"),
    ("safety_fault_event", "u1", 1, "", "SafetyEvent of the first fault since start (0 none)"),
    ("safety_faulty_motor_id", "u1", 1, "", "DYNAMIXEL ID at fault (255 none)"),
    ("safety_faulty_bit", "u1", 1, "", "hardware error bit at fault (255 none)"),
)
"""The body, after the header."""
