"""CRC-16: check value, the fastcrc-backed crc16 against the bit-wise definition and the SDK."""

from __future__ import annotations

import numpy as np
import pytest
from dynamixel_sdk import Protocol2PacketHandler
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.dxl.crc import BYTE_TABLE, PrefixedCrc, crc16, crc16_bytewise, crc16_continued
from protocol.dxl.errors import DxlArgumentError


def crc_bitwise(data: bytes, crc: int = 0) -> int:
    """The definition: poly 0x8005, MSB first, no reflection, no final XOR."""
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x8005) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def test_check_value() -> None:
    assert crc16(b"123456789") == 0xFEE8
    assert crc16_bytewise(b"123456789") == 0xFEE8
    assert crc_bitwise(b"123456789") == 0xFEE8


def test_byte_table_is_the_sdk_table() -> None:
    sdk = Protocol2PacketHandler()
    for i in range(256):
        assert BYTE_TABLE[i] == sdk.updateCRC(0, [i], 1)  # one byte through a zero register
    assert (BYTE_TABLE[1], BYTE_TABLE[255]) == (0x8005, 0x0202)


def test_empty_and_odd_lengths() -> None:
    assert crc16(b"") == 0
    assert crc16(b"abc", 1, 1, crc=0x1234) == 0x1234
    for n in range(1, 9):
        data = bytes(range(200, 200 + n))
        assert crc16(data) == crc_bitwise(data)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.binary(max_size=300), st.integers(0, 0xFFFF), st.data())
def test_matches_definition_and_sdk_with_slices(
    data: bytes, init: int, draw: st.DataObject
) -> None:
    start = draw.draw(st.integers(0, len(data)))
    end = draw.draw(st.integers(start, len(data)))
    expected = crc_bitwise(data[start:end], init)
    assert crc16(data, start, end, init) == expected
    assert crc16(bytearray(data), start, end, init) == expected
    assert crc16(memoryview(data)[start:end], crc=init) == expected
    assert crc16(np.frombuffer(data, dtype=np.uint8), start, end, init) == expected
    assert Protocol2PacketHandler().updateCRC(init, list(data[start:end]), end - start) == expected


@settings(max_examples=100, deadline=None, derandomize=True)
@given(st.binary(max_size=100), st.binary(max_size=100))
def test_continuation(a: bytes, b: bytes) -> None:
    # No final XOR: the register after ``a`` continues into ``b`` (running Fast-reply CRCs).
    assert crc16(b, crc=crc16(a)) == crc16(a + b)
    assert crc16(a + b, len(a), crc=crc16(a)) == crc16(a + b)


@settings(derandomize=True, deadline=None)
@given(st.binary(max_size=64), st.integers(0, 70), st.integers(0, 70), st.integers(0, 0xFFFF))
def test_bytes_and_views_give_the_same_crc(data: bytes, start: int, end: int, crc: int) -> None:
    """bytes and bytearray are passed as they are, other buffers as byte memoryviews: every
    range inside the data (or empty) gives the byte-wise CRC, every range reaching past its end
    the same clear error."""
    buffers = (data, bytearray(data), memoryview(data), np.frombuffer(data, dtype=np.uint8))
    if end > start and end > len(data):
        for buffer in buffers:
            with pytest.raises(DxlArgumentError, match=f"outside the {len(data)} bytes"):
                crc16(buffer, start, end, crc)
        return
    expected = crc16_bytewise(data[start:end], crc)
    assert crc16(data, start, end, crc) == expected
    assert crc16(bytearray(data), start, end, crc) == expected
    assert crc16(memoryview(data), start, end, crc) == expected
    assert crc16(np.frombuffer(data, dtype=np.uint8), start, end, crc) == expected


def test_prefixed_crc_is_crc16_of_data_with_that_prefix() -> None:
    rng = np.random.default_rng(5)
    for _ in range(2000):
        length = int(rng.integers(1, 80))
        prefix = rng.integers(0, 256, int(rng.integers(1, length + 1)), dtype=np.uint8).tobytes()
        crc = PrefixedCrc(prefix, length)
        for _ in range(3):
            tail = rng.integers(0, 256, length - len(prefix) + 5, dtype=np.uint8).tobytes()
            data = bytearray(prefix + tail)  # bytes past ``length`` are not the CRC's
            assert crc(data) == crc16(data, 0, length) == crc_bitwise(bytes(data[:length]))


def test_prefixed_crc_arguments() -> None:
    with pytest.raises(DxlArgumentError, match="prefix"):
        PrefixedCrc(b"", 4)
    with pytest.raises(DxlArgumentError, match="prefix"):
        PrefixedCrc(b"abcde", 4)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.binary(max_size=120), st.integers(0, 0xFFFF))
def test_crc16_continued_is_crc16_from_a_register(data: bytes, crc: int) -> None:
    expected = crc_bitwise(data, crc)
    assert crc16_continued(data, crc) == expected
    assert crc16_continued(memoryview(bytearray(data)), crc) == expected


def test_known_packets_from_the_reference() -> None:
    # dynamixel.md: Goal Position -131073 to ID 1, as the SDK sends it (CRC 19 05) and stuffed
    # as the spec says (CRC 23 37).
    sdk = bytes.fromhex("FF FF FD 00 01 09 00 03 54 02 FF FF FD FF 19 05")
    spec = bytes.fromhex("FF FF FD 00 01 0A 00 03 54 02 FF FF FD FD FF 23 37")
    for packet in (sdk, spec):
        assert crc16(packet, 0, len(packet) - 2) == packet[-2] | packet[-1] << 8
        assert crc16_bytewise(packet[:-2]) == packet[-2] | packet[-1] << 8
