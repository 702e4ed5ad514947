"""Incremental stream parser for both directions of a Protocol 2.0 bus.

Feed it bytes in any chunking; it returns what it completed, in stream order:

* :class:`protocol.dxl.packet.Packet` — instruction packets (the emulator's side) and status
  packets (the host's side); a multi-drop bus carries both, the caller filters;
* :class:`protocol.dxl.packet.FastReply` — a status packet from ID 0xFE, which only a Fast
  Sync/Bulk Read reply can be; it is not unstuffed. Its segments are split and CRC-checked if the
  caller said what to expect (:meth:`StreamParser.expect_fast_reply`, the host knows it sent a
  fast read), else ``segments`` is empty (split later with ``status.split_fast_reply``);
* :class:`Discard` — a rejected candidate (a header ``FF FF FD 00`` whose ID, LEN, CRC,
  stuffing or fast layout is wrong, or that was still incomplete at :meth:`StreamParser.flush`).

Hostile input never raises: every problem becomes a :class:`Discard` or counted garbage.

Resynchronisation: after a rejected candidate the parser moves on by *one* byte from its first
header byte, so a valid packet that starts inside the rejected span (a corrupt or truncated
packet followed by a good one) is still found. A header whose LEN points past the bytes received
so far holds the parser until more bytes arrive (then the CRC decides) or until
:meth:`StreamParser.flush`, which the owner calls when the line has been idle longer than the
inter-byte timeout (1.5 ms on a device, dynamixel.md §1.1) or when a read times out.

Stuffing: bodies are unstuffed with the stream-correct rule. With ``lenient_stuffing`` (default)
a body in which some ``FF FF FD`` is not followed by ``FD`` is taken as sent (``raw_body`` is set
on the packet): that is how the Python SDK 4.1.0 sends instructions (LEN-framed, CRC over the
bytes as sent; dynamixel.md §2 packet #7). The one ambiguity: an unstuffed sender's data
``FF FF FD FD`` is read as a stuffed ``FF FF FD``. With ``lenient_stuffing=False`` such bodies
are discarded as ``BAD_STUFFING``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from enum import StrEnum

from protocol.dxl.constants import (
    BROADCAST_ID,
    HEADER,
    MAX_ID,
    MAX_LENGTH,
    MIN_FAST_REPLY_LENGTH,
    MIN_INSTRUCTION_LENGTH,
    MIN_STATUS_LENGTH,
    OVERHEAD_SIZE,
    STATUS_INSTRUCTION,
    BytesLike,
)
from protocol.dxl.crc import crc16
from protocol.dxl.errors import DxlArgumentError, FastReplyError, MalformedPacketError
from protocol.dxl.packet import FastReply, Packet, packet_from_frame
from protocol.dxl.status import split_fast_reply


class DiscardReason(StrEnum):
    """Why a candidate packet was rejected."""

    BAD_ID = "bad_id"  # ID 0xFD or 0xFF
    BAD_LENGTH = "bad_length"  # LEN below the minimum for its kind or above the maximum
    CRC_MISMATCH = "crc_mismatch"
    BAD_STUFFING = "bad_stuffing"  # strict mode: FF FF FD without the stuffing FD
    BAD_FAST_REPLY = "bad_fast_reply"  # fast reply that does not fit the expected segments
    TRUNCATED = "truncated"  # still incomplete at flush()


@dataclass(frozen=True, slots=True)
class Discard:
    """A rejected candidate: ``offset`` is its first byte's position in the whole stream fed."""

    reason: DiscardReason
    offset: int
    raw: bytes
    detail: str


@dataclass(slots=True)
class ParserStats:
    """Counters since the parser was made; ``garbage_bytes`` counts bytes outside packets."""

    packets: int = 0
    garbage_bytes: int = 0
    bad_id: int = 0
    bad_length: int = 0
    crc_mismatch: int = 0
    bad_stuffing: int = 0
    bad_fast_reply: int = 0
    truncated: int = 0

    def as_dict(self) -> dict[str, int]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


Item = Packet | FastReply | Discard

_NEED_MORE = -1
_NOT_HEADER = -2


def _partial_header(buf: bytearray) -> int:
    """How many trailing bytes of ``buf`` could begin a header (``FF`` or ``FF FF``)."""
    if buf.endswith(b"\xff\xff"):
        return 2
    return 1 if buf.endswith(b"\xff") else 0


