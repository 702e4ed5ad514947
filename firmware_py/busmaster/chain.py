"""One chain's cycle: its Sync Read decoded into the joint frame, its Sync Write of goals.

Made once per chain after start-up; every packet and buffer is preallocated here and the
per-cycle methods only fill them (the protocol's hot-path encoder and decoder). Per cycle:

* :meth:`ChainMaster.send_request` flushes stale input and sends the prebuilt Sync Read (the
  master sends every chain's request before reading any reply, so the chains' waits overlap);
* :meth:`ChainMaster.receive` reads the replies within the wire-time timeout (more bytes if
  stuffing made them longer) and decodes the raw values, statuses and ERR bytes into the
  :class:`~firmware_py.busmaster.frame.JointFrame` at its joints' places (straight into the
  frame's arrays when the chain's joints are consecutive, else copied there); this cycle's
  ``fresh`` motors, ``errors``, ``timeouts``, ``alerts`` (status packets) and
  ``round_trip_ns``;
* :meth:`ChainMaster.read_hardware_error` — one Read of a motor's Hardware Error Status, when
  the frame says it newly reports the alert bit;
* :meth:`ChainMaster.write` queues what the command mode asks (see its docstring), written
  in one go by :meth:`ChainMaster.send` or, followed by the next Sync Read, by
  :meth:`ChainMaster.send_request`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from firmware_py.bus import ReplyTiming
from firmware_py.busmaster.frame import JointFrame, joint_slot
from firmware_py.busmaster.layout import ChainLayout
from protocol.dxl import (
    Field,
    MotorStatus,
    SyncReadDecoder,
    SyncReadRequest,
    SyncWriteEncoder,
    build_read,
    build_sync_write,
)
from protocol.dxl.constants import PACKET_START
from protocol.telemetry.codes import CommandMode
from protocol.transport import Transport

#: ``error_flags`` of a motor that reports the alert bit but whose Hardware Error Status could
#: not be read (or read 0): bit 7, unused by every PRO / P-series error bit.
ALERT_UNREAD = 0x80
_OK, _ALERT = int(MotorStatus.OK), int(MotorStatus.ALERT)
_STATUS_OVERHEAD = 11  # header 4, ID, LEN 2, INST, ERR, CRC 2


class ChainMaster:
    """The per-cycle work of one chain (see the module docstring).

    Attributes:
        read_timeout_s: the Sync Read timeout from the wire-time model [s].
        torque_on: torque was enabled and not switched off since.
    """

    def __init__(
        self,
        layout: ChainLayout,
        transport: Transport,
        timing: ReplyTiming,
        baud_bps: int,
        now_ns: Callable[[], int],
        frame: JointFrame,
    ) -> None:
        self.layout = layout
        self.transport = transport
        self.timing = timing
        self.baud_bps = baud_bps
        self._now_ns = now_ns
        self.frame = frame
        ids = layout.ids
        n = len(ids)
        self.motor_count = n
        block = layout.block
        self.request = SyncReadRequest(block.address, block.length, ids)
        self.joint_indices = layout.joint_indices
        self.slot = joint_slot(self.joint_indices)
        self._scattered = not isinstance(self.slot, slice)
        if not self._scattered:  # consecutive joints: decoded straight into the frame's places
            at = self.slot
            self.decoder = SyncReadDecoder(
                ids,
                block.length,
                layout.fields,
                out={
                    "position": frame.position_raw[at],
                    "velocity": frame.velocity_raw[at],
                    "current": frame.current_raw[at],
                },
                status_out=frame.status[at],
                error_out=frame.error[at],
            )
        else:
            self.decoder = self.request.decoder(layout.fields)
        self.reply_size = self.request.reply_size
        self.read_timeout_s = timing.reply_timeout_s(
            len(self.request.packet), self.reply_size, baud_bps, replies=n
        )
        # Stuffing adds at most one byte per three data bytes of every reply.
        self._max_stuffing = n * ((block.length + 4) // 3 + 1)
        self._rx = bytearray(self.reply_size + self._max_stuffing)
        self._rx_view = memoryview(self._rx)
        self._first_read = self._rx_view[: self.reply_size]
        self.decoder.bind(self._rx)  # the nominal decode's CRC ranges of _rx, made once
        goal = layout.goal_item
        enable = layout.motors[0].model.item("torque_enable")
        self._goal_encoder = SyncWriteEncoder(goal.address, goal.size, ids, signed=goal.signed)
        zero = bytes(goal.size)
        self._goal_zero = build_sync_write(goal.address, goal.size, [(i, zero) for i in ids])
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
        values = self.decoder.values
        # Scattered joints: the decoder's own arrays are copied into the frame's places.
        self._copies = (
            (values["position"], frame.position_raw),
            (values["velocity"], frame.velocity_raw),
            (values["current"], frame.current_raw),
            (self.decoder.status, frame.status),
            (self.decoder.error, frame.error),
        )
        self._goal = np.zeros(n, dtype=np.int64)
        self._goal_source: np.ndarray | None = None  # the goals array _goal_view is a view of
        self._goal_view = self._goal
        # Outgoing packets of one cycle: the (stuffed) goal Sync Write, torque on or off with
        # zero goals, the Sync Read request.
        capacity = 2 * (len(self._goal_zero) + n) + 2 * len(self._torque_on)
        self._tx = bytearray(capacity + len(self.request.packet))
        self._tx_view = memoryview(self._tx)
        self._tx_len = 0
        self.torque_on = False
        self._off_sent = False
        self._sent_ns = 0
        self.round_trip_ns = 0
        self.errors = self.timeouts = self.alerts = 0
        self.fresh = 0  # motors with fresh data in the last receive

    # --- read -------------------------------------------------------------------------------
    def _queue(self, packet: bytes | memoryview) -> None:
        """Append ``packet`` to what :meth:`send` writes next (preallocated, no allocation)."""
        start = self._tx_len
        end = start + len(packet)
        self._tx[start:end] = packet
        self._tx_len = end

    def send(self) -> None:
        """Write the queued packets in one go (one wake-up of the chain's other end)."""
        if self._tx_len:
            self.transport.write(self._tx_view[: self._tx_len])
            self._tx_len = 0

    def send_request(self) -> None:
        """Drop stale input and send the queued packets and this cycle's Sync Read."""
        self.transport.flush_input()
        self._queue(self.request.packet)
        self.send()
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

    def _read_replies(self, timeout_s: float) -> int:
        """Read and decode the replies; returns the number of fresh motors.

        ``timeout_s == 0`` takes only the bytes already waiting (``min_size`` 0), so that a
        serial port never sees another read timeout than the chain's own: pyserial
        reconfigures the port (tcsetattr, and flock for an exclusive port) on every change of
        its timeout, about 30 us on a pty and a USB control transfer on an adapter.
        """
        size = self.reply_size
        minimum = size if timeout_s > 0.0 else 0
        got = self.transport.read_into(self._first_read, minimum, timeout_s)
        fresh = self.decoder.decode(self._rx, got)
        wanted = size
        n = len(self.layout.motors)
        while fresh < n and got == wanted:  # every byte came in time: stuffing made it longer
            need = self._shortfall(got)
            if need <= 0:
                break
            wanted = got + need
            got += self.transport.read_into(
                self._rx_view[got:wanted], need if minimum else 0, timeout_s
            )
            fresh = self.decoder.decode(self._rx, got)
        return fresh

    def receive(self, timeout_s: float | None = None) -> None:
        """Read this chain's replies into the frame; this cycle's counts (module docstring).

        ``timeout_s`` [s] caps the wait (0: take what has arrived, the master's shared
        deadline has passed); the chain's own :attr:`read_timeout_s` otherwise.
        """
        limit = self.read_timeout_s if timeout_s is None else min(timeout_s, self.read_timeout_s)
        fresh = self._read_replies(limit)
        status = self.decoder.status
        n = status.shape[0]
        if fresh == n:
            self.timeouts = self.errors = 0
        else:
            self.timeouts = status.tobytes().count(MotorStatus.TIMEOUT)
            self.errors = n - fresh - self.timeouts
        self.fresh = fresh
        self.alerts = self.decoder.alerts
        if self._scattered:  # else the decoder wrote the frame's places
            for src, dst in self._copies:
                dst[self.slot] = src
        self.round_trip_ns = self._now_ns() - self._sent_ns

    def read_hardware_error(self, motor: int) -> int:
        """Hardware Error Status of the chain's ``motor``-th motor (:data:`ALERT_UNREAD` if it
        cannot be read, or reads 0 although the motor reports an alert)."""
        transport, decoder = self.transport, self._hes_decoders[motor]
        request = self._hes_requests[motor]
        transport.flush_input()
        transport.write(request)
        size = _STATUS_OVERHEAD + 1
        timeout = self.timing.reply_timeout_s(len(request), size, self.baud_bps)
        got = transport.read_into(memoryview(self._hes_rx)[:size], size, timeout)
        if decoder.decode(self._hes_rx, got) and decoder.status[0] in (_OK, _ALERT):
            return int(decoder.field("status")[0]) or ALERT_UNREAD
        return ALERT_UNREAD

    # --- write ------------------------------------------------------------------------------
    def write(self, goal_raw: np.ndarray, mode: CommandMode) -> None:
        """Send the command: by ``mode``; ``goal_raw`` is the frame's raw goals (joint order).

        * CURRENT: one Sync Write of the goals; the first CURRENT cycle after torque off then
          enables torque (goals first, so the motors start from this cycle's goal, not a
          stale one).
        * DAMP: the same Sync Write of the (damping) goals; torque is left as it is.
        * TORQUE_OFF: goal 0 and Torque Enable 0 to every motor, once after torque was on (or
          at the first cycle); nothing in the cycles after.

        The packets are queued: :meth:`send` (or :meth:`send_request`, with the next Sync
        Read behind them) writes them.
        """
        if mode == CommandMode.TORQUE_OFF:
            if self.torque_on or not self._off_sent:
                self._queue(self._goal_zero)
                self._queue(self._torque_off)
                self.torque_on = False
                self._off_sent = True
            return
        if self._scattered:
            values = goal_raw.take(self.slot, out=self._goal)  # np.take without its wrapper
        elif goal_raw is self._goal_source:  # the frame's goals, every cycle: one view of them
            values = self._goal_view
        else:
            values = self._goal_view = goal_raw[self.slot]
            self._goal_source = goal_raw
        self._queue(self._goal_encoder.encode(values))
        if mode == CommandMode.CURRENT and not self.torque_on:
            self._queue(self._torque_on)
            self.torque_on = True
            self._off_sent = False
