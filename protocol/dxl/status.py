"""Status (reply) packets: builders for the device side, splitting and checking for the host.

* :func:`build_status` — an ordinary status packet ``... 55 ERR data CRC``, stuffed.
* :func:`build_fast_reply` — the combined Fast Sync/Fast Bulk Read reply (dynamixel.md §1.9):
  ``FF FF FD 00 FE LEN 55`` then per device ``ERR ID DATA CRC``, where each segment CRC is the
  running CRC-16 of every byte from the first header FF to just before it; never stuffed.
  LEN = 1 + sum(len(data) + 4).
* :func:`split_fast_reply` — the segments of a received fast reply, given the data lengths asked
  for, each with its CRC checked independently (see the function).
* :func:`raise_for_status` — raise the device error a parsed status packet reports.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from protocol.dxl.constants import (
    BROADCAST_ID,
    MAX_LENGTH,
    PACKET_START,
    PREFIX_SIZE,
    STATUS_INSTRUCTION,
    BytesLike,
)
from protocol.dxl.crc import crc16
from protocol.dxl.errors import DxlArgumentError, FastReplyError, raise_for_error_byte
from protocol.dxl.packet import FastReply, FastSegment, Packet, check_id, frame

#: Bytes of one fast-reply segment besides its data: ERR, ID and the two CRC bytes.
SEGMENT_OVERHEAD = 4


def _error_byte(error: int, dxl_id: int) -> int:
    if not isinstance(error, int) or not 0 <= error <= 0xFF:
        raise DxlArgumentError(f"ID {dxl_id}: ERR {error!r} is not a byte", dxl_id=dxl_id)
    return error


def build_status(
    dxl_id: int, error: int = 0, data: BytesLike = b"", *, stuff: bool = True
) -> bytes:
    """Status packet from ``dxl_id`` (0..252) with ERR byte ``error`` and ``data`` bytes."""
    check_id(dxl_id, broadcast=False)
    payload = bytes((_error_byte(error, dxl_id),)) + bytes(data)
    return frame(dxl_id, STATUS_INSTRUCTION, payload, stuff=stuff)


def build_fast_reply(segments: Iterable[tuple[int, int, BytesLike]]) -> bytes:
    """The combined reply to a Fast Sync/Bulk Read: ``(id, error, data)`` per device, in order.

    For a Fast Sync Read every ``data`` has the requested length; for a Fast Bulk Read each has
    its item's length. IDs must be 0..252 and distinct.
    """
    parts = [(dxl_id, error, bytes(data)) for dxl_id, error, data in segments]
    if not parts:
        raise DxlArgumentError("a fast reply needs at least one segment")
    seen: set[int] = set()
    for dxl_id, _, _ in parts:
        check_id(dxl_id, broadcast=False)
        if dxl_id in seen:
            raise DxlArgumentError(f"ID {dxl_id} has two segments", dxl_id=dxl_id)
        seen.add(dxl_id)
    length = 1 + sum(len(data) + SEGMENT_OVERHEAD for _, _, data in parts)
    if length > MAX_LENGTH:
        raise DxlArgumentError(f"fast reply LEN {length} exceeds the maximum {MAX_LENGTH}")
    out = bytearray(PACKET_START)
    out += bytes((BROADCAST_ID, length & 0xFF, length >> 8, STATUS_INSTRUCTION))
    crc = 0
    done = 0
    for dxl_id, error, data in parts:
        out.append(_error_byte(error, dxl_id))
        out.append(dxl_id)
        out += data
        # Running CRC: continue the register over the bytes added since the last segment CRC,
        # which includes that CRC's own two bytes.
        crc = crc16(out, done, len(out), crc)
        done = len(out)
        out += bytes((crc & 0xFF, crc >> 8))
    return bytes(out)


def split_fast_reply(raw: BytesLike, data_lengths: Sequence[int]) -> tuple[FastSegment, ...]:
    """Segments of a fast reply whose devices were asked for ``data_lengths`` bytes each.

    Raises :class:`FastReplyError` if the packet's size does not fit the lengths. Each segment
    CRC is checked on its own: the CRC register after a segment's CRC position equals that CRC,
    so checking segment *k* continues from the *received* CRC of segment *k - 1*. A corrupted
    byte thus marks only the segment it is in (and the next one if it hit a CRC byte). The last
    segment's CRC is the ordinary packet CRC.
    """
    data = bytes(raw)
    expected = PREFIX_SIZE + 1 + sum(n + SEGMENT_OVERHEAD for n in data_lengths)
    if not data_lengths or len(data) != expected or not data.startswith(PACKET_START):
        raise FastReplyError(
            f"fast reply of {len(data)} bytes does not hold segments of {list(data_lengths)} "
            f"data bytes ({expected} bytes expected)",
            data=data,
        )
    segments = []
    at = PREFIX_SIZE + 1
    crc_from, register = 0, 0
    for size in data_lengths:
        crc_at = at + 2 + size
        received = data[crc_at] | data[crc_at + 1] << 8
        computed = crc16(data, crc_from, crc_at, register)
        segments.append(
            FastSegment(
                dxl_id=data[at + 1],
                error=data[at],
                data=data[at + 2 : crc_at],
                crc=received,
                crc_ok=received == computed,
            )
        )
        crc_from, register = crc_at, received
        at = crc_at + 2
    return tuple(segments)


def split_reply(reply: FastReply, data_lengths: Sequence[int]) -> FastReply:
    """``reply`` with its segments filled in (see :func:`split_fast_reply`)."""
    return FastReply(raw=reply.raw, segments=split_fast_reply(reply.raw, data_lengths))


def raise_for_status(packet: Packet | FastSegment) -> None:
    """Raise the :class:`protocol.dxl.errors.StatusError` that ``packet``'s ERR byte reports.

    Returns if the ERR byte is 0. For an instruction packet (no ERR byte) it does nothing.
    """
    error = packet.error
    if not error:
        return
    raw = packet.raw if isinstance(packet, Packet) else packet.data
    raise_for_error_byte(packet.dxl_id, error, raw)
