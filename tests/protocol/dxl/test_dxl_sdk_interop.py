"""Interop with the reference implementation, ROBOTIS ``dynamixel_sdk`` 4.1.0.

The SDK runs against an in-memory port. What its packet handler sends, our parser reads with the
same fields; what we build (status packets, Fast Sync Read replies), its receiver parses. Where
the SDK is wrong the tests assert its wrong behaviour, so they notice when a future SDK changes:
it never stuffs instruction packets, its ``removeStuffing`` drops a real FD in rare bodies, and
its Fast Bulk Read parser looks segment lengths up by ID value in the flat parameter list.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import Any

import dynamixel_sdk as sdk
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from protocol.dxl import (
    BROADCAST_ID,
    Action,
    BulkRead,
    BulkWrite,
    Clear,
    FactoryReset,
    FactoryResetOption,
    Packet,
    Ping,
    Read,
    Reboot,
    RegWrite,
    StreamParser,
    SyncRead,
    SyncWrite,
    Write,
    build_fast_reply,
    build_status,
    decode_instruction,
    unstuff,
)
from protocol.dxl.commands import Command
from protocol.dxl.stuffing import find_unstuffed_trigger

TRIGGER = b"\xff\xff\xfd"
Responder = Callable[[bytes], bytes]


class FakePort:
    """The part of ``dynamixel_sdk.PortHandler`` the packet handler uses, in memory.

    Writes are recorded; ``responder`` (if any) turns each written packet into reply bytes. Once
    the reply bytes are used up, the next timeout check says the time is over.
    """

    def __init__(self, responder: Responder | None = None) -> None:
        self.is_using = False
        self.written: list[bytes] = []
        self.rx = bytearray()
        self.responder = responder

    def clearPort(self) -> None:
        self.rx.clear()

    def writePort(self, packet: list[int]) -> int:
        data = bytes(packet)
        self.written.append(data)
        if self.responder is not None:
            self.rx += self.responder(data)
        return len(data)

    def readPort(self, length: int) -> bytes:
        out = bytes(self.rx[:length])
        del self.rx[:length]
        return out

    def setPacketTimeout(self, packet_length: int) -> None:
        pass

    def setPacketTimeoutMillis(self, msec: float) -> None:
        pass

    def isPacketTimeout(self) -> bool:
        return not self.rx

    def getBaudRate(self) -> int:
        return 1_000_000


def parse_one(data: bytes) -> Packet:
    parser = StreamParser()
    (item,) = parser.feed(data)
    assert isinstance(item, Packet)
    return item


# --- What the SDK sends, we read ----------------------------------------------------------------

IDS = st.integers(0, 252)
U16 = st.integers(0, 0xFFFF)
BYTE = st.sampled_from([0xFF, 0xFD, 0x00]) | st.integers(0, 255)
# Data made of single bytes and the sequences that stuffing is about.
DATA = st.lists(
    BYTE.map(lambda b: bytes((b,))) | st.sampled_from([TRIGGER, TRIGGER + b"\xfd"]),
    min_size=1,
    max_size=6,
).map(b"".join)
ph = sdk.Protocol2PacketHandler()


@st.composite
def sdk_calls(draw: st.DrawFn) -> tuple[Callable[[FakePort], Any], Command]:
    """An SDK call that transmits one instruction packet, and the command it should carry."""
    kind = draw(
        st.sampled_from(
            [
                "ping",
                "read",
                "write",
                "reg",
                "action",
                "reboot",
                "reset",
                "clear",
                "sync_write",
                "sync_read",
                "bulk_read",
                "bulk_write",
            ]
        )
    )
    dxl_id, address = draw(IDS), draw(U16)
    if kind == "ping":
        return (lambda port: ph.ping(port, dxl_id)), Ping(dxl_id)
    if kind == "read":
        length = draw(st.integers(1, 0xFFFF))
        return (lambda port: ph.readTx(port, dxl_id, address, length)), Read(
            dxl_id, address, length
        )
    if kind in ("write", "reg"):
        data = draw(DATA)
        if kind == "write":
            call = ph.writeTxOnly
            command: Command = Write(dxl_id, address, data)
        else:
            call = ph.regWriteTxOnly
            command = RegWrite(dxl_id, address, data)
        return (lambda port: call(port, dxl_id, address, len(data), list(data))), command
    if kind == "action":
        target = draw(st.one_of(IDS, st.just(BROADCAST_ID)))
        return (lambda port: ph.action(port, target)), Action(target)
    if kind == "reboot":
        return (lambda port: ph.reboot(port, dxl_id)), Reboot(dxl_id)
    if kind == "reset":
        option = draw(st.sampled_from(FactoryResetOption))
        return (lambda port: ph.factoryReset(port, dxl_id, int(option))), FactoryReset(
            dxl_id, option
        )
    if kind == "clear":
        return (lambda port: ph.clearMultiTurn(port, dxl_id)), Clear(dxl_id, b'\x01DXL"')
    ids = draw(st.lists(IDS, min_size=1, max_size=10, unique=True))
    if kind == "sync_write":
        length = draw(st.integers(1, 4))
        items = tuple(
            (i, draw(st.lists(BYTE, min_size=length, max_size=length).map(bytes))) for i in ids
        )

        def sync_write(port: FakePort) -> None:
            group = sdk.GroupSyncWrite(port, ph, address, length)
            for i, data in items:
                group.addParam(i, list(data))
            group.txPacket()

        return sync_write, SyncWrite(address, length, items)
    if kind == "sync_read":
        length, fast = draw(st.integers(1, 0xFFFF)), draw(st.booleans())

        def sync_read(port: FakePort) -> None:
            group = sdk.GroupSyncRead(port, ph, address, length)
            for i in ids:
                group.addParam(i)
            group.fastSyncReadTxPacket() if fast else group.txPacket()

        return sync_read, SyncRead(address, length, tuple(ids), fast)
    if kind == "bulk_read":
        triples = tuple((i, draw(U16), draw(st.integers(1, 0xFFFF))) for i in ids)
        fast = draw(st.booleans())

        def bulk_read(port: FakePort) -> None:
            group = sdk.GroupBulkRead(port, ph)
            for i, a, n in triples:
                group.addParam(i, a, n)
            group.fastBulkReadTxPacket() if fast else group.txPacket()

        return bulk_read, BulkRead(triples, fast)
    writes = tuple((i, draw(U16), draw(DATA)) for i in ids)

    def bulk_write(port: FakePort) -> None:
        group = sdk.GroupBulkWrite(port, ph)
        for i, a, data in writes:
            group.addParam(i, a, len(data), list(data))
        group.txPacket()

    return bulk_write, BulkWrite(writes)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(sdk_calls())
def test_what_the_sdk_sends_we_read(case: tuple[Callable[[FakePort], Any], Command]) -> None:
    call, command = case
    port = FakePort()
    call(port)
    (wire,) = port.written
    body = wire[7:-2]
    packet = parse_one(wire)
    if TRIGGER not in body:
        event("no FF FF FD in the body")
        assert wire == command.encode()  # byte for byte what we build
        assert decode_instruction(packet) == command
        return
    # The SDK does not stuff (dynamixel.md §1.4): LEN counts the unstuffed body.
    assert wire[5] | wire[6] << 8 == len(body) + 2
    assert wire != command.encode()
    if find_unstuffed_trigger(body) >= 0:
        # Unambiguous: a receiver sees an FF FF FD without FD and takes the body as sent.
        event("unstuffed SDK body taken as sent")
        assert packet.raw_body
        assert decode_instruction(packet) == command
    else:
        # Every FF FF FD is followed by an FD the SDK sent as data: no receiver can tell this
        # from a stuffed body, so it is unstuffed (the documented limit of leniency).
        event("ambiguous SDK body")
        assert not packet.raw_body and packet.params == unstuff(body)[1:]


def test_sdk_write_of_minus_131073_is_example_7() -> None:
    port = FakePort()
    ph.write4ByteTxOnly(port, 1, 596, -131073 & 0xFFFFFFFF)
    assert port.written == [bytes.fromhex("FF FF FD 00 01 09 00 03 54 02 FF FF FD FF 19 05")]
    assert decode_instruction(parse_one(port.written[0])) == Write(
        1, 596, struct.pack("<i", -131073)
    )


# --- What we build, the SDK reads ----------------------------------------------------------------


def lossy_for_sdk(body: bytes) -> bool:
    """The pattern behind the SDK's removeStuffing losses: FF FF FD, later FF FD FD."""
    first = body.find(TRIGGER)
    return first >= 0 and b"\xff\xfd\xfd" in body[first + 1 :]


