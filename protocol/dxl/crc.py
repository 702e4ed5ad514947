"""CRC-16 of DYNAMIXEL Protocol 2.0 (CRC-16/BUYPASS): poly 0x8005, init 0, MSB first, no XOR out.

The check value of ``b"123456789"`` is 0xFEE8 (dynamixel.md §1.3). The CRC covers a packet from
its first header byte to its last parameter, as transmitted (stuffed); it goes on the wire low
byte first. Because there is no final XOR or reflection, the CRC register after some bytes *is*
the CRC of those bytes, so ``crc16(b, crc=crc16(a)) == crc16(a + b)``: the running CRCs of a
Fast Sync Read reply are continuations.

Computed by ``fastcrc`` (Rust, ``fastcrc.crc16.umts``: the catalogue's name of these same
parameters): about 0.2 us for a 20-byte status packet against 2-3 us for a two-byte table loop
in Python, and every cycle checks or makes some 40 packets on each side of the bus. The
byte-wise table (:data:`BYTE_TABLE`, :func:`crc16_bytewise`, the SDK's algorithm) stays as the
pure-Python reference the tests hold it against.
"""

from __future__ import annotations

import fastcrc

from protocol.dxl.constants import BytesLike
from protocol.dxl.errors import DxlArgumentError

POLYNOMIAL = 0x8005
_UMTS = fastcrc.crc16.umts  # poly 0x8005, init 0, no reflection, no XOR out: CRC-16/BUYPASS

crc16_continued = _UMTS
"""``crc16_continued(data, crc)``: the CRC-16 of the whole bytes-like ``data`` from register
``crc``, with none of :func:`crc16`'s range checks (for hot paths that sliced ``data`` already)."""


def _byte_table() -> tuple[int, ...]:
    """Classic table: CRC register after shifting one byte ``i`` through a zero register."""
    table = []
    for i in range(256):
        reg = i << 8
        for _ in range(8):
            reg = ((reg << 1) ^ POLYNOMIAL) if reg & 0x8000 else (reg << 1)
            reg &= 0xFFFF
        table.append(reg)
    return tuple(table)


BYTE_TABLE: tuple[int, ...] = _byte_table()


def crc16(data: BytesLike, start: int = 0, end: int | None = None, crc: int = 0) -> int:
    """CRC-16 of ``data[start:end]``, continuing from the register value ``crc``.

    ``data`` is any bytes-like object (bytes, bytearray, memoryview, numpy uint8 array); no copy
    is made. Returns the 16-bit CRC (put on the wire as ``crc & 0xFF, crc >> 8``).
    An empty range (``end <= start``) leaves ``crc`` as it is; a range reaching outside the
    data raises :class:`~protocol.dxl.errors.DxlArgumentError` naming it.
    """
    if type(data) is bytearray or type(data) is bytes:
        size = len(data)
        view: BytesLike = data
    else:
        view = memoryview(data)
        if view.format != "B" or view.ndim != 1:
            view = view.cast("B")
        size = len(view)
    stop = size if end is None else end
    if stop <= start:
        return crc
    if start < 0 or stop > size:
        raise DxlArgumentError(
            f"CRC range [{start}:{end}] reaches outside the {size} bytes of data"
        )
    if start or stop != size:
        view = memoryview(view)[start:stop]
    return _UMTS(view, crc)


class PrefixedCrc:
    """:func:`crc16` of ``data[0:length]`` for data that always start with ``prefix``: the
    prefix's CRC is computed once and continued over the rest, without crc16's checks."""

    def __init__(self, prefix: BytesLike, length: int) -> None:
        if not 0 < len(prefix) <= length:
            raise DxlArgumentError(f"CRC prefix of {len(prefix)} bytes for {length} bytes")
        self.start = len(prefix)
        self.length = length
        self.register = crc16(prefix)

    def __call__(self, data: bytes | bytearray) -> int:
        """The CRC of ``data[0:length]`` (``data`` must start with the prefix)."""
        return _UMTS(memoryview(data)[self.start : self.length], self.register)


def crc16_bytewise(data: BytesLike, crc: int = 0) -> int:
    """The same CRC one byte per step (the SDK's algorithm); a reference for tests."""
    table = BYTE_TABLE
    for byte in memoryview(data).cast("B"):
        crc = ((crc << 8) & 0xFF00) ^ table[(crc >> 8) ^ byte]
    return crc
