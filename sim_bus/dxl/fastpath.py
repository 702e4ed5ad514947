"""Hot-path helpers of the emulated chain: the same results as the general protocol code, cheaper.

Every 5 ms cycle a bus master sends each chain one Sync Write and one Sync Read, and every motor
answers a status packet. The general code (:class:`protocol.dxl.StreamParser`,
``decode_instruction``, ``build_status``) handles any byte stream; these helpers handle the
common, well-formed case and fall back to it for everything else, so the chain behaves exactly
as before:

* :class:`ChainParser` — a :class:`protocol.dxl.StreamParser` whose ``feed`` first tries to split
  the bytes into whole, unstuffed instruction packets with good CRCs (what every master sends),
  with the same :class:`protocol.dxl.Packet` objects and statistics the general parser gives;
  anything else (a partial packet held back, garbage, a status packet, a stuffed body, a bad
  CRC) goes to the general parser. Packets seen recently are recognised by their bytes (the
  cycle's Sync Read request is the same every cycle) and their decoded command is kept.
* :func:`decode_command` — ``decode_instruction`` with a shortcut for a well-formed Sync Write.
* :func:`status_bytes` — ``build_status`` for a reply that needs no stuffing, from a cached
  header and its CRC register.
"""

from __future__ import annotations

from protocol.dxl import (
    BROADCAST_ID,
    MAX_ID,
    Packet,
    StreamParser,
    SyncWrite,
    build_status,
    crc16,
    decode_instruction,
)
from protocol.dxl.constants import MAX_LENGTH, PACKET_START, STUFF_TRIGGER
from protocol.dxl.crc import crc16_continued

_SYNC_WRITE = 0x83
_STATUS = 0x55
#: Recently seen instruction packets kept by their bytes (the cache is emptied when full).
KNOWN_PACKETS = 64
_HEADER_CACHE = 512

Known = tuple[Packet, object]


def _split(data: bytes, max_length: int, known: dict[bytes, Known]) -> list[Packet] | None:
    """Whole unstuffed instruction packets with good CRCs filling ``data``, else ``None``
    (a packet in ``known`` is that packet: it passed these checks when it was first seen)."""
    out = []
    pos, size = 0, len(data)
    while pos < size:
        if size - pos < 10 or not data.startswith(PACKET_START, pos):
            return None
        dxl_id = data[pos + 4]
        length = data[pos + 5] | data[pos + 6] << 8
        end = pos + 7 + length
        raw = data[pos:end]
        hit = known.get(raw)
        if hit is not None:
            out.append(hit[0])
            pos = end
            continue
        if (
            (dxl_id > MAX_ID and dxl_id != BROADCAST_ID)
            or not 3 <= length <= max_length
            or end > size
            or data[pos + 7] == _STATUS
            or data.find(STUFF_TRIGGER, pos + 7, end - 2) >= 0
            or crc16(data, pos, end - 2) != data[end - 2] | data[end - 1] << 8
        ):
            return None
        out.append(Packet(dxl_id, data[pos + 7], None, data[pos + 8 : end - 2], raw))
        pos = end
    return out


class ChainParser(StreamParser):
    """The chain's stream parser (see the module docstring); ``known`` maps recent packets'
    bytes to the packet and its decoded command (filled by the chain)."""

    def __init__(self) -> None:
        super().__init__()
        self.known: dict[bytes, Known] = {}

    def feed(self, data: bytes | bytearray | memoryview) -> list:  # type: ignore[override]
        if self._buf or not data:
            return super().feed(data)
        raw = bytes(data)
        hit = self.known.get(raw)
        if hit is not None:
            self.stats.packets += 1
            self._base += len(raw)
            return [hit[0]]
        packets = _split(raw, self.max_length, self.known)
        if packets is None:
            return super().feed(raw)
        self.stats.packets += len(packets)
        self._base += len(raw)
        return packets

    def remember(self, packet: Packet, command: object) -> None:
        """Keep ``packet``'s decoded ``command`` for the next time its bytes arrive."""
        known = self.known
        if len(known) >= KNOWN_PACKETS:
            known.clear()
        known[packet.raw] = (packet, command)


def decode_command(packet: Packet) -> object:
    """``decode_instruction(packet)``, with a shortcut for a well-formed Sync Write."""
    p = packet.params
    if packet.instruction != _SYNC_WRITE or packet.dxl_id != BROADCAST_ID or len(p) < 5:
        return decode_instruction(packet)
    length = p[2] | p[3] << 8
    step = 1 + length
    if length == 0 or (len(p) - 4) % step:
        return decode_instruction(packet)
    ids = p[4::step]
    if max(ids) > MAX_ID or len(set(ids)) != len(ids):
        return decode_instruction(packet)
    items = tuple((p[i], p[i + 1 : i + step]) for i in range(4, len(p), step))
    return SyncWrite(p[0] | p[1] << 8, length, items)


_headers: dict[tuple[int, int], tuple[bytes, int]] = {}


def status_bytes(dxl_id: int, error: int, data: bytes) -> bytes:
    """``build_status(dxl_id, error, data)`` (stuffed), via a cached header when unstuffed."""
    body = bytes((error,)) + data if 0 <= error <= 0xFF else b""
    if not body or not 0 <= dxl_id <= MAX_ID or len(body) + 3 > MAX_LENGTH or STUFF_TRIGGER in body:
        return build_status(dxl_id, error, data)
    key = (dxl_id, len(body))
    cached = _headers.get(key)
    if cached is None:
        length = len(body) + 3  # INST, ERR + data, CRC
        head = PACKET_START + bytes((dxl_id, length & 0xFF, length >> 8, _STATUS))
        if len(_headers) >= _HEADER_CACHE:
            _headers.clear()
        cached = _headers[key] = (head, crc16(head))
    head, register = cached
    crc = crc16_continued(body, register)
    return head + body + bytes((crc & 0xFF, crc >> 8))
