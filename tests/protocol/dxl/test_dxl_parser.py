"""The incremental stream parser: chunking, garbage, resynchronisation, limits, fast replies."""

from __future__ import annotations

import struct

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from protocol.dxl import (
    Discard,
    DiscardReason,
    DxlArgumentError,
    FastReply,
    Packet,
    StreamParser,
    build_bulk_write,
    build_fast_reply,
    build_ping,
    build_read,
    build_status,
    build_sync_read,
    build_sync_write,
    build_write,
    crc16,
)
from protocol.dxl.parser import Item

BYTES = st.sampled_from([0xFF, 0xFD, 0x00, 0x01, 0x55]) | st.integers(0, 255)
DATA = st.lists(BYTES, min_size=1, max_size=16).map(bytes)
IDS = st.integers(0, 252)

PACKETS = st.one_of(
    st.builds(build_ping, IDS),
    st.builds(build_read, IDS, st.integers(0, 0xFFFF), st.integers(1, 300)),
    st.builds(build_write, IDS, st.integers(0, 0xFFFF), DATA),
    st.builds(lambda i, a, d: build_write(i, a, d, stuff=False), IDS, st.integers(0, 0xFFFF), DATA),
    st.builds(build_status, IDS, st.integers(0, 255), DATA),
    st.builds(lambda ids: build_sync_read(611, 12, ids), st.lists(IDS, min_size=1, unique=True)),
    st.builds(lambda i, d: build_sync_write(604, 2, [(i, d)]), IDS, DATA.map(lambda d: d[:1] * 2)),
    st.builds(lambda i, d: build_bulk_write([(i, 10, d)]), IDS, DATA),
    st.builds(lambda d: build_fast_reply([(1, 0, d), (2, 0x80, d)]), DATA),
)
# Garbage: biased bytes and fake headers (FF FF FD 00 ID LEN...) with random, often huge, LEN.
GARBAGE = st.lists(
    st.one_of(
        BYTES.map(lambda b: bytes((b,))),
        st.builds(
            lambda i, n, tail: b"\xff\xff\xfd\x00" + bytes((i,)) + struct.pack("<H", n) + tail,
            st.integers(0, 255),
            st.integers(0, 1200),
            st.binary(max_size=6),
        ),
        st.just(b"\xff\xff\xfd\xfd"),
    ),
    max_size=8,
).map(b"".join)


def output_packets(items: list[Item]) -> list[bytes]:
    return [item.raw for item in items if not isinstance(item, Discard)]


def accidental_packets(stream: bytes, starts: set[int], spans: list[range]) -> bool:
    """Whether a header outside the real packets frames a CRC-valid packet by chance."""
    at = stream.find(b"\xff\xff\xfd\x00")
    while at >= 0:
        inside = any(at in span for span in spans)
        if at not in starts and not inside and at + 7 <= len(stream):
            length = stream[at + 5] | stream[at + 6] << 8
            end = at + 7 + length
            framed = 3 <= length <= 1024 and end <= len(stream)
            if framed and crc16(stream, at, end - 2) == stream[end - 2] | stream[end - 1] << 8:
                return True
        at = stream.find(b"\xff\xff\xfd\x00", at + 1)
    return False


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.lists(st.tuples(GARBAGE, PACKETS), max_size=6), GARBAGE, st.data())
def test_recovers_every_packet_in_garbage_with_any_chunking(
    pieces: list[tuple[bytes, bytes]], tail: bytes, data: st.DataObject
) -> None:
    stream = bytearray()
    starts: set[int] = set()
    spans: list[range] = []
    for garbage, packet in pieces:
        stream += garbage
        starts.add(len(stream))
        spans.append(range(len(stream), len(stream) + len(packet)))
        stream += packet
    stream += tail
    stream = bytes(stream)
    assume(not accidental_packets(stream, starts, spans))
    parser = StreamParser()
    items: list[Item] = []
    at = 0
    while at < len(stream):
        size = data.draw(st.integers(1, 40))
        items += parser.feed(stream[at : at + size])
        at += size
    items += parser.flush()
    assert output_packets(items) == [packet for _, packet in pieces]
    assert parser.buffered == 0
    assert parser.stats.packets == len(pieces)
    packet_bytes = sum(len(p) for _, p in pieces)
    assert parser.stats.garbage_bytes == len(stream) - packet_bytes


def test_bad_crc_then_valid_packet() -> None:
    bad = bytearray(build_status(1, 0, b"\x10\x20"))
    bad[-1] ^= 0xFF
    good = build_status(2, 0, b"\x30")
    parser = StreamParser()
    items = parser.feed(bytes(bad) + good)
    assert isinstance(items[0], Discard) and items[0].reason is DiscardReason.CRC_MISMATCH
    assert items[0].offset == 0 and items[0].raw == bytes(bad)
    assert output_packets(items) == [good]
    assert parser.stats.crc_mismatch == 1


def test_truncated_packet_then_valid_packet() -> None:
    good = build_status(2, 0, b"\x30")
    truncated = build_status(1, 0, bytes(40))[:20]
    parser = StreamParser()
    assert parser.feed(truncated + good) == []  # the first header's LEN still covers ``good``
    assert parser.buffered == len(truncated + good)
    items = parser.flush()
    assert [type(item) for item in items] == [Discard, Packet]
    assert items[0].reason is DiscardReason.TRUNCATED  # type: ignore[union-attr]
    assert output_packets(items) == [good]
    # Without a flush, later traffic pushes the bad header out through its CRC.
    parser = StreamParser()
    items = parser.feed(truncated + good + bytes(40))
    assert output_packets(items) == [good] and parser.stats.crc_mismatch == 1


