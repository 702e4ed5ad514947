"""The wire-time model of an RS-485 chain: bytes, baud rate, return delays.

A byte is 10 bit times (8N1 plus the start bit, dynamixel.md 4.1), so ``n`` bytes take
``n * 10 / baud`` seconds. A transaction is the instruction on the wire, then for each
responder in turn its Return Delay Time (plus turnaround) and its reply. In a Fast Sync/Bulk
Read only the first responder's delay counts by default (the claim in dynamixel.md 4.1 [?];
``fast_delay_compounds`` makes every responder wait). No USB, OS or host time is included.

:class:`Transaction` is the record the chain keeps of every instruction it executed, with
each reply's start and end on the simulated wire (seconds from the first instruction byte).
Both records are named tuples (immutable; a few are made every bus cycle).
The pure helpers reproduce the reference figures of dynamixel.md 4.2 (e.g. Sync Write of a
2-byte goal to 20 IDs: 74 B; Sync Read L=12 of 20 IDs: 34 + 460 B; together 5.68 ms at 1 Mbps).
"""

from __future__ import annotations

from typing import NamedTuple

BITS_PER_BYTE = 10
#: Bytes of an instruction packet besides its parameters (header 4, ID, LEN 2, INST, CRC 2).
INSTRUCTION_OVERHEAD = 10
#: Bytes of a status packet besides its data (the above plus ERR).
STATUS_OVERHEAD = 11
#: Bytes of a fast reply besides its segments (header 4, ID, LEN 2, INST; the final CRC is
#: the last segment's).
FAST_REPLY_OVERHEAD = 8


def byte_time_s(baud_bps: int) -> float:
    """Seconds one byte takes on the wire at ``baud_bps``."""
    return BITS_PER_BYTE / baud_bps


def bytes_time_s(count: int, baud_bps: int) -> float:
    """Seconds ``count`` bytes take on the wire at ``baud_bps``."""
    return count * BITS_PER_BYTE / baud_bps


def sync_write_size(motors: int, length: int) -> int:
    """Bytes of a Sync Write of ``length`` data bytes to ``motors`` IDs (no stuffing)."""
    return INSTRUCTION_OVERHEAD + 4 + motors * (1 + length)


def sync_read_sizes(motors: int, length: int, *, fast: bool = False) -> tuple[int, int]:
    """``(instruction bytes, total reply bytes)`` of a (Fast) Sync Read (no stuffing)."""
    request = INSTRUCTION_OVERHEAD + 4 + motors
    if fast:
        return request, FAST_REPLY_OVERHEAD + motors * (length + 4)
    return request, motors * (STATUS_OVERHEAD + length)


class Reply(NamedTuple):
    """One reply on the wire: who sent it, its bytes, start/end [s] from the request start."""

    dxl_id: int
    data: bytes
    start_s: float
    end_s: float


class Transaction(NamedTuple):
    """One executed instruction: ``instruction`` code, the packet's ``dxl_id``, the size of
    the request, the replies in wire order, and ``duration_s`` [s] from the first request byte
    to the last reply byte (the request alone when nobody answers)."""

    instruction: int
    dxl_id: int
    request_bytes: int
    replies: tuple[Reply, ...]
    duration_s: float

    @property
    def reply_bytes(self) -> int:
        """Bytes sent back by all responders."""
        return sum(len(r.data) for r in self.replies)

    @property
    def responders(self) -> tuple[int, ...]:
        """IDs that answered, in wire order."""
        return tuple(r.dxl_id for r in self.replies)


class WireClock:
    """Builds the reply timeline of one transaction (a helper of the chain)."""

    def __init__(self, request_bytes: int, baud_bps: int) -> None:
        self.byte_s = byte_time_s(baud_bps)
        self.now_s = request_bytes * self.byte_s
        self.replies: list[Reply] = []

    def reply(self, dxl_id: int, data: bytes, delay_s: float, pauses_s: float = 0.0) -> None:
        """Append a reply starting ``delay_s`` [s] after the previous bytes ended.

        ``pauses_s`` [s]: idle time inside the reply (a fast reply whose later contributors
        wait their own delay, or a delayed segment), added to its end.
        """
        start = self.now_s + delay_s
        self.now_s = start + len(data) * self.byte_s + pauses_s
        self.replies.append(Reply(dxl_id, data, start, self.now_s))
