"""Every motor's raw values in Strider's joint order, and their conversion to and from SI.

The chains decode their replies into this frame's raw arrays (each chain into the places of
its joints), and :meth:`JointFrame.convert` then turns all of them into the runtime's
:class:`~firmware_py.runtime.state.JointState` in one pass over the 20 joints (numpy ``out=``;
a handful of vector operations per cycle instead of a handful per chain). Conventions:

* ``q = direction * (ticks - zero_offset) * 2 pi / resolution`` [rad]; velocity [rad/s] and
  current [A] are multiplied by ``direction`` too (so a positive current drives the joint in
  its positive direction, and the measured current has the joint's sign);
* goal currents go the other way: ``raw = rint(direction * i / current unit)``, non-finite
  values sent as 0, clamped to the motor's Torque / Current Limit.

Motors without a fresh status (timeout, CRC error, device error, malformed) keep their
previous values and get ``missing = 1``. The alert bit (ERR 0x80) marks a motor whose Hardware
Error Status must be read (:meth:`JointFrame.alerts_to_read`); healthy replies clear it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from firmware_py.busmaster.layout import ChainLayout
from firmware_py.runtime.state import JointState
from protocol.dxl import MotorStatus
from protocol.dxl.constants import ERROR_ALERT_BIT

_OK, _TIMEOUT, _ALERT = int(MotorStatus.OK), int(MotorStatus.TIMEOUT), int(MotorStatus.ALERT)


def joint_slot(indices: np.ndarray) -> slice | np.ndarray:
    """A slice for consecutive ascending joint indices (views, no fancy indexing), else them."""
    first = int(indices[0])
    if np.array_equal(indices, np.arange(first, first + indices.size)):
        return slice(first, first + indices.size)
    return indices


class JointFrame:
    """Raw values, constants and scratch for every joint (see the module docstring).

    Attributes:
        position_raw, velocity_raw, current_raw: the decoded register values (int64).
        status: :class:`protocol.dxl.MotorStatus` per joint this cycle; error: its ERR byte.
        hardware_error_status: last Hardware Error Status per joint (0 while healthy).
        motor_errors, motor_timeouts: counts since start.
    """

    def __init__(self, layouts: Sequence[ChainLayout]) -> None:
        motors = sorted(
            (m for layout in layouts for m in layout.motors), key=lambda m: m.joint_index
        )
        n = len(motors)
        if [m.joint_index for m in motors] != list(range(n)):
            raise ValueError("the chains' motors must cover the joints 0..n-1 once each")
        self.joint_count = n
        # The raw values as the rows of one block, so that the common cycle converts all
        # three with one subtraction and one multiplication.
        self._raw = np.zeros((3, n), dtype=np.int64)
        self.position_raw, self.velocity_raw, self.current_raw = self._raw
        self.status = np.full(n, _TIMEOUT, dtype=np.uint8)
        self.error = np.zeros(n, dtype=np.uint8)
        direction = np.array([m.direction for m in motors], dtype=np.float64)
        current_unit_a = np.array([m.model.current_unit_ma / 1000.0 for m in motors])
        self._zero = np.array([m.zero_offset_ticks for m in motors], dtype=np.int64)
        self._position_scale = direction * [2.0 * np.pi / m.model.resolution for m in motors]
        self._velocity_scale = direction * [m.model.si_scale("present_velocity") for m in motors]
        self._current_scale = direction * current_unit_a
        self._raw_per_a = direction / current_unit_a
        self._limit_raw = np.array([m.current_limit_raw for m in motors], dtype=np.float64)
        self._negative_limit_raw = -self._limit_raw
        self._ticks = np.zeros(n, dtype=np.int64)
        self._si = np.zeros(n)
        self._offset3 = np.zeros((3, n), dtype=np.int64)  # the zero offsets, then zeros
        self._offset3[0] = self._zero
        self._scale3 = np.stack([self._position_scale, self._velocity_scale, self._current_scale])
        self._ticks3 = np.zeros((3, n), dtype=np.int64)
        self._si3 = np.zeros((3, n))
        self._si_rows = tuple(memoryview(row) for row in self._si3)
        # The joint state the short path last wrote: its SI arrays as memoryviews (None: not
        # float64 and contiguous), and whether its ``missing`` (and ``_fresh``) are known to
        # be all 0 (all True) since, and its ``error_flags`` all 0.
        self._bound: JointState | None = None
        self._joint_rows: tuple[memoryview, ...] | None = None
        self._none_missing = False
        self._flags_clear = False
        self._fresh = np.zeros(n, dtype=bool)
        self._flag = np.zeros(n, dtype=bool)
        self._alert = np.zeros(n, dtype=bool)
        self._bits = np.zeros(n, dtype=np.uint8)
        self._hes_known = np.zeros(n, dtype=bool)
        self.hardware_error_status = np.zeros(n, dtype=np.uint8)
        self._hes_clear = True  # hardware_error_status all 0 and _hes_known all False
        self.motor_errors = np.zeros(n, dtype=np.uint32)
        self.motor_timeouts = np.zeros(n, dtype=np.uint32)
        self._goal = np.zeros(n)
        self.goal_raw = np.zeros(n, dtype=np.int64)

    def convert(self, joints: JointState, all_fresh: bool = False) -> None:
        """The cycle's raw values into ``joints`` (SI, in place), ``missing`` and the counts.

        ``all_fresh``: every motor's status is OK or ALERT this cycle (the chains' counts say
        so); the statuses then need no look and every value is written (the same numbers).
        """
        if joints is not self._bound:
            self._bind(joints)
        if all_fresh:
            # (ticks - zero, velocity, current) * scales: numpy's element-wise numbers, in one
            # subtraction and one multiplication, then byte copies into the joint state.
            np.subtract(self._raw, self._offset3, out=self._ticks3)
            np.multiply(self._ticks3, self._scale3, out=self._si3)
            rows = self._joint_rows
            if rows is not None:
                for destination, source in zip(rows, self._si_rows, strict=True):
                    destination[:] = source
            else:
                for destination, source in zip(
                    (joints.position_rad, joints.velocity_rad_s, joints.current_a),
                    self._si3,
                    strict=True,
                ):
                    np.copyto(destination, source)
            if not self._none_missing:
                self._fresh.fill(True)
                joints.missing.fill(0)
                self._none_missing = True
            return
        self._none_missing = False
        status, fresh, flag = self.status, self._fresh, self._flag
        np.equal(status, _OK, out=fresh)
        np.equal(status, _ALERT, out=flag)
        np.logical_or(fresh, flag, out=fresh)
        np.equal(status, _TIMEOUT, out=flag)
        np.add(self.motor_timeouts, flag, out=self.motor_timeouts)
        np.logical_or(fresh, flag, out=flag)
        np.logical_not(flag, out=flag)  # neither fresh nor silent: CRC, malformed, device error
        np.add(self.motor_errors, flag, out=self.motor_errors)
        np.subtract(self.position_raw, self._zero, out=self._ticks)
        np.multiply(self._ticks, self._position_scale, out=self._si)
        np.copyto(joints.position_rad, self._si, where=fresh)
        np.multiply(self.velocity_raw, self._velocity_scale, out=self._si)
        np.copyto(joints.velocity_rad_s, self._si, where=fresh)
        np.multiply(self.current_raw, self._current_scale, out=self._si)
        np.copyto(joints.current_a, self._si, where=fresh)
        np.logical_not(fresh, out=flag)
        np.copyto(joints.missing, flag, casting="unsafe")

    def _bind(self, joints: JointState) -> None:
        """Memoryviews of ``joints``' SI arrays (never rebound) for the short path."""
        arrays = (joints.position_rad, joints.velocity_rad_s, joints.current_a)
        usable = all(
            a.dtype == np.float64 and a.shape == (self.joint_count,) and a.flags.c_contiguous
            for a in arrays
        )
        self._joint_rows = tuple(memoryview(a) for a in arrays) if usable else None
        self._bound = joints
        self._none_missing = self._flags_clear = False

    def error_flags_into(self, joints: JointState) -> None:
        """Every joint's Hardware Error Status into ``joints.error_flags`` (a copy, skipped
        while both are known to be all 0)."""
        if self._hes_clear and self._flags_clear and joints is self._bound:
            return
        np.copyto(joints.error_flags, self.hardware_error_status)
        self._flags_clear = self._hes_clear and joints is self._bound

    def alerts_to_read(self) -> np.ndarray:
        """Joints (bool per joint) that newly report the alert bit; healthy replies clear.

        The caller reads each one's Hardware Error Status and stores it with
        :meth:`set_hardware_error`. The array is reused by the next call.
        """
        np.bitwise_and(self.error, ERROR_ALERT_BIT, out=self._bits)
        np.not_equal(self._bits, 0, out=self._alert)
        flag = self._flag
        np.logical_not(self._alert, out=flag)
        np.logical_and(flag, self._fresh, out=flag)
        np.copyto(self.hardware_error_status, 0, where=flag)
        np.copyto(self._hes_known, False, where=flag)
        self._hes_clear = False  # not known to be all clear: the next clear fills again
        np.logical_not(self._hes_known, out=flag)
        np.logical_and(flag, self._alert, out=flag)
        return flag

    def clear_hardware_errors(self) -> None:
        """:meth:`alerts_to_read` for a cycle whose every reply was fresh and without the
        alert bit: every joint's Hardware Error Status is cleared, none is to be read."""
        if not self._hes_clear:
            self.hardware_error_status.fill(0)
            self._hes_known.fill(False)
            self._hes_clear = True

    def set_hardware_error(self, joint: int, status: int, known: bool) -> None:
        """Store joint ``joint``'s Hardware Error Status (``known``: read again if not)."""
        self.hardware_error_status[joint] = status
        self._hes_known[joint] = known
        self._hes_clear = False

    def goals(self, goal_current_a: np.ndarray) -> np.ndarray:
        """Goal currents [A, joint order] as raw, clamped values in :attr:`goal_raw`."""
        raw = self._goal
        np.multiply(goal_current_a, self._raw_per_a, out=raw)
        # A finite sum means every value is finite (a non-finite one makes the sum so; an
        # overflowing sum only takes the look below, which then finds nothing).
        if not math.isfinite(sum(raw.tolist())):
            np.isfinite(raw, out=self._flag)
            np.logical_not(self._flag, out=self._flag)
            np.copyto(raw, 0.0, where=self._flag)
        np.rint(raw, out=raw)
        np.minimum(raw, self._limit_raw, out=raw)
        np.maximum(raw, self._negative_limit_raw, out=raw)
        np.copyto(self.goal_raw, raw, casting="unsafe")
        return self.goal_raw
