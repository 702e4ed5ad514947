"""Instruction codes and pure builders of every Protocol 2.0 instruction packet.

Each ``build_*`` function validates its arguments (raising
:class:`protocol.dxl.errors.DxlArgumentError` with the offending ID or value) and returns the
packet bytes, stuffed per the spec. Builders whose parameters carry arbitrary data take
``stuff=False`` to produce the unstuffed form the Python SDK 4.1.0 sends (dynamixel.md §1.4).
Addresses and lengths are control-table byte addresses and byte counts (uint16).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from enum import IntEnum

from protocol.dxl.constants import (
    BACKUP_SIGNATURE,
    BROADCAST_ID,
    CLEAR_MULTI_TURN_PARAMS,
    BytesLike,
)
from protocol.dxl.errors import DxlArgumentError
from protocol.dxl.packet import check_id, frame


class Instruction(IntEnum):
    """Instruction codes (dynamixel.md §1.5); STATUS is the INST byte of every reply."""

    PING = 0x01
    READ = 0x02
    WRITE = 0x03
    REG_WRITE = 0x04
    ACTION = 0x05
    FACTORY_RESET = 0x06
    REBOOT = 0x08
    CLEAR = 0x10
    CONTROL_TABLE_BACKUP = 0x20
    STATUS = 0x55
    SYNC_READ = 0x82
    SYNC_WRITE = 0x83
    FAST_SYNC_READ = 0x8A
    BULK_READ = 0x92
    BULK_WRITE = 0x93
    FAST_BULK_READ = 0x9A


class FactoryResetOption(IntEnum):
    """The one parameter of Factory Reset: what to reset."""

    ALL = 0xFF
    ALL_EXCEPT_ID = 0x01
    ALL_EXCEPT_ID_AND_BAUD = 0x02


class BackupFunction(IntEnum):
    """Sub-function (P1) of Control Table Backup (0x20)."""

    STORE = 0x01
    RESTORE = 0x02


def _u16(value: int, what: str, *, minimum: int = 0, dxl_id: int | None = None) -> bytes:
    """``value`` as two little-endian bytes, checked to be in ``minimum``..65535."""
    if not isinstance(value, int) or not minimum <= value <= 0xFFFF:
        raise DxlArgumentError(f"{what} {value!r} out of range {minimum}..65535", dxl_id=dxl_id)
    return bytes((value & 0xFF, value >> 8))


def _data(data: BytesLike, *, dxl_id: int | None, expected: int | None = None) -> bytes:
    """``data`` as bytes, non-empty and of ``expected`` size when given."""
    if not isinstance(data, bytes | bytearray | memoryview):
        raise DxlArgumentError(f"data must be bytes-like, got {data!r}", dxl_id=dxl_id)
    out = bytes(data)
    if not out:
        raise DxlArgumentError("data must not be empty", dxl_id=dxl_id)
    if expected is not None and len(out) != expected:
        raise DxlArgumentError(
            f"ID {dxl_id}: {len(out)} data bytes, the packet's length is {expected}",
            dxl_id=dxl_id,
        )
    return out


def _items(items: Iterable[Sequence[object]], arity: int, what: str) -> list[tuple]:
    """The items as tuples of ``arity`` fields."""
    out = [tuple(item) for item in items]
    for item in out:
        if len(item) != arity:
            raise DxlArgumentError(f"{what} item {item!r} does not have {arity} fields")
    return out


def _unique_ids(ids: Iterable[int]) -> list[int]:
    """The IDs as a list, each 0..252 and listed once; at least one."""
    seen: list[int] = []
    for dxl_id in ids:
        check_id(dxl_id, broadcast=False)
        if dxl_id in seen:
            raise DxlArgumentError(f"ID {dxl_id} listed twice", dxl_id=dxl_id)
        seen.append(dxl_id)
    if not seen:
        raise DxlArgumentError("at least one ID is needed")
    return seen


def build_instruction(
    dxl_id: int, instruction: int, params: BytesLike = b"", *, stuff: bool = True
) -> bytes:
    """Any instruction packet; ``dxl_id`` 0..252 or 0xFE. The generic form of the builders."""
    check_id(dxl_id, broadcast=True)
    return frame(dxl_id, instruction, params, stuff=stuff)


def build_ping(dxl_id: int) -> bytes:
    """Ping (0x01); 0xFE pings every device (each replies with model and firmware)."""
    return build_instruction(dxl_id, Instruction.PING)


def build_read(dxl_id: int, address: int, length: int) -> bytes:
    """Read ``length`` (>= 1) bytes from ``address`` of one device (no broadcast: no reply)."""
    check_id(dxl_id, broadcast=False)
    params = _u16(address, "address", dxl_id=dxl_id) + _u16(
        length, "length", minimum=1, dxl_id=dxl_id
    )
    return build_instruction(dxl_id, Instruction.READ, params)


def build_write(dxl_id: int, address: int, data: BytesLike, *, stuff: bool = True) -> bytes:
    """Write ``data`` (little-endian item bytes) at ``address``; 0xFE writes every device."""
    check_id(dxl_id, broadcast=True)
    params = _u16(address, "address", dxl_id=dxl_id) + _data(data, dxl_id=dxl_id)
    return build_instruction(dxl_id, Instruction.WRITE, params, stuff=stuff)


def build_reg_write(dxl_id: int, address: int, data: BytesLike, *, stuff: bool = True) -> bytes:
    """Reg Write: like Write, executed on the next Action."""
    check_id(dxl_id, broadcast=True)
    params = _u16(address, "address", dxl_id=dxl_id) + _data(data, dxl_id=dxl_id)
    return build_instruction(dxl_id, Instruction.REG_WRITE, params, stuff=stuff)


def build_action(dxl_id: int) -> bytes:
    """Action (0x05): execute the registered write."""
    return build_instruction(dxl_id, Instruction.ACTION)


def build_factory_reset(dxl_id: int, option: int) -> bytes:
    """Factory Reset with ``option`` 0xFF (all), 0x01 (keep ID) or 0x02 (keep ID and baud).

    Broadcast with option 0xFF is refused by devices (dynamixel.md §1.6), so it is rejected here.
    """
    check_id(dxl_id, broadcast=True)
    try:
        choice = FactoryResetOption(option)
    except ValueError:
        raise DxlArgumentError(
            f"factory reset option 0x{option:02X} is not 0xFF, 0x01 or 0x02", dxl_id=dxl_id
        ) from None
    if dxl_id == BROADCAST_ID and choice is FactoryResetOption.ALL:
        raise DxlArgumentError("devices refuse a broadcast factory reset of everything (0xFF)")
    return build_instruction(dxl_id, Instruction.FACTORY_RESET, bytes((choice,)))


def build_reboot(dxl_id: int) -> bytes:
    """Reboot (0x08)."""
    return build_instruction(dxl_id, Instruction.REBOOT)


def build_clear_multi_turn(dxl_id: int) -> bytes:
    """Clear (0x10) with the fixed bytes ``01 44 58 4C 22``: reset the multi-turn count."""
    return build_instruction(dxl_id, Instruction.CLEAR, CLEAR_MULTI_TURN_PARAMS)


def build_control_table_backup(dxl_id: int, *, restore: bool = False) -> bytes:
    """Control Table Backup (0x20): store (P1 0x01) or restore (0x02), then ``CTRL``."""
    function = BackupFunction.RESTORE if restore else BackupFunction.STORE
    params = bytes((function,)) + BACKUP_SIGNATURE
    return build_instruction(dxl_id, Instruction.CONTROL_TABLE_BACKUP, params)


def build_sync_read(address: int, length: int, ids: Iterable[int], *, fast: bool = False) -> bytes:
    """Sync Read (0x82) or Fast Sync Read (0x8A) of ``length`` bytes at ``address``, broadcast."""
    params = _u16(address, "address") + _u16(length, "length", minimum=1)
    params += bytes(_unique_ids(ids))
    code = Instruction.FAST_SYNC_READ if fast else Instruction.SYNC_READ
    return build_instruction(BROADCAST_ID, code, params)


def build_fast_sync_read(address: int, length: int, ids: Iterable[int]) -> bytes:
    """Fast Sync Read (0x8A): the devices answer with one combined packet."""
    return build_sync_read(address, length, ids, fast=True)


def build_sync_write(
    address: int,
    length: int,
    items: Iterable[tuple[int, BytesLike]],
    *,
    stuff: bool = True,
) -> bytes:
    """Sync Write (0x83): ``length`` bytes at ``address`` for each ``(id, data)``, broadcast."""
    pairs = _items(items, 2, "sync write")
    params = bytearray(_u16(address, "address") + _u16(length, "length", minimum=1))
    _unique_ids(dxl_id for dxl_id, _ in pairs)
    for dxl_id, data in pairs:
        params.append(dxl_id)
        params += _data(data, dxl_id=dxl_id, expected=length)
    return build_instruction(BROADCAST_ID, Instruction.SYNC_WRITE, params, stuff=stuff)


def build_bulk_read(items: Iterable[Sequence[int]], *, fast: bool = False) -> bytes:
    """Bulk Read (0x92) or Fast Bulk Read (0x9A) of ``(id, address, length)`` items."""
    triples = _items(items, 3, "bulk read")
    _unique_ids(item[0] for item in triples)
    params = bytearray()
    for dxl_id, address, length in triples:
        params.append(dxl_id)
        params += _u16(address, "address", dxl_id=dxl_id)
        params += _u16(length, "length", minimum=1, dxl_id=dxl_id)
    code = Instruction.FAST_BULK_READ if fast else Instruction.BULK_READ
    return build_instruction(BROADCAST_ID, code, params)


def build_fast_bulk_read(items: Iterable[Sequence[int]]) -> bytes:
    """Fast Bulk Read (0x9A): the devices answer with one combined packet."""
    return build_bulk_read(items, fast=True)


def build_bulk_write(items: Iterable[tuple[int, int, BytesLike]], *, stuff: bool = True) -> bytes:
    """Bulk Write (0x93): for each ``(id, address, data)`` write ``data`` at ``address``."""
    triples = _items(items, 3, "bulk write")
    _unique_ids(item[0] for item in triples)
    params = bytearray()
    for dxl_id, address, data in triples:
        payload = _data(data, dxl_id=dxl_id)
        params.append(dxl_id)
        params += _u16(address, "address", dxl_id=dxl_id)
        params += _u16(len(payload), "length", minimum=1, dxl_id=dxl_id)
        params += payload
    return build_instruction(BROADCAST_ID, Instruction.BULK_WRITE, params, stuff=stuff)
