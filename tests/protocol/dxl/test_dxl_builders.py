"""Instruction builders: argument validation, and build -> parse -> decode round trips."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.dxl import (
    BROADCAST_ID,
    Action,
    BulkRead,
    BulkWrite,
    Clear,
    ControlTableBackup,
    DxlArgumentError,
    FactoryReset,
    FactoryResetOption,
    MalformedPacketError,
    Packet,
    Ping,
    Read,
    Reboot,
    RegWrite,
    StreamParser,
    SyncRead,
    SyncWrite,
    UnknownInstructionError,
    Write,
    build_bulk_read,
    build_bulk_write,
    build_factory_reset,
    build_instruction,
    build_ping,
    build_read,
    build_sync_read,
    build_sync_write,
    build_write,
    decode_instruction,
    decode_packet,
)
from protocol.errors import ProtocolError

IDS = st.integers(0, 252)
ANY_ID = st.one_of(IDS, st.just(BROADCAST_ID))
U16 = st.integers(0, 0xFFFF)
LENGTH = st.integers(1, 0xFFFF)
# Data biased to the bytes that trigger stuffing.
DATA = st.lists(
    st.sampled_from([0xFF, 0xFD, 0x00, 0x01, 0x7F]) | st.integers(0, 255), min_size=1, max_size=24
).map(bytes)


@st.composite
def sync_writes(draw: st.DrawFn) -> SyncWrite:
    length = draw(st.integers(1, 6))
    ids = draw(st.lists(IDS, min_size=1, max_size=12, unique=True))
    block = st.lists(
        st.sampled_from([0xFF, 0xFD, 0x00]) | st.integers(0, 255), min_size=length, max_size=length
    ).map(bytes)
    items = tuple((i, draw(block)) for i in ids)
    return SyncWrite(draw(U16), length, items)


@st.composite
def bulk_reads(draw: st.DrawFn) -> BulkRead:
    ids = draw(st.lists(IDS, min_size=1, max_size=12, unique=True))
    return BulkRead(tuple((i, draw(U16), draw(LENGTH)) for i in ids), draw(st.booleans()))


@st.composite
def bulk_writes(draw: st.DrawFn) -> BulkWrite:
    ids = draw(st.lists(IDS, min_size=1, max_size=8, unique=True))
    return BulkWrite(tuple((i, draw(U16), draw(DATA)) for i in ids))


COMMANDS = st.one_of(
    st.builds(Ping, ANY_ID),
    st.builds(Read, IDS, U16, LENGTH),
    st.builds(Write, ANY_ID, U16, DATA),
    st.builds(RegWrite, ANY_ID, U16, DATA),
    st.builds(Action, ANY_ID),
    st.builds(FactoryReset, IDS, st.sampled_from(FactoryResetOption)),
    st.builds(Reboot, ANY_ID),
    st.builds(Clear, ANY_ID, DATA),
    st.builds(ControlTableBackup, ANY_ID, st.booleans()),
    st.builds(
        SyncRead,
        U16,
        LENGTH,
        st.lists(IDS, min_size=1, max_size=20, unique=True).map(tuple),
        st.booleans(),
    ),
    sync_writes(),
    bulk_reads(),
    bulk_writes(),
)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(COMMANDS)
def test_every_instruction_round_trips(command: object) -> None:
    wire = command.encode()  # type: ignore[attr-defined]
    packet = decode_packet(wire, lenient=False)  # our packets are always validly stuffed
    assert isinstance(packet, Packet)
    assert decode_instruction(packet) == command
    parser = StreamParser(lenient_stuffing=False)
    (parsed,) = parser.feed(wire)
    assert parsed == packet


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda: build_ping(253), "ID 253 out of range"),
        (lambda: build_ping(-1), "out of range"),
        (lambda: build_read(BROADCAST_ID, 611, 4), "0..252"),
        (lambda: build_read(1, 70000, 4), "address 70000"),
        (lambda: build_read(1, 611, 0), "length 0"),
        (lambda: build_write(1, 596, b""), "must not be empty"),
        (lambda: build_write(1, 596, 5), "bytes-like"),  # type: ignore[arg-type]
        (lambda: build_factory_reset(1, 0x03), "option 0x03"),
        (lambda: build_factory_reset(BROADCAST_ID, 0xFF), "broadcast factory reset"),
        (lambda: build_sync_read(611, 12, []), "at least one ID"),
        (lambda: build_sync_read(611, 12, [1, 2, 1]), "ID 1 listed twice"),
        (lambda: build_sync_read(611, 12, [1, BROADCAST_ID]), "ID 254"),
        (lambda: build_sync_write(604, 2, [(1, b"\x00")]), "ID 1: 1 data bytes"),
        (lambda: build_sync_write(604, 2, [(1, b"\x00\x00"), (1, b"\x00\x00")]), "twice"),
        (lambda: build_bulk_read([(1, 611, 4), (1, 625, 1)]), "ID 1 listed twice"),
        (lambda: build_bulk_read([(1, 611)]), "3 fields"),
        (lambda: build_bulk_write([(3, 10, b"\x01"), (3, 11, b"\x02")]), "ID 3 listed twice"),
        (lambda: build_write(1, 0, bytes(1020)), "LEN 1025 exceeds"),
        (lambda: build_instruction(1, 0x100), "not a byte"),
    ],
)
def test_invalid_arguments_are_named(call: object, fragment: str) -> None:
    with pytest.raises(DxlArgumentError, match=fragment) as exc:
        call()  # type: ignore[operator]
    assert isinstance(exc.value, ProtocolError) and isinstance(exc.value, ValueError)


def test_argument_error_carries_the_id() -> None:
    with pytest.raises(DxlArgumentError) as exc:
        build_sync_write(604, 2, [(7, b"\x00")])
    assert exc.value.dxl_id == 7


@pytest.mark.parametrize(
    ("wire", "fragment"),
    [
        (build_instruction(1, 0x01, b"\x00"), "takes no parameters"),
        (build_instruction(1, 0x02, b"\x63\x02\x04"), "address and length"),
        (build_instruction(BROADCAST_ID, 0x02, b"\x63\x02\x04\x00"), "unicast"),
        (build_instruction(1, 0x03, b"\x63\x02"), "at least one data byte"),
        (build_instruction(1, 0x06, b"\x05"), "option 05"),
        (build_instruction(1, 0x20, b"\x01CTRX"), "CTRL"),
        (build_instruction(1, 0x82, b"\x63\x02\x04\x00\x01"), "must be sent to 0xFE"),
        (build_instruction(BROADCAST_ID, 0x82, b"\x63\x02\x04\x00\x01\x01"), "listed twice"),
        (build_instruction(BROADCAST_ID, 0x83, b"\x5c\x02\x02\x00\x01\x00"), "whole"),
        (build_instruction(BROADCAST_ID, 0x92, b"\x01\x63\x02\x04"), "whole"),
        (build_instruction(BROADCAST_ID, 0x93, b"\x01\x63\x02\x04\x00\x01"), "bad length 4"),
        (build_instruction(BROADCAST_ID, 0x92, b"\xfd\x63\x02\x04\x00"), "out of range"),
    ],
)
def test_malformed_parameters_are_named(wire: bytes, fragment: str) -> None:
    packet = decode_packet(wire)
    assert isinstance(packet, Packet)
    with pytest.raises(MalformedPacketError, match=fragment) as exc:
        decode_instruction(packet)
    assert exc.value.data == wire


def test_unknown_instruction() -> None:
    packet = decode_packet(build_instruction(5, 0x07))
    assert isinstance(packet, Packet)
    with pytest.raises(UnknownInstructionError, match="0x07") as exc:
        decode_instruction(packet)
    assert exc.value.dxl_id == 5
