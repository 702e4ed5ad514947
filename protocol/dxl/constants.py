"""Framing constants of DYNAMIXEL Protocol 2.0 (reference: dynamixel.md §1.2).

Byte offsets are into a packet as it is on the wire; lengths are in bytes.
"""

from __future__ import annotations

from typing import Final, TypeAlias

#: What the codec accepts as input bytes (numpy uint8 arrays also work where a buffer is read).
BytesLike: TypeAlias = bytes | bytearray | memoryview

#: The three header bytes; a packet starts ``FF FF FD 00`` (the fourth byte is reserved, 0x00).
HEADER: Final = b"\xff\xff\xfd"
#: Header plus the reserved byte: what every packet starts with.
PACKET_START: Final = b"\xff\xff\xfd\x00"
#: The byte-stuffing trigger inside a body (same bytes as the header).
STUFF_TRIGGER: Final = b"\xff\xff\xfd"
#: The byte inserted after every :data:`STUFF_TRIGGER` on transmit.
STUFF_BYTE: Final = 0xFD

#: Highest usable device ID (0..252).
MAX_ID: Final = 0xFC
#: Broadcast ID: every device executes; only Ping and (Fast) Sync/Bulk Read reply.
BROADCAST_ID: Final = 0xFE
#: The instruction byte of every status (reply) packet.
STATUS_INSTRUCTION: Final = 0x55

#: Offsets in a packet.
OFFSET_RESERVED: Final = 3
OFFSET_ID: Final = 4
OFFSET_LENGTH: Final = 5
OFFSET_INSTRUCTION: Final = 7
OFFSET_ERROR: Final = 8

#: Bytes before the INST byte (header, reserved, ID, LEN).
PREFIX_SIZE: Final = 7
#: Bytes of a packet not counted by LEN (header, reserved, ID, the two LEN bytes).
OVERHEAD_SIZE: Final = 7
#: Smallest LEN of an instruction packet (INST + CRC).
MIN_INSTRUCTION_LENGTH: Final = 3
#: Smallest LEN of a status packet (INST + ERR + CRC).
MIN_STATUS_LENGTH: Final = 4
#: Smallest LEN of a Fast Sync/Bulk Read reply (INST + one segment: ERR, ID, CRC).
MIN_FAST_REPLY_LENGTH: Final = 5
#: Largest LEN accepted by default: the Python SDK discards received packets with LEN > 1024.
MAX_LENGTH: Final = 1024

#: Status ERR byte: the alert bit (hardware problem; read Hardware Error Status).
ERROR_ALERT_BIT: Final = 0x80
#: Status ERR byte: mask of the error number (1..7 defined).
ERROR_NUMBER_MASK: Final = 0x7F

#: Parameters of Clear (0x10) that reset the multi-turn count: 0x01 then ASCII ``DXL"``.
CLEAR_MULTI_TURN_PARAMS: Final = b'\x01DXL"'
#: The signature that follows the sub-function of Control Table Backup (0x20).
BACKUP_SIGNATURE: Final = b"CTRL"