@pytest.mark.parametrize(
    ("header", "reason"),
    [
        ("FF FF FD 00 FD 03 00", DiscardReason.BAD_ID),
        ("FF FF FD 00 FF 03 00", DiscardReason.BAD_ID),
        ("FF FF FD 00 01 02 00", DiscardReason.BAD_LENGTH),
        ("FF FF FD 00 01 01 04", DiscardReason.BAD_LENGTH),  # LEN 1025 > 1024
        ("FF FF FD 00 01 03 00 55", DiscardReason.BAD_LENGTH),  # a status needs ERR
        ("FF FF FD 00 FE 04 00 55", DiscardReason.BAD_LENGTH),  # a fast reply needs a segment
    ],
)
def test_impossible_headers_are_rejected_at_once(header: str, reason: DiscardReason) -> None:
    good = build_ping(3)
    parser = StreamParser()
    items = parser.feed(bytes.fromhex(header) + good)
    assert isinstance(items[0], Discard) and items[0].reason is reason
    assert output_packets(items) == [good]


def test_reserved_byte_must_be_zero() -> None:
    good = build_ping(3)
    parser = StreamParser()
    assert output_packets(parser.feed(b"\xff\xff\xfd\x01\x01\x03\x00\x01" + good)) == [good]
    assert parser.stats.garbage_bytes == 8


def test_configurable_max_length() -> None:
    big = build_write(1, 0, bytes(200))
    parser = StreamParser(max_length=100)
    items = parser.feed(big)
    assert items and all(isinstance(i, Discard) for i in items)
    assert items[0].reason is DiscardReason.BAD_LENGTH  # type: ignore[union-attr]
    assert output_packets(StreamParser().feed(big)) == [big]
    with pytest.raises(DxlArgumentError):
        StreamParser(max_length=3)


def test_strict_stuffing_rejects_sdk_form_lenient_accepts_it() -> None:
    sdk_form = bytes.fromhex("FF FF FD 00 01 09 00 03 54 02 FF FF FD FF 19 05")
    (item,) = StreamParser(lenient_stuffing=False).feed(sdk_form)
    assert isinstance(item, Discard) and item.reason is DiscardReason.BAD_STUFFING
    (packet,) = StreamParser().feed(sdk_form)
    assert isinstance(packet, Packet) and packet.raw_body
    assert packet.params == bytes.fromhex("54 02 FF FF FD FF")


def test_lenient_rule_only_unstuffs_validly_stuffed_bodies() -> None:
    # Unstuffed sender, data FF FF FD 00: taken as sent.
    (raw,) = StreamParser().feed(build_write(1, 10, b"\xff\xff\xfd\x00", stuff=False))
    assert isinstance(raw, Packet) and raw.raw_body and raw.params[2:] == b"\xff\xff\xfd\x00"
    # Unstuffed sender, data FF FF FD FD: indistinguishable from a stuffed FF FF FD (documented).
    (amb,) = StreamParser().feed(build_write(1, 10, b"\xff\xff\xfd\xfd", stuff=False))
    assert isinstance(amb, Packet) and not amb.raw_body and amb.params[2:] == b"\xff\xff\xfd"


def test_fast_reply_with_and_without_expectation() -> None:
    wire = build_fast_reply([(1, 0, b"\x01\x02"), (2, 0x80, b"\x03\x04")])
    (plain,) = StreamParser().feed(wire)
    assert isinstance(plain, FastReply) and plain.segments == ()
    parser = StreamParser()
    parser.expect_fast_reply([2, 2])
    (split,) = parser.feed(wire)
    assert isinstance(split, FastReply)
    assert [(s.dxl_id, s.error, s.data, s.crc_ok) for s in split.segments] == [
        (1, 0, b"\x01\x02", True),
        (2, 0x80, b"\x03\x04", True),
    ]
    (again,) = parser.feed(wire)  # the expectation is used up
    assert isinstance(again, FastReply) and again.segments == ()
    parser.expect_fast_reply([2, 3])
    (wrong,) = parser.feed(wire)
    assert isinstance(wrong, Discard) and wrong.reason is DiscardReason.BAD_FAST_REPLY
    # A wrong layout of the same total size shows in the segment CRCs.
    parser.expect_fast_reply([1, 3])
    (shifted,) = parser.feed(wire)
    assert isinstance(shifted, FastReply)
    assert [s.crc_ok for s in shifted.segments] == [False, False]
    with pytest.raises(DxlArgumentError):
        parser.expect_fast_reply([])


def test_fast_reply_data_is_not_unstuffed() -> None:
    data = b"\xff\xff\xfd\xfd\x00"
    parser = StreamParser()
    parser.expect_fast_reply([5])
    (reply,) = parser.feed(build_fast_reply([(7, 0, data)]))
    assert isinstance(reply, FastReply) and reply.segments[0].data == data


def test_offsets_and_reset() -> None:
    parser = StreamParser()
    parser.feed(b"\x00" * 5)
    bad = bytearray(build_ping(1))
    bad[-2] ^= 1
    (item,) = parser.feed(bytes(bad))
    assert isinstance(item, Discard) and item.offset == 5
    parser.feed(build_ping(2)[:6])
    parser.reset()
    assert parser.buffered == 0
    assert output_packets(parser.feed(build_ping(3))) == [build_ping(3)]
    assert set(parser.stats.as_dict()) >= {"packets", "garbage_bytes", "crc_mismatch"}


def test_hostile_bytes_never_raise() -> None:
    parser = StreamParser()
    junk = bytes(range(256)) * 4 + b"\xff\xff\xfd\x00" * 50 + b"\xff" * 100
    for size in (1, 7, 64):
        for at in range(0, len(junk), size):
            parser.feed(junk[at : at + size])
    parser.flush()
    assert parser.buffered == 0
