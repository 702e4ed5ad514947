"""Every example packet of dynamixel.md §2, built byte for byte and parsed back."""

from __future__ import annotations

import struct

import pytest

from protocol.dxl import (
    BROADCAST_ID,
    Action,
    BulkRead,
    Clear,
    FactoryReset,
    FactoryResetOption,
    FastReply,
    Instruction,
    Packet,
    Ping,
    Read,
    Reboot,
    RegWrite,
    SyncRead,
    SyncWrite,
    Write,
    build_action,
    build_bulk_read,
    build_clear_multi_turn,
    build_control_table_backup,
    build_factory_reset,
    build_fast_reply,
    build_fast_sync_read,
    build_ping,
    build_read,
    build_reboot,
    build_reg_write,
    build_status,
    build_sync_read,
    build_sync_write,
    build_write,
    crc16,
    decode_instruction,
    decode_packet,
    split_fast_reply,
)


def h(text: str) -> bytes:
    return bytes.fromhex(text)


def i32(value: int) -> bytes:
    return struct.pack("<i", value)


def test_crc_check_value() -> None:
    assert crc16(b"123456789") == 0xFEE8


# (number, built packet, expected wire bytes, decoded command or None for replies)
INSTRUCTIONS = [
    (1, build_ping(1), "FF FF FD 00 01 03 00 01 19 4E", Ping(1)),
    (3, build_read(1, 611, 4), "FF FF FD 00 01 07 00 02 63 02 04 00 1B F9", Read(1, 611, 4)),
    (
        5,
        build_write(1, 562, b"\x01"),
        "FF FF FD 00 01 06 00 03 32 02 01 30 EC",
        Write(1, 562, b"\x01"),
    ),
    (
        8,
        build_write(1, 596, i32(-131073)),
        "FF FF FD 00 01 0A 00 03 54 02 FF FF FD FD FF 23 37",
        Write(1, 596, i32(-131073)),
    ),
    (
        9,
        build_write(1, 596, i32(100000)),
        "FF FF FD 00 01 09 00 03 54 02 A0 86 01 00 78 05",
        Write(1, 596, i32(100000)),
    ),
    (
        10,
        build_sync_write(604, 2, [(1, h("6400")), (2, h("9CFF")), (3, h("0000"))]),
        "FF FF FD 00 FE 10 00 83 5C 02 02 00 01 64 00 02 9C FF 03 00 00 64 8D",
        SyncWrite(604, 2, ((1, h("6400")), (2, h("9CFF")), (3, h("0000")))),
    ),
    (
        11,
        build_sync_read(611, 12, [1, 2]),
        "FF FF FD 00 FE 09 00 82 63 02 0C 00 01 02 D5 B2",
        SyncRead(611, 12, (1, 2)),
    ),
    (
        13,
        build_fast_sync_read(574, 10, [1, 2]),
        "FF FF FD 00 FE 09 00 8A 3E 02 0A 00 01 02 0F 1A",
        SyncRead(574, 10, (1, 2), fast=True),
    ),
    (15, build_reboot(1), "FF FF FD 00 01 03 00 08 2F 4E", Reboot(1)),
    (
        16,
        build_factory_reset(1, 0x02),
        "FF FF FD 00 01 04 00 06 02 AB E6",
        FactoryReset(1, FactoryResetOption.ALL_EXCEPT_ID_AND_BAUD),
    ),
    (
        17,
        build_clear_multi_turn(1),
        "FF FF FD 00 01 08 00 10 01 44 58 4C 22 B1 DC",
        Clear(1, h("01 44 58 4C 22")),
    ),
    (
        18,
        build_bulk_read([(1, 611, 4), (2, 625, 1)]),
        "FF FF FD 00 FE 0D 00 92 01 63 02 04 00 02 71 02 01 00 DC 97",
        BulkRead(((1, 611, 4), (2, 625, 1))),
    ),
    (
        19,
        build_reg_write(1, 596, i32(100000)),
        "FF FF FD 00 01 09 00 04 54 02 A0 86 01 00 0B 82",
        RegWrite(1, 596, i32(100000)),
    ),
    (20, build_action(BROADCAST_ID), "FF FF FD 00 FE 03 00 05 2A C2", Action(BROADCAST_ID)),
]


