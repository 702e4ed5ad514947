"""One chain's cycle: the Sync Read into SI joint state, the Sync Write of goal currents.

Made once per chain after start-up; every array, packet and buffer is preallocated here and
the per-cycle methods only fill them (numpy ``out=``, the protocol's hot-path encoder and
decoder). Per cycle:

* :meth:`ChainMaster.send_request` flushes stale input and sends the prebuilt Sync Read (the
  master sends every chain's request before reading any reply, so the chains overlap);
* :meth:`ChainMaster.receive` reads the replies within the wire-time timeout, decodes them,
  converts the fresh ones to SI (``q = direction * (ticks - zero) * 2 pi / resolution``) into
  the joint state, sets ``missing`` per motor, counts errors, timeouts and alerts; the first
  time a motor reports the alert bit its Hardware Error Status is read (one extra exchange);
* :meth:`ChainMaster.write` sends what the command mode asks (see its docstring).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from firmware_py.bus import ReplyTiming
from firmware_py.busmaster.layout import ChainLayout
from firmware_py.runtime.state import JointState
from protocol.dxl import (
    Field,
    MotorStatus,
    SyncReadDecoder,
    SyncReadRequest,
    SyncWriteEncoder,
    build_read,
    build_sync_write,
)
from protocol.dxl.constants import ERROR_ALERT_BIT, PACKET_START
from protocol.telemetry.codes import CommandMode
from protocol.transport import Transport

#: ``error_flags`` of a motor that reports the alert bit but whose Hardware Error Status could
#: not be read (or read 0): bit 7, unused by every PRO / P-series error bit.
ALERT_UNREAD = 0x80
_OK, _TIMEOUT, _ALERT = int(MotorStatus.OK), int(MotorStatus.TIMEOUT), int(MotorStatus.ALERT)
_STATUS_OVERHEAD = 11  # header 4, ID, LEN 2, INST, ERR, CRC 2


class ChainMaster:
    """The per-cycle work of one chain (see the module docstring).

    Attributes:
        read_timeout_s: the Sync Read timeout from the wire-time model [s].
        motor_errors, motor_timeouts: counts per motor since start (Sync Read order).
        hardware_error_status: last Hardware Error Status per motor (0 while healthy).
        torque_on: torque was enabled and not switched off since.
    """

    def __init__(
        self,
        layout: ChainLayout,
        transport: Transport,
        timing: ReplyTiming,
        baud_bps: int,
        now_ns: Callable[[], int],
    ) -> None:
        self.layout = layout
        self.transport = transport
        self.timing = timing
        self.baud_bps = baud_bps
        self._now_ns = now_ns
        ids = layout.ids
        n = len(ids)
        block = layout.block
        self.request = SyncReadRequest(block.address, block.length, ids)
        self.decoder = self.request.decoder(layout.fields)
        self.reply_size = self.request.reply_size
        self.read_timeout_s = timing.reply_timeout_s(
            len(self.request.packet), self.reply_size, baud_bps, replies=n
        )
        # Stuffing adds at most one byte per three data bytes of every reply.
        self._max_stuffing = n * ((block.length + 4) // 3 + 1)
        self._rx = bytearray(self.reply_size + self._max_stuffing)
        self._rx_view = memoryview(self._rx)
        goal = layout.goal_item
        enable = layout.motors[0].model.item("torque_enable")
        self._goal_encoder = SyncWriteEncoder(goal.address, goal.size, ids, signed=goal.signed)
        self._goal_zero = build_sync_write(
            goal.address, goal.size, [(i, bytes(goal.size)) for i in ids]
        )
        self._torque_on = build_sync_write(enable.address, 1, [(i, b"\x01") for i in ids])
        self._torque_off = build_sync_write(enable.address, 1, [(i, b"\x00") for i in ids])
        self._hes_requests = tuple(
            build_read(m.dxl_id, m.model.item("hardware_error_status").address, 1)
            for m in layout.motors
        )
        self._hes_decoders = tuple(
            SyncReadDecoder((m.dxl_id,), 1, (Field("status", 0, 1, False),)) for m in layout.motors
        )
        self._hes_rx = bytearray(64)
        self.joint_indices = layout.joint_indices
        motors = layout.motors
        direction = np.array([m.direction for m in motors], dtype=np.float64)
        self._zero = np.array([m.zero_offset_ticks for m in motors], dtype=np.int64)
        self._position_scale = direction * [2.0 * np.pi / m.model.resolution for m in motors]
        self._velocity_scale = direction * [m.model.si_scale("present_velocity") for m in motors]
        current_a = np.array([m.model.current_unit_ma / 1000.0 for m in motors])
        self._current_scale = direction * current_a
        self._raw_per_a = direction / current_a
        self._limit_raw = np.array([m.current_limit_raw for m in motors], dtype=np.float64)
        self._negative_limit_raw = -self._limit_raw
        self._position = self.decoder.field("position")
        self._velocity = self.decoder.field("velocity")
        self._current = self.decoder.field("current")
        self._ticks = np.zeros(n, dtype=np.int64)
        self._si = np.zeros(n)
        self._goal_a = np.zeros(n)
        self._goal_raw = np.zeros(n)
        self._scratch = np.zeros(n)
        self._goal_int = np.zeros(n, dtype=np.int64)
        self._fresh = np.zeros(n, dtype=bool)
        self._flag = np.zeros(n, dtype=bool)
        self._bad = np.zeros(n, dtype=bool)
        self._alert = np.zeros(n, dtype=bool)
        self._bits = np.zeros(n, dtype=np.uint8)
        self._hes_known = np.zeros(n, dtype=bool)
        self.hardware_error_status = np.zeros(n, dtype=np.uint8)
        self.motor_errors = np.zeros(n, dtype=np.uint32)
        self.motor_timeouts = np.zeros(n, dtype=np.uint32)
        self.torque_on = False
        self._off_sent = False
        self._sent_ns = 0
        self.round_trip_ns = 0
        self.errors = self.timeouts = self.alerts = 0

    # --- read -------------------------------------------------------------------------------
    def send_request(self) -> None:
        """Drop stale input and send this cycle's Sync Read."""
        self.transport.flush_input()
        self.transport.write(self.request.packet)
        self._sent_ns = self._now_ns()

    def _shortfall(self, got: int) -> int:
        """Bytes still missing by the LEN fields of the replies received (stuffed replies are
        longer than nominal); a reply not started yet counts at its nominal size."""
        buf, pos = self._rx, 0
        nominal = _STATUS_OVERHEAD + self.layout.block.length
        for _ in range(len(self.layout.motors)):
            if pos + 7 <= got and buf.startswith(PACKET_START, pos):
                pos += 7 + (buf[pos + 5] | buf[pos + 6] << 8)
            else:
                pos += nominal
        return min(pos - got, self._max_stuffing)

    def _read_replies(self) -> int:
        """Read and decode the replies; returns the number of fresh motors."""
        size = self.reply_size
        got = self.transport.read_into(self._rx_view[:size], size, self.read_timeout_s)
        fresh = self.decoder.decode(self._rx, got)
        wanted = size
        n = len(self.layout.motors)
        while fresh < n and got == wanted:  # every byte came in time: stuffing made it longer
            need = self._shortfall(got)
            if need <= 0:
                break
            wanted = got + need
            timeout = self.timing.rest_timeout_s(need, self.baud_bps)
            got += self.transport.read_into(self._rx_view[got:wanted], need, timeout)
            fresh = self.decoder.decode(self._rx, got)
        return fresh

    def receive(self, joints: JointState) -> None:
        """Read this chain's replies into ``joints`` (Strider's order, in place).

        This cycle's figures are left in ``round_trip_ns`` (request sent to replies decoded,
        on the runtime's clock), ``errors``, ``timeouts`` and ``alerts`` (status packets).
        """
        self._read_replies()
        status, fresh, flag, bad = self.decoder.status, self._fresh, self._flag, self._bad
        np.equal(status, _OK, out=fresh)
        np.equal(status, _ALERT, out=flag)
        np.logical_or(fresh, flag, out=fresh)
        np.equal(status, _TIMEOUT, out=flag)
        np.logical_or(fresh, flag, out=bad)
        np.logical_not(bad, out=bad)  # neither fresh nor silent: CRC, malformed, device error
        np.add(self.motor_timeouts, flag, out=self.motor_timeouts)
        np.add(self.motor_errors, bad, out=self.motor_errors)
        self.timeouts = int(np.count_nonzero(flag))
        self.errors = int(np.count_nonzero(bad))
        np.bitwise_and(self.decoder.error, ERROR_ALERT_BIT, out=self._bits)
        np.not_equal(self._bits, 0, out=self._alert)
        self.alerts = int(np.count_nonzero(self._alert))
        idx = self.joint_indices
        self._convert(self._position, self._position_scale, joints.position_rad, self._zero)
        self._convert(self._velocity, self._velocity_scale, joints.velocity_rad_s, None)
        self._convert(self._current, self._current_scale, joints.current_a, None)
        np.logical_not(fresh, out=flag)
        joints.missing[idx] = flag
        self._update_alerts()
        joints.error_flags[idx] = self.hardware_error_status
        self.round_trip_ns = self._now_ns() - self._sent_ns

    def _convert(
        self, raw: np.ndarray, scale: np.ndarray, out: np.ndarray, zero: np.ndarray | None
    ) -> None:
        """``out[idx] = scale * (raw - zero)`` for the fresh motors; the others keep theirs."""
        if zero is not None:
            np.subtract(raw, zero, out=self._ticks)
            raw = self._ticks
        idx = self.joint_indices
        np.take(out, idx, out=self._si)
        np.multiply(raw, scale, out=self._scratch)
        np.copyto(self._si, self._scratch, where=self._fresh)
        out[idx] = self._si

    def _update_alerts(self) -> None:
        """Healthy replies clear the status; a new alert bit reads Hardware Error Status."""
        np.logical_not(self._alert, out=self._flag)
        np.logical_and(self._flag, self._fresh, out=self._flag)
        np.copyto(self.hardware_error_status, 0, where=self._flag)
        np.copyto(self._hes_known, False, where=self._flag)
        np.logical_not(self._hes_known, out=self._flag)
        np.logical_and(self._flag, self._alert, out=self._flag)
        if self._flag.any():  # only when a motor newly reports a hardware problem
            for i in np.flatnonzero(self._flag):
                status = self._read_hardware_error(int(i))
                self.hardware_error_status[i] = status
                self._hes_known[i] = status != ALERT_UNREAD  # else read again next cycle

    def _read_hardware_error(self, i: int) -> int:
        """Hardware Error Status of motor ``i`` (:data:`ALERT_UNREAD` if it cannot be read)."""
        transport, decoder = self.transport, self._hes_decoders[i]
        request = self._hes_requests[i]
        transport.flush_input()
        transport.write(request)
        size = _STATUS_OVERHEAD + 1
        timeout = self.timing.reply_timeout_s(len(request), size, self.baud_bps)
        got = transport.read_into(memoryview(self._hes_rx)[:size], size, timeout)
        if decoder.decode(self._hes_rx, got) and decoder.status[0] in (_OK, _ALERT):
            return int(decoder.field("status")[0]) or ALERT_UNREAD
        return ALERT_UNREAD

    # --- write ------------------------------------------------------------------------------
    def write(self, goal_current_a: np.ndarray, mode: CommandMode) -> None:
        """Send the command: by ``mode``.

        * CURRENT: goal currents [A, Strider's order] -> raw (direction, the model's current
          unit, rounded, clamped to the Torque / Current Limit; non-finite -> 0), one Sync
          Write; the first CURRENT cycle after torque off then enables torque (goals first,
          so the motors start from this cycle's goal, not a stale one).
        * DAMP: the same Sync Write of the (damping) goals; torque is left as it is.
        * TORQUE_OFF: goal 0 and Torque Enable 0 to every motor, once after torque was on (or
          at the first cycle); nothing in the cycles after.
        """
        transport = self.transport
        if mode == CommandMode.TORQUE_OFF:
            if self.torque_on or not self._off_sent:
                transport.write(self._goal_zero)
                transport.write(self._torque_off)
                self.torque_on = False
                self._off_sent = True
            return
        raw = self._goal_raw
        np.take(goal_current_a, self.joint_indices, out=self._goal_a)
        np.multiply(self._goal_a, self._raw_per_a, out=raw)
        np.isfinite(raw, out=self._flag)
        np.logical_not(self._flag, out=self._flag)
        np.copyto(raw, 0.0, where=self._flag)
        np.rint(raw, out=raw)
        np.minimum(raw, self._limit_raw, out=raw)
        np.maximum(raw, self._negative_limit_raw, out=raw)
        np.copyto(self._goal_int, raw, casting="unsafe")
        transport.write(self._goal_encoder.encode(self._goal_int))
        if mode == CommandMode.CURRENT and not self.torque_on:
            transport.write(self._torque_on)
            self.torque_on = True
            self._off_sent = False
