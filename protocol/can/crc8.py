"""CRC-8/SAE-J1850, the CRC of AUTOSAR's E2E profile 1 and of many automotive CAN sensors.

Parameters (Rocksoft model, as catalogued by Greg Cook's CRC RevEng):
width 8, poly 0x1D, init 0xFF, refin false, refout false, xorout 0xFF, check 0x4B
(the CRC of the ASCII bytes ``b"123456789"``). An 8-bit CRC whose polynomial has a non-zero
constant term detects every error burst of 8 bits or fewer, so any single corrupted byte.

A sensor frame's CRC covers the 11-bit arbitration ID (low byte, then high byte) followed by
payload bytes 0..6, so a frame that arrives under the wrong ID fails its CRC too.
Table-driven; no allocation per call beyond Python's small-int cache.
"""

from __future__ import annotations

POLY = 0x1D
INIT = 0xFF
XOR_OUT = 0xFF
CHECK = 0x4B
"""CRC-8/SAE-J1850 of ``b"123456789"`` (the catalogue's check value)."""


def _make_table() -> bytes:
    table = bytearray(256)
    for byte in range(256):
        crc = byte
        for _ in range(8):
            crc = ((crc << 1) ^ POLY) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
        table[byte] = crc
    return bytes(table)


TABLE = _make_table()
"""``TABLE[b]`` is the CRC register after shifting byte ``b`` through a zero register."""


def crc8(data: bytes | bytearray | memoryview) -> int:
    """CRC-8/SAE-J1850 of ``data`` (any bytes-like object)."""
    crc = INIT
    for byte in memoryview(data).cast("B"):
        crc = TABLE[crc ^ byte]
    return crc ^ XOR_OUT


def frame_crc(arbitration_id: int, payload: bytes | bytearray | memoryview) -> int:
    """CRC-8/SAE-J1850 over the ID (low byte, high byte) and ``payload[0:7]``."""
    table = TABLE
    crc = table[INIT ^ (arbitration_id & 0xFF)]
    crc = table[crc ^ ((arbitration_id >> 8) & 0xFF)]
    crc = table[crc ^ payload[0]]
    crc = table[crc ^ payload[1]]
    crc = table[crc ^ payload[2]]
    crc = table[crc ^ payload[3]]
    crc = table[crc ^ payload[4]]
    crc = table[crc ^ payload[5]]
    crc = table[crc ^ payload[6]]
    return crc ^ XOR_OUT