@settings(max_examples=300, deadline=None, derandomize=True)
@given(IDS, st.integers(0, 255), DATA)
def test_the_sdk_reads_our_status_packets(dxl_id: int, error: int, data: bytes) -> None:
    reply = build_status(dxl_id, error, data)
    port = FakePort(lambda tx: reply)
    got, result, err = ph.readTxRx(port, dxl_id, 611, len(data))
    assert (result, err) == (sdk.COMM_SUCCESS, error)
    if bytes(got) != data:
        event("the SDK's removeStuffing lost a byte")
        # Only the documented SDK unstuffing bug may differ; our own parser gets it right.
        assert lossy_for_sdk(bytes((0x55, error)) + data)
    assert parse_one(reply).params == data


def test_sdk_loses_an_fd_in_our_correctly_stuffed_status() -> None:
    # dynamixel.md §1.4: the region 55 FF FF FD FF FD FD (INST, ERR 0xFF, data FF FD FF FD FD)
    # is stuffed to 55 FF FF FD FD FF FD FD; the SDK unstuffs it to 55 FF FF FD FF FD.
    data = bytes.fromhex("FF FD FF FD FD")
    reply = build_status(1, 0xFF, data)
    assert reply[7:-2] == bytes.fromhex("55 FF FF FD FD FF FD FD")
    port = FakePort(lambda tx: reply)
    got, result, error = ph.readTxRx(port, 1, 611, len(data))
    assert (result, error) == (sdk.COMM_SUCCESS, 0xFF)
    # The SDK's wrong answer: a real FD dropped, and the CRC's low byte returned as data.
    assert bytes(got) == bytes.fromhex("FF FD FF FD") + reply[-2:-1]
    assert parse_one(reply).params == data