@pytest.mark.parametrize(("number", "built", "wire", "command"), INSTRUCTIONS)
def test_instruction_examples(number: int, built: bytes, wire: str, command: object) -> None:
    assert built == h(wire), f"example #{number}"
    packet = decode_packet(built)
    assert isinstance(packet, Packet) and not packet.raw_body
    assert decode_instruction(packet) == command
    assert command.encode() == built  # type: ignore[attr-defined]


REPLIES = [
    (
        2,
        build_status(1, 0, h("08 D3 1A")),
        "FF FF FD 00 01 07 00 55 00 08 D3 1A 39 AF",
        h("08D31A"),
    ),
    (
        4,
        build_status(1, 0, i32(-131073)),
        "FF FF FD 00 01 09 00 55 00 FF FF FD FD FF DA 9E",
        i32(-131073),
    ),
    (6, build_status(1), "FF FF FD 00 01 04 00 55 00 A1 0C", b""),
    (
        12,
        build_status(1, 0, bytes(12)),
        "FF FF FD 00 01 10 00 55 00 00 00 00 00 00 00 00 00 00 00 00 00 0A 67",
        bytes(12),
    ),
]


@pytest.mark.parametrize(("number", "built", "wire", "data"), REPLIES)
def test_status_examples(number: int, built: bytes, wire: str, data: bytes) -> None:
    assert built == h(wire), f"example #{number}"
    packet = decode_packet(built)
    assert isinstance(packet, Packet)
    assert (packet.dxl_id, packet.instruction, packet.error, packet.params) == (
        1,
        Instruction.STATUS,
        0,
        data,
    )


def test_ping_reply_model_number() -> None:
    packet = decode_packet(h("FF FF FD 00 01 07 00 55 00 08 D3 1A 39 AF"))
    assert isinstance(packet, Packet)
    assert packet.params[0] | packet.params[1] << 8 == 54024


def test_example_7_sdk_unstuffed_write() -> None:
    wire = h("FF FF FD 00 01 09 00 03 54 02 FF FF FD FF 19 05")
    assert build_write(1, 596, i32(-131073), stuff=False) == wire
    packet = decode_packet(wire)  # lenient by default, like a device that works with the SDK
    assert isinstance(packet, Packet) and packet.raw_body
    assert decode_instruction(packet) == Write(1, 596, i32(-131073))


def test_example_14_fast_sync_read_reply() -> None:
    seg1 = struct.pack("<hii", 100, 0, 1000)
    seg2 = struct.pack("<hii", -50, 10, -2000)
    wire = h(
        "FF FF FD 00 FE 1D 00 55 00 01 64 00 00 00 00 00 E8 03 00 00 B8 3C "
        "00 02 CE FF 0A 00 00 00 30 F8 FF FF D3 11"
    )
    assert build_fast_reply([(1, 0, seg1), (2, 0, seg2)]) == wire
    reply = decode_packet(wire)
    assert isinstance(reply, FastReply)
    segments = split_fast_reply(reply.raw, [10, 10])
    assert [(s.dxl_id, s.error, s.data, s.crc, s.crc_ok) for s in segments] == [
        (1, 0, seg1, 0x3CB8, True),
        (2, 0, seg2, 0x11D3, True),
    ]


def test_manual_restore_example_corrected_crc() -> None:
    # The e-manual prints ... 4C 92 F5; dynamixel.md §1.9 found the correct CRC is 9E F5.
    assert build_control_table_backup(1, restore=True) == h(
        "FF FF FD 00 01 08 00 20 02 43 54 52 4C 9E F5"
    )


def test_all_twenty_examples_covered() -> None:
    numbers = {n for n, *_ in INSTRUCTIONS} | {n for n, *_ in REPLIES} | {7, 14}
    assert numbers == set(range(1, 21))
