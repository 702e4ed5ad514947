"""Reading status packets for one request from a Transport, with the protocol's stream parser.

:class:`ReplyReader` reads into one preallocated buffer and feeds the bytes to
:class:`protocol.dxl.StreamParser`, which drops garbage and resynchronises. Waiting is only
through the transport's read timeout, in two steps per reply: first the 11 bytes of the
shortest status packet (so an error-only reply never waits for data that will not come), then
exactly the bytes the packet's LEN still announces (with a timeout for just those bytes).

Outcome for motor ``dxl_id``: its status packet; or :class:`CorruptReplyError` (bytes came but
no valid reply: a CRC mismatch in a packet from that ID fails at once, garbage or a truncated
packet fail at the timeout, naming the bytes); or :class:`NoReplyError` (nothing, or only
unrelated packets such as the echo of our own instruction on ``loop://``).
"""

from __future__ import annotations

from firmware_py.bus.errors import BusArgumentError, CorruptReplyError, NoReplyError
from firmware_py.bus.timing import MIN_STATUS_SIZE
from protocol.dxl import Discard, DiscardReason, Packet, StreamParser
from protocol.dxl.packet import FastReply
from protocol.transport import Transport

_HEADER = b"\xff\xff\xfd\x00"
_LEN_END = 7  # bytes up to and including LEN


class ReplyReader:
    """Status packets of one request at a time; ``capacity`` [bytes] bounds its replies."""

    def __init__(self, transport: Transport, capacity: int = 8192) -> None:
        if capacity < MIN_STATUS_SIZE:
            raise BusArgumentError(f"reply buffer of {capacity} bytes is too small")
        self.transport = transport
        self._buf = bytearray(capacity)
        self._view = memoryview(self._buf)
        self._parser = StreamParser()
        self._pending: list[Packet | FastReply | Discard] = []
        self._received = 0

    @property
    def received(self) -> bytes:
        """Every byte read since :meth:`start` (for error messages and tests)."""
        return bytes(self._view[: self._received])

    def start(self) -> None:
        """Forget the previous exchange and drop stale input; call before writing a request."""
        self.transport.flush_input()
        self._parser.reset()
        self._pending.clear()
        self._received = 0

    def _missing(self) -> int:
        """Bytes still needed to complete the candidate packet the parser is holding."""
        held = self._parser.buffered
        if held >= _LEN_END:
            tail = self._view[self._received - held : self._received]
            if tail[:4] == _HEADER:
                return max(1, _LEN_END + (tail[5] | tail[6] << 8) - held)
        return max(1, MIN_STATUS_SIZE - held)

    def _read(self, dxl_id: int, need: int, timeout_s: float) -> bool:
        """Read ``need`` more bytes and parse them; False if the read timed out short."""
        start = self._received
        if start + need > len(self._buf):
            raise CorruptReplyError(
                dxl_id, f"more than {len(self._buf)} bytes without the reply", self.received
            )
        n = self.transport.read_into(self._view[start : start + need], need, timeout_s)
        self._received += n
        if n:
            self._pending.extend(self._parser.feed(self._view[start : start + n]))
        return n == need

    def status(
        self, dxl_id: int, first_timeout_s: float, byte_time_s: float, margin_s: float
    ) -> Packet:
        """The next status packet from ``dxl_id``; timeouts as in the module docstring [s].

        ``first_timeout_s`` bounds the wait for the first 11 bytes; each later read waits
        ``need * byte_time_s + margin_s`` for the ``need`` bytes the packet still lacks.
        """
        start, garbage0 = self._received, self._parser.stats.garbage_bytes
        discards: list[Discard] = []
        unrelated = 0
        first, flushed = True, False
        while True:
            while self._pending:
                item = self._pending.pop(0)
                if isinstance(item, Discard):
                    if item.reason is DiscardReason.CRC_MISMATCH and item.raw[4:5] == bytes(
                        (dxl_id,)
                    ):
                        why = item.detail.removeprefix(f"ID {dxl_id}: ")
                        raise CorruptReplyError(dxl_id, why, self.received[start:])
                    discards.append(item)
                elif isinstance(item, Packet) and item.is_status and item.dxl_id == dxl_id:
                    return item
                else:
                    unrelated += 1
            if flushed:
                break
            need = self._missing()
            timeout = first_timeout_s if first else need * byte_time_s + margin_s
            first = False
            if not self._read(dxl_id, need, timeout):
                self._pending.extend(self._parser.flush())
                flushed = True
        data = self.received[start:]
        garbage = self._parser.stats.garbage_bytes - garbage0
        if discards or garbage:
            reasons = [f"{d.reason.value} {d.detail}".strip() for d in discards]
            why = "; ".join(reasons) or f"{garbage} bytes of garbage, no status packet"
            raise CorruptReplyError(dxl_id, why, data)
        detail = f"dropped {unrelated} unrelated packet(s)" if unrelated else ""
        raise NoReplyError(dxl_id, first_timeout_s, detail)

    def window(
        self, dxl_id: int, max_bytes: int, timeout_s: float
    ) -> tuple[list[Packet], list[Discard]]:
        """Listen for ``timeout_s`` [s] (or until ``max_bytes`` came); status packets and discards.

        One blocking read for the whole window (a broadcast ping, whose repliers are unknown);
        ``dxl_id`` is the request's (0xFE) for error messages.
        """
        size = min(max_bytes, len(self._buf) - self._received)
        if size > 0:
            self._read(dxl_id, size, timeout_s)
        self._pending.extend(self._parser.flush())
        packets = [p for p in self._pending if isinstance(p, Packet) and p.is_status]
        discards = [d for d in self._pending if isinstance(d, Discard)]
        self._pending.clear()
        return packets, discards
