"""The fault monitor: turns each cycle's measurements and command into at most one event.

Checks, in priority order: non-finite goal current, hardware alert, motor silent for N cycles,
tilt beyond the threshold (fall), joint position outside limits, measured current beyond limit,
stale IMU or F/T data, overrun storm. Comparisons are written as ``not (inside)`` so that a NaN
measurement counts as a violation. Allocation-free: all scratch arrays are made once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from firmware_py.errors import FirmwareError
from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.state import JointCommand, RobotState
from protocol.telemetry.codes import NO_BIT, NO_MOTOR, SafetyEvent


class SafetyConfigError(FirmwareError, ValueError):
    """A safety threshold or limit is malformed (names it)."""


@dataclass(frozen=True, slots=True)
class SafetyConfig:
    """Thresholds of the fault monitor and the safe sequence (SI units, cycles of 5 ms).

    Attributes:
        damping_cycles: cycles of damping in SAFE before torque off.
        damping_gain_a_per_rad_s: damping goal current per joint velocity [A/(rad/s)].
        damping_current_limit_a: clamp of the damping current [A].
        motor_silent_cycles: consecutive cycles without status before MOTOR_SILENT.
        sensor_stale_cycles: age of IMU / F/T data [cycles] beyond which STALE_SENSORS.
        tilt_limit_rad: base tilt from vertical beyond which FALL [rad].
        overrun_window_cycles: window of the overrun-storm count [cycles].
        overrun_storm_count: overruns within the window that make an OVERRUN_STORM.
    """

    damping_cycles: int = 20
    damping_gain_a_per_rad_s: float = 0.5
    damping_current_limit_a: float = 2.0
    motor_silent_cycles: int = 4
    sensor_stale_cycles: int = 4
    tilt_limit_rad: float = 0.6
    overrun_window_cycles: int = 200
    overrun_storm_count: int = 10

    def __post_init__(self) -> None:
        for name in (
            "damping_cycles",
            "motor_silent_cycles",
            "sensor_stale_cycles",
            "overrun_window_cycles",
            "overrun_storm_count",
        ):
            if int(getattr(self, name)) < 1:
                raise SafetyConfigError(f"SafetyConfig.{name} must be >= 1")
        if not 0.0 < self.tilt_limit_rad < math.pi:
            raise SafetyConfigError("SafetyConfig.tilt_limit_rad must be in (0, pi)")


@dataclass(frozen=True, eq=False)
class JointLimits:
    """Per-joint limits from the robot description: positions [rad], currents [A]."""

    lower_rad: np.ndarray
    upper_rad: np.ndarray
    current_a: np.ndarray

    @classmethod
    def uniform(
        cls, joint_count: int, position_rad: float = math.pi, current_a: float = 20.0
    ) -> JointLimits:
        """``+-position_rad`` and ``current_a`` for every joint."""
        return cls(
            np.full(joint_count, -position_rad),
            np.full(joint_count, position_rad),
            np.full(joint_count, current_a),
        )


class FaultMonitor:
    """Per-cycle fault detection. ``faulty_index`` / ``faulty_bit`` describe the last event."""

    def __init__(self, config: SafetyConfig, limits: JointLimits) -> None:
        n = limits.lower_rad.shape[0]
        if limits.upper_rad.shape != (n,) or limits.current_a.shape != (n,):
            raise SafetyConfigError("JointLimits: lower_rad, upper_rad, current_a differ in length")
        self.config = config
        self.limits = limits
        self._cos_tilt = math.cos(config.tilt_limit_rad)
        self._silent = np.zeros(n, dtype=np.int64)
        self._ok = np.zeros(n, dtype=bool)
        self._bad = np.zeros(n, dtype=bool)
        self._abs = np.zeros(n)
        self._within = np.zeros((3, n), dtype=bool)  # position >= lower, <= upper, |current|
        self._silent_zero = True  # every silence count is 0
        self._bound_joints: object = None
        self._missing_view = self._flags_view = memoryview(b"")
        self._no_joints = self._no_flags = b""
        self._overrun_window = bytearray(config.overrun_window_cycles)
        self._overrun_sum = 0
        self._window_index = 0
        self.faulty_index = -1
        self.faulty_motor_id = NO_MOTOR
        self.faulty_bit = NO_BIT

    def check(self, robot: RobotState, command: JointCommand, timing: CycleTiming) -> SafetyEvent:
        """The highest-priority fault this cycle, or ``SafetyEvent.NONE``."""
        self._count_overrun(timing.overran)
        if robot.joints is not self._bound_joints:
            self._bind(robot)
        if self._missing_view == self._no_joints:  # every motor answered: no one is silent
            if not self._silent_zero:
                self._silent.fill(0)
                self._silent_zero = True
        else:
            self._count_silence(robot.joints.missing)
            self._silent_zero = False
        if (
            self._all_joints_fine(robot, command)
            and self._upright(robot.sensors.imu.quaternion_wxyz)
            and not self._stale(robot)
            and self._overrun_sum < self.config.overrun_storm_count
        ):
            return SafetyEvent.NONE
        return self._classify(robot, command)

    def _bind(self, robot: RobotState) -> None:
        """Byte views of the joints' flags (the state's arrays are never rebound)."""
        joints = robot.joints
        self._missing_view = memoryview(joints.missing).cast("B")
        self._flags_view = memoryview(joints.error_flags).cast("B")
        self._no_joints = bytes(self._missing_view.nbytes)
        self._no_flags = bytes(self._flags_view.nbytes)
        self._bound_joints = joints

    def _all_joints_fine(self, robot: RobotState, command: JointCommand) -> bool:
        """Every per-joint check (the common, fault-free path): False if any joint may be
        at fault (:meth:`_classify` then names it, or finds nothing).

        A finite sum of the goals means every goal is finite (a non-finite one makes it
        non-finite; a sum that overflows only sends the check to ``_classify``); the flags
        are compared as bytes; no silence counts when every motor answered; the position
        and current limits as three comparisons into the rows of one array and one
        reduction. Comparisons are False for a NaN: a violation.
        """
        j = robot.joints
        if not math.isfinite(sum(command.goal_current_a.tolist())):
            return False
        if self._flags_view != self._no_flags:
            return False
        if not self._silent_zero:
            np.less(self._silent, self.config.motor_silent_cycles, out=self._ok)
            if not self._ok.all():
                return False
        within = self._within
        np.greater_equal(j.position_rad, self.limits.lower_rad, out=within[0])
        np.less_equal(j.position_rad, self.limits.upper_rad, out=within[1])
        np.abs(j.current_a, out=self._abs)
        np.less_equal(self._abs, self.limits.current_a, out=within[2])
        return bool(within.all())

    def _classify(self, robot: RobotState, command: JointCommand) -> SafetyEvent:
        """Which fault it is, in priority order, with the motor and bit involved."""
        j = robot.joints
        if self._first_bad_finite(command.goal_current_a):
            return self._found(SafetyEvent.NON_FINITE_COMMAND, robot, -1, NO_BIT)
        if j.error_flags.any():
            i = int(np.argmax(j.error_flags != 0))
            flags = int(j.error_flags[i])
            return self._found(
                SafetyEvent.HARDWARE_ALERT, robot, i, (flags & -flags).bit_length() - 1
            )
        np.greater_equal(self._silent, self.config.motor_silent_cycles, out=self._bad)
        if self._bad.any():
            return self._found(SafetyEvent.MOTOR_SILENT, robot, int(self._bad.argmax()), NO_BIT)
        if not self._upright(robot.sensors.imu.quaternion_wxyz):
            return self._found(SafetyEvent.FALL, robot, -1, NO_BIT)
        if self._outside(j.position_rad, self.limits.lower_rad, self.limits.upper_rad):
            return self._found(SafetyEvent.JOINT_LIMIT, robot, int(self._bad.argmax()), NO_BIT)
        np.abs(j.current_a, out=self._abs)
        if self._outside_upper(self._abs, self.limits.current_a):
            return self._found(SafetyEvent.CURRENT_LIMIT, robot, int(self._bad.argmax()), NO_BIT)
        if self._stale(robot):
            return self._found(SafetyEvent.STALE_SENSORS, robot, -1, NO_BIT)
        if self._overrun_sum >= self.config.overrun_storm_count:
            return self._found(SafetyEvent.OVERRUN_STORM, robot, -1, NO_BIT)
        return SafetyEvent.NONE

    def _found(self, event: SafetyEvent, robot: RobotState, index: int, bit: int) -> SafetyEvent:
        self.faulty_index = index
        self.faulty_motor_id = int(robot.joints.motor_id[index]) if index >= 0 else NO_MOTOR
        self.faulty_bit = bit
        return event

    def _count_overrun(self, overran: int) -> None:
        i = self._window_index
        self._overrun_sum += (1 if overran else 0) - self._overrun_window[i]
        self._overrun_window[i] = 1 if overran else 0
        self._window_index = (i + 1) % len(self._overrun_window)

    def _count_silence(self, missing: np.ndarray) -> None:
        # silent = (silent + missing) * missing: counts up while missing, resets on a status.
        np.add(self._silent, missing, out=self._silent)
        np.multiply(self._silent, missing, out=self._silent)

    def _first_bad_finite(self, values: np.ndarray) -> bool:
        np.isfinite(values, out=self._ok)
        return not self._ok.all()

    def _outside(self, x: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> bool:
        np.greater_equal(x, lower, out=self._ok)
        np.less_equal(x, upper, out=self._bad)
        np.logical_and(self._ok, self._bad, out=self._ok)
        np.logical_not(self._ok, out=self._bad)
        return bool(self._bad.any())

    def _outside_upper(self, x: np.ndarray, upper: np.ndarray) -> bool:
        np.less_equal(x, upper, out=self._ok)
        np.logical_not(self._ok, out=self._bad)
        return bool(self._bad.any())

    def _upright(self, q: np.ndarray) -> bool:
        # cos(tilt) = world z of the body z axis = (w2 - x2 - y2 + z2) / |q|^2 for q = (w, x, y, z);
        # a zero or non-finite quaternion is not upright.
        # Products, not ``**``: float power raises OverflowError where a product gives inf.
        w, x, y, z = q.tolist()
        w2, x2, y2, z2 = w * w, x * x, y * y, z * z
        norm2 = w2 + x2 + y2 + z2
        return norm2 > 0.0 and (w2 - x2 - y2 + z2) >= self._cos_tilt * norm2

    def _stale(self, robot: RobotState) -> bool:
        limit = self.config.sensor_stale_cycles
        s = robot.sensors
        cycle = robot.cycle
        return (
            cycle - s.imu.last_update_cycle > limit
            or cycle - s.ft_left.last_update_cycle > limit
            or cycle - s.ft_right.last_update_cycle > limit
        )
