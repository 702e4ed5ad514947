"""How long to wait for a reply: the wire-time model of a request/response exchange.

A byte is 10 bit times on the wire (8N1 plus the start bit, dynamixel.md §1.1), so ``n`` bytes
take ``n * 10 / baud`` seconds. A device starts its reply ``return_delay_s`` after the end of
the request (Return Delay Time, 2 us per LSB, 500 us by default on PRO motors) plus its own
turnaround (undocumented for PRO; budgeted). ``margin_s`` covers the USB adapter, the OS and
the emulator process: use :func:`firmware_py.bus.latency.reply_margin_s` for an FTDI adapter
(twice its latency timer plus 2 ms). Every figure is configurable.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Bytes of the shortest status packet: header (4), ID, LEN (2), INST, ERR, CRC (2).
MIN_STATUS_SIZE = 11
#: Bytes of an instruction packet without parameters: header (4), ID, LEN (2), INST, CRC (2).
INSTRUCTION_OVERHEAD = 10


@dataclass(frozen=True)
class ReplyTiming:
    """The reply-time model (all times in seconds).

    ``bits_per_byte``: bit times per byte on the wire; ``return_delay_s``: the motors' Return
    Delay Time; ``turnaround_s``: device processing before its return delay starts (a budget,
    unmeasured on PRO); ``margin_s``: slack for adapter, OS and scheduling; ``window_s``:
    how long a broadcast ping listens (``None``: every ID 0..252 answering in turn).
    """

    bits_per_byte: int = 10
    return_delay_s: float = 500e-6
    turnaround_s: float = 100e-6
    margin_s: float = 0.020
    window_s: float | None = None

    def byte_time_s(self, baud_bps: int) -> float:
        """Seconds one byte takes at ``baud_bps``."""
        return self.bits_per_byte / baud_bps

    def wire_time_s(self, n_bytes: int, baud_bps: int) -> float:
        """Seconds ``n_bytes`` take on the wire at ``baud_bps``."""
        return n_bytes * self.bits_per_byte / baud_bps

    def reply_timeout_s(
        self, request_bytes: int, reply_bytes: int, baud_bps: int, replies: int = 1
    ) -> float:
        """Wait for ``replies`` status packets of ``reply_bytes`` in all after a request.

        ``wire(request + reply) + replies * (return delay + turnaround) + margin``: in a Sync
        Read every responder waits its own return delay (dynamixel.md §4.1).
        """
        wire = self.wire_time_s(request_bytes + reply_bytes, baud_bps)
        return wire + replies * (self.return_delay_s + self.turnaround_s) + self.margin_s

    def rest_timeout_s(self, n_bytes: int, baud_bps: int) -> float:
        """Wait for the remaining ``n_bytes`` of a reply that has started arriving."""
        return self.wire_time_s(n_bytes, baud_bps) + self.margin_s

    def broadcast_window_s(self, baud_bps: int, devices: int = 253) -> float:
        """How long a broadcast ping listens: ``window_s``, or ``devices`` replies in turn."""
        if self.window_s is not None:
            return self.window_s
        per_device = self.wire_time_s(14, baud_bps) + self.return_delay_s + self.turnaround_s
        return (
            self.wire_time_s(INSTRUCTION_OVERHEAD, baud_bps)
            + devices * per_device
            + (self.margin_s)
        )
