"""Byte stuffing: spec rule, stream-correct unstuffing, leniency, and the SDK's lossy unstuffer."""

from __future__ import annotations

import itertools

import pytest
from dynamixel_sdk import Protocol2PacketHandler
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.dxl import StuffingError, stuff, unstuff, unstuff_lenient
from protocol.dxl.stuffing import find_unstuffed_trigger, stuff_into, stuffed_size, unstuff_into

TRIGGER = b"\xff\xff\xfd"
ADVERSARIAL = st.lists(
    st.one_of(
        st.sampled_from([0xFF, 0xFD, 0x00, 0x01]).map(lambda b: bytes((b,))),
        st.sampled_from([b"\xff\xff\xfd", b"\xff\xff\xfd\xfd", b"\xff\xfd\xfd", b"\xff\xff"]),
    ),
    max_size=40,
).map(b"".join)


def sdk_stuff(region: bytes) -> bytes:
    """The SDK's addStuffing applied to a packet whose INST..params are ``region``."""
    packet = [0xFF, 0xFF, 0xFD, 0x00, 1, 0, 0, *region, 0, 0]
    length = len(region) + 2
    packet[5], packet[6] = length & 0xFF, length >> 8
    out = Protocol2PacketHandler().addStuffing(packet)
    return bytes(out[7:-2])


def sdk_unstuff(stuffed: bytes) -> bytes:
    """The SDK's removeStuffing applied to a packet whose INST..params are ``stuffed``."""
    packet = [0xFF, 0xFF, 0xFD, 0x00, 1, 0, 0, *stuffed, 0, 0]
    length = len(stuffed) + 2
    packet[5], packet[6] = length & 0xFF, length >> 8
    out = Protocol2PacketHandler().removeStuffing(packet)
    new_length = out[5] | out[6] << 8
    return bytes(out[7 : 7 + new_length - 2])


def test_rule_examples() -> None:
    assert stuff(b"\x03\x54\x02\xff\xff\xfd\xff") == b"\x03\x54\x02\xff\xff\xfd\xfd\xff"
    assert stuff(b"\xff\xff\xfd\xff\xff\xfd") == b"\xff\xff\xfd\xfd\xff\xff\xfd\xfd"
    assert stuff(b"\xff\xff\xfd\xfd") == b"\xff\xff\xfd\xfd\xfd"
    assert unstuff(b"\xff\xff\xfd\xfd\xfd") == b"\xff\xff\xfd\xfd"
    assert stuff(b"\x55\x00\x01") == b"\x55\x00\x01"


def test_exhaustive_short_bodies_round_trip_and_match_sdk_stuffing() -> None:
    lossy = []
    for n in range(1, 8):
        for combo in itertools.product((0xFF, 0xFD, 0x00, 0x01), repeat=n):
            body = bytes(combo)
            stuffed = stuff(body)
            assert unstuff(stuffed) == body
            assert stuffed_size(body) == len(stuffed)
            assert sdk_stuff(body) == stuffed  # the SDK's addStuffing is right
            if sdk_unstuff(stuffed) != body:
                lossy.append(body)
    # dynamixel.md §1.4: 12 of the 21 844 bodies come back wrong from the SDK's removeStuffing,
    # all with FF FF FD and later FF FD FD. If a future SDK fixes it, this test notices.
    assert len(lossy) == 12
    for body in lossy:
        first = body.index(TRIGGER)
        assert b"\xff\xfd\xfd" in body[first + 1 :]


def test_sdk_drops_a_real_fd_where_we_do_not() -> None:
    body = bytes.fromhex("55 FF FF FD FF FD FD")
    stuffed = stuff(body)
    assert stuffed == bytes.fromhex("55 FF FF FD FD FF FD FD")
    assert sdk_unstuff(stuffed) == bytes.fromhex("55 FF FF FD FF FD")  # the SDK's wrong answer
    assert unstuff(stuffed) == body


@settings(max_examples=300, deadline=None, derandomize=True)
@given(ADVERSARIAL)
def test_round_trip_adversarial(body: bytes) -> None:
    stuffed = stuff(body)
    assert len(stuffed) == len(body) + body.count(TRIGGER)
    assert find_unstuffed_trigger(stuffed) == -1
    assert unstuff(stuffed) == body
    assert unstuff_lenient(stuffed) == (body, False)
    # The buffer forms agree with the bytes forms, at an offset.
    dst = bytearray(len(stuffed) + 5)
    assert stuff_into(b"xx" + body, 2, 2 + len(body), dst, 3) == len(stuffed)
    assert bytes(dst[3 : 3 + len(stuffed)]) == stuffed
    back = bytearray(len(stuffed) + 1)
    assert unstuff_into(stuffed, 0, len(stuffed), back, 1) == len(body)
    assert bytes(back[1 : 1 + len(body)]) == body


@settings(max_examples=200, deadline=None, derandomize=True)
@given(ADVERSARIAL)
def test_lenient_takes_invalid_stuffing_as_sent(region: bytes) -> None:
    bad = find_unstuffed_trigger(region)
    if bad < 0:
        assert unstuff_lenient(region) == (unstuff(region), False)
    else:
        assert unstuff_lenient(region) == (region, True)
        with pytest.raises(StuffingError) as exc:
            unstuff(region)
        assert exc.value.offset == bad


def test_trigger_at_the_end_is_not_stuffed() -> None:
    with pytest.raises(StuffingError):
        unstuff(b"\x03\xff\xff\xfd")
    assert unstuff_lenient(b"\x03\xff\xff\xfd") == (b"\x03\xff\xff\xfd", True)
    dst = bytearray(8)
    assert unstuff_into(b"\x03\xff\xff\xfd\x00", 0, 5, dst, 0) == -2