def test_sdk_ping_reads_our_reply() -> None:
    port = FakePort(lambda tx: build_status(1, 0, bytes.fromhex("08 D3 1A")))
    assert ph.ping(port, 1) == (54024, sdk.COMM_SUCCESS, 0)
    assert port.written == [bytes.fromhex("FF FF FD 00 01 03 00 01 19 4E")]


def emulated_replies(blocks: dict[int, bytes]) -> Responder:
    """A tiny device side built from our codec: parse the SDK's request, answer from blocks."""

    def respond(wire: bytes) -> bytes:
        command = decode_instruction(parse_one(wire))
        if isinstance(command, SyncRead):
            rows = [(i, 0, blocks[i][: command.length]) for i in command.ids]
            if command.fast:
                return build_fast_reply(rows)
            return b"".join(build_status(i, e, d) for i, e, d in rows)
        if isinstance(command, BulkRead):
            rows = [(i, 0, blocks[i][:n]) for i, _, n in command.items]
            if command.fast:
                return build_fast_reply(rows)
            return b"".join(build_status(i, e, d) for i, e, d in rows)
        raise AssertionError(f"unexpected {command}")

    return respond


@settings(max_examples=100, deadline=None, derandomize=True)
@given(
    st.lists(IDS, min_size=1, max_size=8, unique=True),
    st.integers(1, 8),
    st.booleans(),
    st.data(),
)
def test_the_sdk_reads_our_sync_and_fast_sync_read_replies(
    ids: list[int], length: int, fast: bool, data: st.DataObject
) -> None:
    block = st.lists(BYTE, min_size=length, max_size=length).map(bytes)
    blocks = {i: data.draw(block) for i in ids}
    port = FakePort(emulated_replies(blocks))
    group = sdk.GroupSyncRead(port, ph, 100, length)
    for i in ids:
        group.addParam(i)
    result = group.fastSyncRead() if fast else group.txRxPacket()
    assert result == sdk.COMM_SUCCESS
    for i in ids:
        expected = blocks[i]
        if not fast and lossy_for_sdk(b"\x55\x00" + expected):
            continue  # the SDK's unstuffing bug, asserted in its own test
        assert group.getData(i, 100, 1) == expected[0]
        if length >= 4:
            assert group.getData(i, 100, 4) == struct.unpack_from("<I", expected)[0]


def test_the_sdk_reads_our_bulk_read_replies() -> None:
    blocks = {1: b"\x01\x02\x03\x04", 2: b"\x05", 7: b"\xff\xff\xfd\x00"}
    port = FakePort(emulated_replies(blocks))
    group = sdk.GroupBulkRead(port, ph)
    for i, address, n in [(1, 611, 4), (2, 625, 1), (7, 611, 4)]:
        group.addParam(i, address, n)
    assert group.txRxPacket() == sdk.COMM_SUCCESS
    assert group.getData(7, 611, 4) == 0x00FDFFFF
    assert group.getData(2, 625, 1) == 5


def test_sdk_fast_bulk_read_length_lookup_bug() -> None:
    # dynamixel.md §1.9: ID 2 matches the 0x02 high byte of address 611 in the flat parameter
    # list, so the SDK reads a wrong length, swallows the rest, still reports success, and ID 3
    # gets no data. Our reply (and our split of it) is right.
    blocks = {1: b"\x01\x02\x03\x04", 2: b"\x05", 3: b"\x06\x07\x08\x09"}
    port = FakePort(emulated_replies(blocks))
    group = sdk.GroupBulkRead(port, ph)
    for i, address, n in [(1, 611, 4), (2, 625, 1), (3, 600, 4)]:
        group.addParam(i, address, n)
    assert group.fastBulkRead() == sdk.COMM_SUCCESS
    assert group.getData(1, 611, 4) == 0x04030201
    assert group.data_dict[3][0] == []  # the SDK's wrong result
    with pytest.raises(IndexError):
        group.getData(3, 600, 4)
    # The same IDs with non-colliding addresses work.
    port = FakePort(emulated_replies(blocks))
    group = sdk.GroupBulkRead(port, ph)
    for i, address, n in [(1, 0x8163, 4), (2, 0x8171, 1), (3, 0x8158, 4)]:
        group.addParam(i, address, n)
    assert group.fastBulkRead() == sdk.COMM_SUCCESS
    assert group.getData(3, 0x8158, 4) == 0x09080706


def test_sdk_reports_our_alert_bit() -> None:
    port = FakePort(lambda tx: build_status(5, 0x80, b"\x01"))
    _, result, error = ph.read1ByteTxRx(port, 5, 892)
    assert (result, error) == (sdk.COMM_SUCCESS, 0x80)
    assert "Hardware error" in ph.getRxPacketError(error)
