"""Decode an instruction packet into the command it carries (the device emulator's side).

Malformed parameters raise :class:`protocol.dxl.errors.MalformedPacketError` naming the ID and
carrying the packet bytes; an unknown instruction code raises
:class:`protocol.dxl.errors.UnknownInstructionError` (a device answers it with Instruction Error).
Checks match the builders: group instructions must go to 0xFE with each ID 0..252 listed once,
lengths are at least 1, Ping/Action/Reboot carry no parameters.
"""

from __future__ import annotations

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
from protocol.dxl.constants import BACKUP_SIGNATURE, BROADCAST_ID, MAX_ID
from protocol.dxl.errors import MalformedPacketError, UnknownInstructionError
from protocol.dxl.instructions import BackupFunction, FactoryResetOption, Instruction
from protocol.dxl.packet import Packet

_RESET_OPTIONS = frozenset(int(option) for option in FactoryResetOption)
_BACKUP_FUNCTIONS = frozenset(int(function) for function in BackupFunction)


def _fail(packet: Packet, why: str) -> MalformedPacketError:
    name = _name(packet.instruction)
    return MalformedPacketError(
        f"ID {packet.dxl_id}: {name}: {why}", dxl_id=packet.dxl_id, data=packet.raw
    )


def _name(code: int) -> str:
    try:
        return Instruction(code).name
    except ValueError:
        return f"instruction 0x{code:02X}"


def _u16(data: bytes, at: int) -> int:
    return data[at] | data[at + 1] << 8


def _check_ids(packet: Packet, ids: list[int]) -> None:
    if packet.dxl_id != BROADCAST_ID:
        raise _fail(packet, f"must be sent to 0xFE, not {packet.dxl_id}")
    for dxl_id in ids:
        if dxl_id > MAX_ID:
            raise _fail(packet, f"ID {dxl_id} out of range 0..252")
    if len(set(ids)) != len(ids):
        raise _fail(packet, f"an ID is listed twice in {ids}")


def _sync_read(packet: Packet, fast: bool) -> SyncRead:
    p = packet.params
    if len(p) < 5 or _u16(p, 2) == 0:
        raise _fail(packet, "needs address, length >= 1 and at least one ID")
    ids = list(p[4:])
    _check_ids(packet, ids)
    return SyncRead(_u16(p, 0), _u16(p, 2), tuple(ids), fast)


def _sync_write(packet: Packet) -> SyncWrite:
    p = packet.params
    if len(p) < 4 or _u16(p, 2) == 0:
        raise _fail(packet, "needs address and length >= 1")
    length = _u16(p, 2)
    body = p[4:]
    if not body or len(body) % (1 + length):
        raise _fail(packet, f"{len(body)} bytes are not whole [ID + {length} bytes] items")
    items = tuple(
        (body[i], bytes(body[i + 1 : i + 1 + length])) for i in range(0, len(body), 1 + length)
    )
    _check_ids(packet, [dxl_id for dxl_id, _ in items])
    return SyncWrite(_u16(p, 0), length, items)


def _bulk_read(packet: Packet, fast: bool) -> BulkRead:
    p = packet.params
    if not p or len(p) % 5:
        raise _fail(packet, f"{len(p)} bytes are not whole [ID addr len] items")
    items = tuple((p[i], _u16(p, i + 1), _u16(p, i + 3)) for i in range(0, len(p), 5))
    if any(length == 0 for _, _, length in items):
        raise _fail(packet, "a length is 0")
    _check_ids(packet, [item[0] for item in items])
    return BulkRead(items, fast)


def _bulk_write(packet: Packet) -> BulkWrite:
    p = packet.params
    items: list[tuple[int, int, bytes]] = []
    at = 0
    while at < len(p):
        if at + 5 > len(p):
            raise _fail(packet, f"item at parameter {at} is cut short")
        length = _u16(p, at + 3)
        if length == 0 or at + 5 + length > len(p):
            raise _fail(packet, f"item at parameter {at}: bad length {length}")
        items.append((p[at], _u16(p, at + 1), bytes(p[at + 5 : at + 5 + length])))
        at += 5 + length
    if not items:
        raise _fail(packet, "no items")
    _check_ids(packet, [item[0] for item in items])
    return BulkWrite(tuple(items))


def _simple(packet: Packet) -> Command:
    """Instructions addressed to one device (or broadcast) with fixed parameter layouts."""
    code, dxl_id, p = packet.instruction, packet.dxl_id, packet.params
    if code in (Instruction.PING, Instruction.ACTION, Instruction.REBOOT):
        if p:
            raise _fail(packet, f"takes no parameters, got {len(p)} bytes")
        kind = {Instruction.PING: Ping, Instruction.ACTION: Action, Instruction.REBOOT: Reboot}
        return kind[Instruction(code)](dxl_id)
    if code == Instruction.READ:
        if len(p) != 4 or _u16(p, 2) == 0 or dxl_id > MAX_ID:
            raise _fail(packet, "needs a unicast ID, address and length >= 1")
        return Read(dxl_id, _u16(p, 0), _u16(p, 2))
    if code in (Instruction.WRITE, Instruction.REG_WRITE):
        if len(p) < 3:
            raise _fail(packet, "needs an address and at least one data byte")
        kind = Write if code == Instruction.WRITE else RegWrite
        return kind(dxl_id, _u16(p, 0), bytes(p[2:]))
    if code == Instruction.FACTORY_RESET:
        if len(p) != 1 or p[0] not in _RESET_OPTIONS:
            raise _fail(packet, f"option {p.hex(' ')} is not FF, 01 or 02")
        return FactoryReset(dxl_id, FactoryResetOption(p[0]))
    if code == Instruction.CLEAR:
        if not p:
            raise _fail(packet, "needs a sub-function")
        return Clear(dxl_id, bytes(p))
    if code == Instruction.CONTROL_TABLE_BACKUP:
        if len(p) != 5 or p[0] not in _BACKUP_FUNCTIONS or p[1:] != BACKUP_SIGNATURE:
            raise _fail(packet, f"parameters {p.hex(' ')} are not 01/02 + 'CTRL'")
        return ControlTableBackup(dxl_id, p[0] == BackupFunction.RESTORE)
    raise UnknownInstructionError(
        f"ID {dxl_id}: unknown instruction 0x{code:02X}", dxl_id=dxl_id, data=packet.raw
    )


def decode_instruction(packet: Packet) -> Command:
    """The command an instruction packet carries (see the module docstring for errors)."""
    code = packet.instruction
    if code in (Instruction.SYNC_READ, Instruction.FAST_SYNC_READ):
        return _sync_read(packet, code == Instruction.FAST_SYNC_READ)
    if code == Instruction.SYNC_WRITE:
        return _sync_write(packet)
    if code in (Instruction.BULK_READ, Instruction.FAST_BULK_READ):
        return _bulk_read(packet, code == Instruction.FAST_BULK_READ)
    if code == Instruction.BULK_WRITE:
        return _bulk_write(packet)
    return _simple(packet)
