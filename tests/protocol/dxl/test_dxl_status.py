"""Status packets, the combined Fast reply with running CRCs, and ERR byte decoding."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.dxl import (
    AccessError,
    CrcError,
    DataLengthError,
    DataLimitError,
    DataRangeError,
    DxlArgumentError,
    FastReply,
    FastReplyError,
    HardwareAlert,
    InstructionError,
    Packet,
    ResultFail,
    StatusError,
    UnknownStatusError,
    build_fast_reply,
    build_status,
    crc16,
    decode_packet,
    raise_for_error_byte,
    raise_for_status,
    split_fast_reply,
    status_exception,
)

DATA = st.lists(st.sampled_from([0xFF, 0xFD, 0x00]) | st.integers(0, 255), max_size=30).map(bytes)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.integers(0, 252), st.integers(0, 255), DATA)
def test_status_round_trip(dxl_id: int, error: int, data: bytes) -> None:
    wire = build_status(dxl_id, error, data)
    packet = decode_packet(wire, lenient=False)
    assert isinstance(packet, Packet)
    assert (packet.dxl_id, packet.error, packet.params, packet.raw) == (dxl_id, error, data, wire)
    assert packet.is_status


def test_status_arguments() -> None:
    with pytest.raises(DxlArgumentError, match="ID 254"):
        build_status(0xFE)
    with pytest.raises(DxlArgumentError, match="ERR 256"):
        build_status(1, 256)


@st.composite
def fast_segments(draw: st.DrawFn) -> list[tuple[int, int, bytes]]:
    ids = draw(st.lists(st.integers(0, 252), min_size=1, max_size=10, unique=True))
    return [(i, draw(st.sampled_from([0, 0, 0x80, 0x07])), draw(DATA)) for i in ids]


@settings(max_examples=150, deadline=None, derandomize=True)
@given(fast_segments())
def test_fast_reply_layout_and_running_crcs(segments: list[tuple[int, int, bytes]]) -> None:
    wire = build_fast_reply(segments)
    # Never stuffed: the size is exactly 8 + sum(L + 4); LEN = 1 + sum(L + 4).
    body = sum(len(d) + 4 for _, _, d in segments)
    assert len(wire) == 8 + body
    assert wire[4] == 0xFE and wire[7] == 0x55 and wire[5] | wire[6] << 8 == 1 + body
    at = 8
    for dxl_id, error, data in segments:
        assert wire[at : at + 2] == bytes((error, dxl_id))
        crc_at = at + 2 + len(data)
        assert wire[crc_at] | wire[crc_at + 1] << 8 == crc16(wire, 0, crc_at)  # running CRC
        at = crc_at + 2
    reply = decode_packet(wire)
    assert isinstance(reply, FastReply) and reply.params == wire[8:-2]
    split = split_fast_reply(wire, [len(d) for _, _, d in segments])
    assert [(s.dxl_id, s.error, s.data, s.crc_ok) for s in split] == [
        (i, e, d, True) for i, e, d in segments
    ]


def test_corrupt_segment_marks_only_its_own_crc() -> None:
    segments = [(i, 0, bytes(range(i, i + 6))) for i in (1, 2, 3, 4)]
    wire = bytearray(build_fast_reply(segments))
    wire[8 + 10 + 3] ^= 0x40  # a data byte of the second segment (each segment is 10 bytes)
    split = split_fast_reply(bytes(wire), [6, 6, 6, 6])
    assert [s.crc_ok for s in split] == [True, False, True, True]
    wire = bytearray(build_fast_reply(segments))
    wire[8 + 10 + 8] ^= 0x01  # the CRC of the second segment: the third is checked from it
    assert [s.crc_ok for s in split_fast_reply(bytes(wire), [6] * 4)] == [True, False, False, True]


def test_fast_reply_errors() -> None:
    wire = build_fast_reply([(1, 0, b"\x01\x02"), (2, 0, b"\x03\x04")])
    with pytest.raises(FastReplyError, match="2, 3"):
        split_fast_reply(wire, [2, 3])
    with pytest.raises(DxlArgumentError, match="ID 1 has two segments"):
        build_fast_reply([(1, 0, b""), (1, 0, b"")])
    with pytest.raises(DxlArgumentError, match="at least one"):
        build_fast_reply([])
    with pytest.raises(DxlArgumentError, match="exceeds"):
        build_fast_reply([(i, 0, bytes(100)) for i in range(11)])


@pytest.mark.parametrize(
    ("error", "kind", "alert"),
    [
        (0x01, ResultFail, False),
        (0x02, InstructionError, False),
        (0x03, CrcError, False),
        (0x04, DataRangeError, False),
        (0x05, DataLengthError, False),
        (0x06, DataLimitError, False),
        (0x07, AccessError, False),
        (0x87, AccessError, True),
        (0x80, HardwareAlert, True),
        (0x09, UnknownStatusError, False),
    ],
)
def test_error_byte_decoding(error: int, kind: type[StatusError], alert: bool) -> None:
    wire = build_status(9, error)
    exc = status_exception(9, error, wire)
    assert type(exc) is kind
    assert (exc.dxl_id, exc.data, exc.error_byte, exc.alert) == (9, wire, error, alert)
    assert exc.error_number == error & 0x7F
    assert "ID 9" in str(exc)
    packet = decode_packet(wire)
    assert isinstance(packet, Packet)
    with pytest.raises(kind) as raised:
        raise_for_status(packet)
    assert raised.value.data == wire
    with pytest.raises(kind):
        raise_for_error_byte(9, error)


def test_ok_status_does_not_raise() -> None:
    assert status_exception(1, 0) is None
    packet = decode_packet(build_status(1, 0, b"\x01"))
    assert isinstance(packet, Packet)
    raise_for_status(packet)
    raise_for_error_byte(1, 0)


def test_fast_segment_errors_raise_too() -> None:
    wire = build_fast_reply([(4, 0x06, b"\x00\x00")])
    (segment,) = split_fast_reply(wire, [2])
    with pytest.raises(DataLimitError) as exc:
        raise_for_status(segment)
    assert exc.value.dxl_id == 4
