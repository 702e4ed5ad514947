"""Decoded instruction packets: one frozen dataclass per instruction.

:func:`protocol.dxl.decoding.decode_instruction` turns a parsed packet into one of these (what a
device emulator executes); every command's ``encode()`` builds the packet again, so
``decode_instruction(parse(cmd.encode())) == cmd``. Addresses are control-table byte addresses,
lengths byte counts, data little-endian item bytes.
"""

from __future__ import annotations

from dataclasses import dataclass

from protocol.dxl import instructions as build
from protocol.dxl.instructions import FactoryResetOption, Instruction


@dataclass(frozen=True, slots=True)
class Ping:
    dxl_id: int

    def encode(self) -> bytes:
        return build.build_ping(self.dxl_id)


@dataclass(frozen=True, slots=True)
class Read:
    dxl_id: int
    address: int
    length: int

    def encode(self) -> bytes:
        return build.build_read(self.dxl_id, self.address, self.length)


@dataclass(frozen=True, slots=True)
class Write:
    dxl_id: int
    address: int
    data: bytes

    def encode(self) -> bytes:
        return build.build_write(self.dxl_id, self.address, self.data)


@dataclass(frozen=True, slots=True)
class RegWrite:
    dxl_id: int
    address: int
    data: bytes

    def encode(self) -> bytes:
        return build.build_reg_write(self.dxl_id, self.address, self.data)


@dataclass(frozen=True, slots=True)
class Action:
    dxl_id: int

    def encode(self) -> bytes:
        return build.build_action(self.dxl_id)


@dataclass(frozen=True, slots=True)
class FactoryReset:
    dxl_id: int
    option: FactoryResetOption

    def encode(self) -> bytes:
        return build.build_factory_reset(self.dxl_id, self.option)


@dataclass(frozen=True, slots=True)
class Reboot:
    dxl_id: int

    def encode(self) -> bytes:
        return build.build_reboot(self.dxl_id)


@dataclass(frozen=True, slots=True)
class Clear:
    """Clear (0x10); only ``params == CLEAR_MULTI_TURN_PARAMS`` is defined (multi-turn reset)."""

    dxl_id: int
    params: bytes

    def encode(self) -> bytes:
        return build.build_instruction(self.dxl_id, Instruction.CLEAR, self.params)


@dataclass(frozen=True, slots=True)
class ControlTableBackup:
    dxl_id: int
    restore: bool

    def encode(self) -> bytes:
        return build.build_control_table_backup(self.dxl_id, restore=self.restore)


@dataclass(frozen=True, slots=True)
class SyncRead:
    """Sync Read, or Fast Sync Read when ``fast``; always broadcast."""

    address: int
    length: int
    ids: tuple[int, ...]
    fast: bool = False

    def encode(self) -> bytes:
        return build.build_sync_read(self.address, self.length, self.ids, fast=self.fast)


@dataclass(frozen=True, slots=True)
class SyncWrite:
    address: int
    length: int
    items: tuple[tuple[int, bytes], ...]

    def encode(self) -> bytes:
        return build.build_sync_write(self.address, self.length, self.items)


@dataclass(frozen=True, slots=True)
class BulkRead:
    """Bulk Read, or Fast Bulk Read when ``fast``: ``(id, address, length)`` items."""

    items: tuple[tuple[int, int, int], ...]
    fast: bool = False

    def encode(self) -> bytes:
        return build.build_bulk_read(self.items, fast=self.fast)


@dataclass(frozen=True, slots=True)
class BulkWrite:
    """``(id, address, data)`` items."""

    items: tuple[tuple[int, int, bytes], ...]

    def encode(self) -> bytes:
        return build.build_bulk_write(self.items)


Command = (
    Ping
    | Read
    | Write
    | RegWrite
    | Action
    | FactoryReset
    | Reboot
    | Clear
    | ControlTableBackup
    | SyncRead
    | SyncWrite
    | BulkRead
    | BulkWrite
)
