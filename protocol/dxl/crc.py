"""CRC-16 of DYNAMIXEL Protocol 2.0 (CRC-16/BUYPASS): poly 0x8005, init 0, MSB first, no XOR out.

The check value of ``b"123456789"`` is 0xFEE8 (dynamixel.md §1.3). The CRC covers a packet from
its first header byte to its last parameter, as transmitted (stuffed); it goes on the wire low
byte first. Because there is no final XOR or reflection, the CRC register after some bytes *is*
the CRC of those bytes, so ``crc16(b, crc=crc16(a)) == crc16(a + b)``: the running CRCs of a
Fast Sync Read reply are continuations.

Speed matters (about 560 bytes per 200 Hz cycle): besides the classic 256-entry byte table, a
65 536-entry table advances the register by two bytes per lookup, iterating over a native
``uint16`` view of the data. The register is kept byte-swapped on little-endian machines so that
each step is one XOR and one index. Building the big table costs a few ms at import (it is the
XOR of two 256-entry tables, since the CRC is linear) and about 2.5 MB of memory. For
``bytes`` and ``bytearray`` the words come from one ``struct`` unpack (an unpacker per length,
made once) rather than a memoryview, its slice and its cast on every call.
"""

from __future__ import annotations

import struct
import sys
from collections.abc import Callable, Iterable

from protocol.dxl.constants import BytesLike
from protocol.dxl.errors import DxlArgumentError

POLYNOMIAL = 0x8005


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


def _step(reg: int, byte: int) -> int:
    """Advance the register by one byte (MSB-first table step)."""
    return ((reg << 8) & 0xFF00) ^ BYTE_TABLE[(reg >> 8) ^ byte]


def _swap(word: int) -> int:
    """Swap the two bytes of a 16-bit value."""
    return ((word >> 8) | (word << 8)) & 0xFFFF


_LITTLE_ENDIAN = sys.byteorder == "little"


def _word_entry(index: int) -> int:
    """Entry of the two-byte table, in the register representation used by :func:`crc16`."""
    if _LITTLE_ENDIAN:
        return _swap(_step(_step(_swap(index), 0), 0))
    return _step(_step(index, 0), 0)


def _word_table() -> tuple[int, ...]:
    low = [_word_entry(i) for i in range(256)]
    high = [_word_entry(i << 8) for i in range(256)]
    return tuple([h ^ lo for h in high for lo in low])


WORD_TABLE: tuple[int, ...] = _word_table()


def crc16(data: BytesLike, start: int = 0, end: int | None = None, crc: int = 0) -> int:
    """CRC-16 of ``data[start:end]``, continuing from the register value ``crc``.

    ``data`` is any bytes-like object (bytes, bytearray, memoryview, numpy uint8 array); no copy
    is made. Returns the 16-bit CRC (put on the wire as ``crc & 0xFF, crc >> 8``).
    An empty range (``end <= start``) leaves ``crc`` as it is; a range reaching outside the
    data raises :class:`~protocol.dxl.errors.DxlArgumentError` naming it.
    """
    if type(data) is bytearray or type(data) is bytes:
        stop = len(data) if end is None else end
        if start >= 0 and stop <= len(data):
            # One struct unpack of the words instead of a memoryview, its slice and its cast.
            count = stop - start
            if count <= 0:
                return crc
            last = data[stop - 1] if count & 1 else -1
            return _advance(_words(count >> 1)(data, start), crc, last)
        view = memoryview(data)
    else:
        view = memoryview(data)
        if view.format != "B" or view.ndim != 1:
            view = view.cast("B")
    if end is None:
        end = len(view)
    count = end - start
    if count > 0 and (start < 0 or end > len(view)):
        raise DxlArgumentError(
            f"CRC range [{start}:{end}] reaches outside the {len(view)} bytes of data"
        )
    if count <= 0:
        return crc
    middle = start + (count & ~1)
    return _advance(view[start:middle].cast("H"), crc, view[end - 1] if count & 1 else -1)


def _advance(words: Iterable[int], crc: int, last: int) -> int:
    """The register after the native-order ``uint16`` ``words`` (two bytes per lookup) and,
    if ``last >= 0``, that one odd byte."""
    table = WORD_TABLE
    if _LITTLE_ENDIAN:
        reg = ((crc >> 8) | (crc << 8)) & 0xFFFF
        for word in words:
            reg = table[reg ^ word]
        crc = ((reg >> 8) | (reg << 8)) & 0xFFFF
    else:
        for word in words:
            crc = table[crc ^ word]
    if last >= 0:
        crc = ((crc << 8) & 0xFF00) ^ BYTE_TABLE[(crc >> 8) ^ last]
    return crc


def _words(count: int) -> Callable[[BytesLike, int], tuple[int, ...]]:
    """``unpack_from`` of ``count`` native-order ``uint16`` (what ``cast("H")`` iterates)."""
    unpack = _WORD_UNPACKERS.get(count)
    if unpack is None:
        unpack = _WORD_UNPACKERS[count] = struct.Struct(f"={count}H").unpack_from
    return unpack


#: One unpacker per word count met (packets have a handful of fixed sizes).
_WORD_UNPACKERS: dict[int, Callable[[BytesLike, int], tuple[int, ...]]] = {}


class PrefixedCrc:
    """:func:`crc16` of ``data[0:length]`` for data that always start with ``prefix``: the
    register the prefix's whole words leave is computed once, the rest is crc16's own loop
    (the same words, the same steps) from there, without crc16's checks and look-ups per call.
    Little-endian machines (the word table's order); elsewhere it calls :func:`crc16`.
    """

    def __init__(self, prefix: BytesLike, length: int) -> None:
        if not 0 < len(prefix) <= length:
            raise DxlArgumentError(f"CRC prefix of {len(prefix)} bytes for {length} bytes")
        self.start = len(prefix) & ~1  # crc16 pairs the bytes from the data's first
        self.length = length
        crc = crc16(prefix, 0, self.start)
        self._register = ((crc >> 8) | (crc << 8)) & 0xFFFF  # as _advance keeps it (LE)
        self._words = struct.Struct(f"={(length - self.start) // 2}H").unpack_from
        self._last = length - 1 if (length - self.start) & 1 else -1  # an odd last byte

    def __call__(self, data: bytes | bytearray) -> int:
        """The CRC of ``data[0:length]`` (``data`` must start with the prefix)."""
        if not _LITTLE_ENDIAN:
            return crc16(data, 0, self.length)
        table, reg = WORD_TABLE, self._register
        for word in self._words(data, self.start):
            reg = table[reg ^ word]
        if self._last < 0:
            return ((reg >> 8) | (reg << 8)) & 0xFFFF
        # The odd byte's step on the byte-swapped register: the unswapped CRC's high byte is
        # the register's low byte.
        return (reg & 0xFF00) ^ BYTE_TABLE[(reg & 0xFF) ^ data[self._last]]


def crc16_bytewise(data: BytesLike, crc: int = 0) -> int:
    """The same CRC one byte per step (the SDK's algorithm); a reference for tests."""
    table = BYTE_TABLE
    for byte in memoryview(data).cast("B"):
        crc = ((crc << 8) & 0xFF00) ^ table[(crc >> 8) ^ byte]
    return crc
