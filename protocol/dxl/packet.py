"""Packet framing: build a frame from fields, and decode one complete frame into fields.

A frame is ``FF FF FD 00 | ID | LEN_L LEN_H | INST | payload... | CRC_L CRC_H`` where LEN counts
INST, the (stuffed) payload and the CRC (dynamixel.md §1.2). For status packets the payload is
ERR followed by the data. Parsed packets are frozen dataclasses that keep the raw bytes.
"""

from __future__ import annotations

from dataclasses import dataclass

from protocol.dxl.constants import (
    BROADCAST_ID,
    MAX_ID,
    MAX_LENGTH,
    MIN_FAST_REPLY_LENGTH,
    MIN_INSTRUCTION_LENGTH,
    MIN_STATUS_LENGTH,
    OVERHEAD_SIZE,
    PACKET_START,
    PREFIX_SIZE,
    STATUS_INSTRUCTION,
    BytesLike,
)
from protocol.dxl.crc import crc16
from protocol.dxl.errors import (
    ChecksumMismatchError,
    DxlArgumentError,
    MalformedPacketError,
    StuffingError,
)
from protocol.dxl.stuffing import stuff as stuff_region
from protocol.dxl.stuffing import unstuff, unstuff_lenient


@dataclass(frozen=True, slots=True)
class Packet:
    """One instruction or status packet as parsed.

    ``error`` is the ERR byte of a status packet and ``None`` for an instruction packet;
    ``params`` are the unstuffed bytes after INST (status: after ERR); ``raw`` is the packet as
    received (stuffed, header to CRC). ``raw_body`` is True when the body carried an
    ``FF FF FD`` without the stuffing ``FD`` and was taken as sent (the Python SDK's form).
    """

    dxl_id: int
    instruction: int
    error: int | None
    params: bytes
    raw: bytes
    raw_body: bool = False

    @property
    def is_status(self) -> bool:
        """True for a status (reply) packet."""
        return self.instruction == STATUS_INSTRUCTION


@dataclass(frozen=True, slots=True)
class FastSegment:
    """One device's part of a Fast Sync/Bulk Read reply: ``ERR ID DATA CRC``.

    ``crc`` is the received segment CRC; ``crc_ok`` tells whether it equals the running CRC-16
    from the packet's first header byte to just before it.
    """

    dxl_id: int
    error: int
    data: bytes
    crc: int
    crc_ok: bool


@dataclass(frozen=True, slots=True)
class FastReply:
    """A Fast Sync/Bulk Read reply (ID 0xFE, INST 0x55, never stuffed), final CRC checked.

    ``segments`` is empty until the reply is split with the data lengths that were asked for
    (:func:`protocol.dxl.status.split_fast_reply`, or a parser told what to expect).
    """

    raw: bytes
    segments: tuple[FastSegment, ...] = ()

    @property
    def dxl_id(self) -> int:
        return BROADCAST_ID

    @property
    def instruction(self) -> int:
        return STATUS_INSTRUCTION

    @property
    def params(self) -> bytes:
        """Everything between INST and the final CRC (all segments, final CRC excluded)."""
        return self.raw[PREFIX_SIZE + 1 : -2]


def check_id(dxl_id: int, *, broadcast: bool) -> None:
    """Raise :class:`DxlArgumentError` unless ``dxl_id`` is 0..252 (or 0xFE when allowed)."""
    if not isinstance(dxl_id, int) or isinstance(dxl_id, bool):
        raise DxlArgumentError(f"ID must be an int, got {dxl_id!r}")
    if 0 <= dxl_id <= MAX_ID or (broadcast and dxl_id == BROADCAST_ID):
        return
    allowed = "0..252 or 0xFE (broadcast)" if broadcast else "0..252"
    raise DxlArgumentError(f"ID {dxl_id} out of range ({allowed})", dxl_id=dxl_id)