class StreamParser:
    """Incremental parser; see the module docstring. Not thread-safe (one bus, one thread)."""

    def __init__(self, *, max_length: int = MAX_LENGTH, lenient_stuffing: bool = True) -> None:
        if not MIN_STATUS_LENGTH <= max_length <= 0xFFFF:
            raise DxlArgumentError(f"max_length {max_length} out of range 4..65535")
        self.max_length = max_length
        self.lenient_stuffing = lenient_stuffing
        self.stats = ParserStats()
        self._buf = bytearray()
        self._base = 0  # stream offset of _buf[0]
        self._fast_lengths: tuple[int, ...] | None = None

    @property
    def buffered(self) -> int:
        """Bytes held back, waiting for the rest of a packet."""
        return len(self._buf)

    def expect_fast_reply(self, data_lengths: Sequence[int]) -> None:
        """Split the next fast reply into segments of these data lengths (one per device)."""
        lengths = tuple(int(n) for n in data_lengths)
        if not lengths or min(lengths) < 0:
            raise DxlArgumentError(f"fast reply data lengths {list(data_lengths)} are invalid")
        self._fast_lengths = lengths

    def reset(self) -> None:
        """Drop buffered bytes and any fast-reply expectation (statistics are kept)."""
        self.stats.garbage_bytes += len(self._buf)
        self._base += len(self._buf)
        self._buf.clear()
        self._fast_lengths = None

    def feed(self, data: BytesLike) -> list[Item]:
        """Add received bytes; return the packets and discards completed by them."""
        self._buf += data
        return self._parse(final=False)

    def flush(self) -> list[Item]:
        """End of a burst: whatever is incomplete is discarded as truncated; buffer emptied."""
        return self._parse(final=True)

    def _examine(self, pos: int) -> tuple[int, DiscardReason | None, str]:
        """Look at a header at ``pos``: (packet size | _NEED_MORE | _NOT_HEADER, reason, why)."""
        buf = self._buf
        have = len(buf) - pos
        if have < 4:
            return _NEED_MORE, None, ""
        if buf[pos + 3] != 0:
            return _NOT_HEADER, None, ""  # FF FF FD FD is stuffing, anything else not a header
        if have < 5:
            return _NEED_MORE, None, ""
        dxl_id = buf[pos + 4]
        if dxl_id > MAX_ID and dxl_id != BROADCAST_ID:
            return 5, DiscardReason.BAD_ID, f"ID 0x{dxl_id:02X}"
        if have < 7:
            return _NEED_MORE, None, ""
        length = buf[pos + 5] | buf[pos + 6] << 8
        if not MIN_INSTRUCTION_LENGTH <= length <= self.max_length:
            return 7, DiscardReason.BAD_LENGTH, f"ID {dxl_id}: LEN {length}"
        if have < 8:
            return _NEED_MORE, None, ""
        if buf[pos + 7] == STATUS_INSTRUCTION:
            minimum = MIN_FAST_REPLY_LENGTH if dxl_id == BROADCAST_ID else MIN_STATUS_LENGTH
            if length < minimum:
                return 8, DiscardReason.BAD_LENGTH, f"ID {dxl_id}: status LEN {length}"
        total = OVERHEAD_SIZE + length
        if have < total:
            return _NEED_MORE, None, ""
        received = buf[pos + total - 2] | buf[pos + total - 1] << 8
        computed = crc16(buf, pos, pos + total - 2)
        if received != computed:
            why = f"ID {dxl_id}: CRC 0x{received:04X} received, 0x{computed:04X} computed"
            return total, DiscardReason.CRC_MISMATCH, why
        return total, None, ""

    def _decode(self, raw: bytes, offset: int) -> Item:
        """Packet fields of a frame with good CRC, or the discard for a malformed one."""
        try:
            item = packet_from_frame(raw, lenient=self.lenient_stuffing)
        except MalformedPacketError as exc:
            return Discard(DiscardReason.BAD_STUFFING, offset, raw, str(exc))
        if isinstance(item, FastReply) and self._fast_lengths is not None:
            lengths, self._fast_lengths = self._fast_lengths, None
            try:
                return FastReply(raw=raw, segments=split_fast_reply(raw, lengths))
            except FastReplyError as exc:
                return Discard(DiscardReason.BAD_FAST_REPLY, offset, raw, str(exc))
        return item

    def _emit(self, item: Item, out: list[Item]) -> None:
        out.append(item)
        if isinstance(item, Discard):
            setattr(self.stats, item.reason.value, getattr(self.stats, item.reason.value) + 1)
        else:
            self.stats.packets += 1

    def _parse(self, *, final: bool) -> list[Item]:
        out: list[Item] = []
        buf = self._buf
        pos = 0
        while True:
            hit = buf.find(HEADER, pos)
            if hit < 0:
                keep = 0 if final else _partial_header(buf)
                stop = max(pos, len(buf) - keep)
                self.stats.garbage_bytes += stop - pos
                pos = stop
                break
            self.stats.garbage_bytes += hit - pos
            pos = hit
            size, reason, why = self._examine(pos)
            offset = self._base + pos
            if size == _NEED_MORE:
                if not final:
                    break
                self._emit(Discard(DiscardReason.TRUNCATED, offset, bytes(buf[pos:]), why), out)
            elif size == _NOT_HEADER:
                pass
            elif reason is not None:
                self._emit(Discard(reason, offset, bytes(buf[pos : pos + size]), why), out)
            else:
                # A frame with a good CRC is real even if malformed: skip all of it.
                self._emit(self._decode(bytes(buf[pos : pos + size]), offset), out)
                pos += size
                continue
            # Resynchronise one byte after the rejected header.
            self.stats.garbage_bytes += 1
            pos += 1
        del buf[:pos]
        self._base += pos
        return out
