"""DYNAMIXEL Protocol 2.0 codec: pure functions and preallocated encoders, no I/O.

Modules (everything public is re-exported here):

* :mod:`~protocol.dxl.crc` — CRC-16 (poly 0x8005), table-driven, two bytes per step.
* :mod:`~protocol.dxl.stuffing` — byte stuffing and the stream-correct unstuffing.
* :mod:`~protocol.dxl.packet` — framing, the parsed :class:`Packet` / :class:`FastReply`.
* :mod:`~protocol.dxl.instructions` — instruction codes and ``build_*`` for every instruction.
* :mod:`~protocol.dxl.commands`, :mod:`~protocol.dxl.decoding` — decoded instructions
  (device side).
* :mod:`~protocol.dxl.status` — status packets and the combined Fast Sync/Bulk Read reply.
* :mod:`~protocol.dxl.parser` — the incremental stream parser for both directions.
* :mod:`~protocol.dxl.hotpath`, :mod:`~protocol.dxl.hotpath_read` — the allocation-free
  per-cycle Sync Write encoder and Sync Read decoder.
* :mod:`~protocol.dxl.errors` — exceptions, all :class:`protocol.errors.ProtocolError`.
"""

from protocol.dxl.commands import (
    Action,
    BulkRead,
    BulkWrite,
    Clear,
    Command,
    ControlTableBackup,
    FactoryReset,
    Ping,
    Read,
    Reboot,
    RegWrite,
    SyncRead,
    SyncWrite,
    Write,
)
from protocol.dxl.constants import BROADCAST_ID, MAX_ID, MAX_LENGTH
from protocol.dxl.crc import crc16
from protocol.dxl.decoding import decode_instruction
from protocol.dxl.errors import (
    AccessError,
    ChecksumMismatchError,
    CrcError,
    DataLengthError,
    DataLimitError,
    DataRangeError,
    DxlArgumentError,
    DxlError,
    ErrorNumber,
    FastReplyError,
    HardwareAlert,
    InstructionError,
    MalformedPacketError,
    ResultFail,
    StatusError,
    StuffingError,
    UnknownInstructionError,
    UnknownStatusError,
    raise_for_error_byte,
    status_exception,
)
from protocol.dxl.hotpath import SyncReadRequest, SyncWriteEncoder
from protocol.dxl.hotpath_read import Field, MotorStatus, SyncReadDecoder
from protocol.dxl.instructions import (
    BackupFunction,
    FactoryResetOption,
    Instruction,
    build_action,
    build_bulk_read,
    build_bulk_write,
    build_clear_multi_turn,
    build_control_table_backup,
    build_factory_reset,
    build_fast_bulk_read,
    build_fast_sync_read,
    build_instruction,
    build_ping,
    build_read,
    build_reboot,
    build_reg_write,
    build_sync_read,
    build_sync_write,
    build_write,
)
from protocol.dxl.packet import FastReply, FastSegment, Packet, decode_packet, frame
from protocol.dxl.parser import Discard, DiscardReason, ParserStats, StreamParser
from protocol.dxl.status import (
    build_fast_reply,
    build_status,
    raise_for_status,
    split_fast_reply,
    split_reply,
)
from protocol.dxl.stuffing import stuff, unstuff, unstuff_lenient

__all__ = [
    "BROADCAST_ID",
    "MAX_ID",
    "MAX_LENGTH",
    "AccessError",
    "Action",
    "BackupFunction",
    "BulkRead",
    "BulkWrite",
    "ChecksumMismatchError",
    "Clear",
    "Command",
    "ControlTableBackup",
    "CrcError",
    "DataLengthError",
    "DataLimitError",
    "DataRangeError",
    "Discard",
    "DiscardReason",
    "DxlArgumentError",
    "DxlError",
    "ErrorNumber",
    "FactoryReset",
    "FactoryResetOption",
    "FastReply",
    "FastReplyError",
    "FastSegment",
    "Field",
    "HardwareAlert",
    "Instruction",
    "InstructionError",
    "MalformedPacketError",
    "MotorStatus",
    "Packet",
    "ParserStats",
    "Ping",
    "Read",
    "Reboot",
    "RegWrite",
    "ResultFail",
    "StatusError",
    "StreamParser",
    "StuffingError",
    "SyncRead",
    "SyncReadDecoder",
    "SyncReadRequest",
    "SyncWrite",
    "SyncWriteEncoder",
    "UnknownInstructionError",
    "UnknownStatusError",
    "Write",
    "build_action",
    "build_bulk_read",
    "build_bulk_write",
    "build_clear_multi_turn",
    "build_control_table_backup",
    "build_factory_reset",
    "build_fast_bulk_read",
    "build_fast_reply",
    "build_fast_sync_read",
    "build_instruction",
    "build_ping",
    "build_read",
    "build_reboot",
    "build_reg_write",
    "build_status",
    "build_sync_read",
    "build_sync_write",
    "build_write",
    "crc16",
    "decode_instruction",
    "decode_packet",
    "frame",
    "raise_for_error_byte",
    "raise_for_status",
    "split_fast_reply",
    "split_reply",
    "status_exception",
    "stuff",
    "unstuff",
    "unstuff_lenient",
]