def frame(
    dxl_id: int,
    instruction: int,
    payload: BytesLike = b"",
    *,
    stuff: bool = True,
    max_length: int = MAX_LENGTH,
) -> bytes:
    """A complete packet: header, ``dxl_id``, LEN, ``instruction``, ``payload``, CRC.

    With ``stuff`` (the spec) the region INST..payload is byte-stuffed and LEN counts the
    stuffed bytes; ``stuff=False`` reproduces the Python SDK's unstuffed packets. Raises
    :class:`DxlArgumentError` if LEN would exceed ``max_length`` (receivers drop such packets).
    """
    check_id(dxl_id, broadcast=True)
    if not 0 <= instruction <= 0xFF:
        raise DxlArgumentError(f"instruction 0x{instruction:X} is not a byte", dxl_id=dxl_id)
    region = bytes((instruction,)) + bytes(payload)
    if stuff:
        region = stuff_region(region)
    length = len(region) + 2
    if length > max_length:
        raise DxlArgumentError(
            f"packet LEN {length} exceeds the maximum {max_length}", dxl_id=dxl_id
        )
    out = bytearray(PACKET_START)
    out += bytes((dxl_id, length & 0xFF, length >> 8))
    out += region
    crc = crc16(out)
    out += bytes((crc & 0xFF, crc >> 8))
    return bytes(out)


def packet_from_frame(raw: bytes, *, lenient: bool = True) -> Packet | FastReply:
    """Fields of a frame whose framing and CRC are already known good.

    A status packet from ID 0xFE is a Fast Sync/Bulk Read reply and is not unstuffed. Other
    bodies are unstuffed with the stream-correct rule; a body that is not validly stuffed is
    taken as sent when ``lenient`` (the Python SDK's unstuffed instructions) and raises
    :class:`protocol.dxl.errors.StuffingError` otherwise.
    """
    dxl_id = raw[4]
    instruction = raw[PREFIX_SIZE]
    if instruction == STATUS_INSTRUCTION and dxl_id == BROADCAST_ID:
        return FastReply(raw=raw)
    region = raw[PREFIX_SIZE:-2]
    raw_body = False
    if lenient:
        body, raw_body = unstuff_lenient(region)
    else:
        try:
            body = unstuff(region)
        except StuffingError as exc:
            offset = PREFIX_SIZE + (exc.offset or 0)
            message = f"ID {dxl_id}: {exc}"
            raise StuffingError(message, dxl_id=dxl_id, data=raw, offset=offset) from None
    if instruction == STATUS_INSTRUCTION:
        if len(body) < 2:
            raise MalformedPacketError(
                f"ID {dxl_id}: status packet without ERR byte", dxl_id=dxl_id, data=raw
            )
        return Packet(dxl_id, instruction, body[1], body[2:], raw, raw_body)
    return Packet(dxl_id, instruction, None, body[1:], raw, raw_body)


def decode_packet(
    data: BytesLike, *, lenient: bool = True, max_length: int = MAX_LENGTH
) -> Packet | FastReply:
    """Decode exactly one complete packet; raise :class:`MalformedPacketError` if it is not one."""
    raw = bytes(data)
    if len(raw) < OVERHEAD_SIZE + MIN_INSTRUCTION_LENGTH or not raw.startswith(PACKET_START):
        raise MalformedPacketError("not a packet: missing FF FF FD 00 header", data=raw, offset=0)
    dxl_id = raw[4]
    if dxl_id > MAX_ID and dxl_id != BROADCAST_ID:
        raise MalformedPacketError(f"invalid ID 0x{dxl_id:02X}", dxl_id=dxl_id, data=raw, offset=4)
    length = raw[5] | raw[6] << 8
    is_status = raw[PREFIX_SIZE] == STATUS_INSTRUCTION
    minimum = MIN_STATUS_LENGTH if is_status else MIN_INSTRUCTION_LENGTH
    if is_status and dxl_id == BROADCAST_ID:
        minimum = MIN_FAST_REPLY_LENGTH
    if not minimum <= length <= max_length or length != len(raw) - OVERHEAD_SIZE:
        raise MalformedPacketError(
            f"ID {dxl_id}: LEN {length} does not fit a {len(raw)}-byte packet",
            dxl_id=dxl_id,
            data=raw,
            offset=5,
        )
    received = raw[-2] | raw[-1] << 8
    computed = crc16(raw, 0, len(raw) - 2)
    if received != computed:
        raise ChecksumMismatchError(
            f"ID {dxl_id}: CRC 0x{received:04X} received, 0x{computed:04X} computed",
            dxl_id=dxl_id,
            data=raw,
            offset=len(raw) - 2,
        )
    return packet_from_frame(raw, lenient=lenient)
