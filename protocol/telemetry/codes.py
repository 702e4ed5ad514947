"""Enumerated codes carried in telemetry: runtime state, safety events and actions, modes.

These are a contract between the runtime (which writes them) and the host (which decodes them
through telemetry only), so they live in ``protocol``. Values are stable within a schema version:
never renumber, only append (and bump :data:`protocol.telemetry.schema.SCHEMA_VERSION`).
"""

from __future__ import annotations

import enum

NO_MOTOR = 255  # ``safety_faulty_motor_id`` when no motor is at fault (DYNAMIXEL IDs are 0..252)
NO_BIT = 255  # ``safety_faulty_bit`` when no hardware-error bit is involved


class RuntimeState(enum.IntEnum):
    """States of the safety state machine (``runtime_state``)."""

    BOOT = 0  # process started, nothing checked, torque off
    CHECK = 1  # start-up checks running (motors pinged, models, sensors streaming), torque off
    READY = 2  # checks passed, torque off, waiting for the operator
    STAND = 3  # torque on, balancing in place
    WALK = 4  # torque on, walking
    SAFE = 5  # damping for a few cycles, then torque off
    OFF = 6  # torque off, terminal: the runtime stops


class SafetyEvent(enum.IntEnum):
    """Triggers of the safety state machine (``safety_last_event``, ``safety_fault_event``)."""

    NONE = 0
    CHECKS_PASSED = 1
    CHECKS_FAILED = 2
    OPERATOR_START = 3  # begin the start-up checks
    OPERATOR_STAND = 4  # enable torque and stand (or stop walking and stand)
    OPERATOR_WALK = 5
    OPERATOR_STOP = 6  # stop command of the operator, SIGINT or SIGTERM
    MOTOR_SILENT = 7  # a motor gave no status for N consecutive cycles
    HARDWARE_ALERT = 8  # a motor reported a hardware error
    JOINT_LIMIT = 9  # a joint position outside its limits (or not finite)
    CURRENT_LIMIT = 10  # a measured motor current beyond its limit (or not finite)
    FALL = 11  # base tilt beyond the threshold
    NON_FINITE_COMMAND = 12  # the controller produced NaN or inf goal currents
    STALE_SENSORS = 13  # IMU or ankle F/T data older than N cycles
    OVERRUN_STORM = 14  # too many overruns within a window of cycles
    CYCLE_EXCEPTION = 15  # an exception reached the cycle boundary
    SAFE_SEQUENCE_DONE = 16  # the damping cycles are over


class SafetyAction(enum.IntEnum):
    """What a transition asks of the runtime (the per-cycle mode follows from the state)."""

    NONE = 0
    ENABLE_TORQUE = 1
    DAMP = 2
    TORQUE_OFF = 3


class CommandMode(enum.IntEnum):
    """What the bus master sends this cycle (``command_mode``)."""

    TORQUE_OFF = 0  # torque disabled, goal currents zero
    DAMP = 1  # goal currents = -gain * velocity, computed by safety
    CURRENT = 2  # the controller's goal currents


class SupportPhase(enum.IntEnum):
    """Which foot carries the robot (``plan_support_phase``)."""

    DOUBLE = 0
    LEFT = 1
    RIGHT = 2


class TimeBase(enum.IntEnum):
    """What ``time_ns`` counts (``time_base`` in the header)."""

    SIM = 0  # simulated time since the start of the run (lockstep SimClock)
    MONOTONIC = 1  # CLOCK_MONOTONIC of the robot computer (WallClock)


ENUMS: dict[str, type[enum.IntEnum]] = {
    "runtime_state": RuntimeState,
    "safety_last_event": SafetyEvent,
    "safety_fault_event": SafetyEvent,
    "command_mode": CommandMode,
    "plan_support_phase": SupportPhase,
    "time_base": TimeBase,
}
"""Telemetry fields whose values are codes of an enumeration."""
