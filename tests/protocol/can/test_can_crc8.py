"""CRC-8/SAE-J1850: catalogue check value, AUTOSAR known answers, and the frame CRC's coverage."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.can.crc8 import CHECK, crc8, frame_crc

# Seeded: the same examples every run (DEVELOPING.md: deterministic tests).
SETTINGS = settings(derandomize=True, deadline=None)


def test_check_value_of_the_catalogue() -> None:
    assert crc8(b"123456789") == CHECK == 0x4B


@pytest.mark.parametrize(
    ("hex_data", "expected"),
    [
        # The CRC-8 SAE J1850 examples of the AUTOSAR "Specification of CRC Routines".
        ("00000000", 0x59),
        ("F20183", 0x37),
        ("0FAA0055", 0x79),
        ("00FF5511", 0xB8),
        ("332255AABBCCDDEEFF", 0xCB),
        ("926B55", 0x8C),
        ("FFFFFFFF", 0x74),
    ],
)
def test_autosar_known_answers(hex_data: str, expected: int) -> None:
    assert crc8(bytes.fromhex(hex_data)) == expected


@SETTINGS
@given(st.integers(0, 0x7FF), st.binary(min_size=8, max_size=8))
def test_frame_crc_covers_id_then_bytes_0_to_6(arbitration_id: int, payload: bytes) -> None:
    covered = bytes([arbitration_id & 0xFF, arbitration_id >> 8]) + payload[:7]
    assert frame_crc(arbitration_id, payload) == crc8(covered)


@SETTINGS
@given(
    st.integers(0, 0x7FF),
    st.binary(min_size=8, max_size=8),
    st.integers(0, 6),
    st.integers(1, 255),
)
def test_any_single_corrupted_byte_changes_the_crc(
    arbitration_id: int, payload: bytes, offset: int, mask: int
) -> None:
    corrupted = bytearray(payload)
    corrupted[offset] ^= mask
    assert frame_crc(arbitration_id, corrupted) != frame_crc(arbitration_id, payload)
