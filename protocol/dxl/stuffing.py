"""Byte stuffing of DYNAMIXEL Protocol 2.0 bodies (dynamixel.md §1.4).

The *region* is the part of a packet that is stuffed: from the INST byte through the last
parameter (status packets: INST, ERR and data), never the header, ID, LEN or CRC.

* Transmit: after every ``FF FF FD`` in the region insert one ``FD``. Occurrences cannot overlap
  (``FD`` is not ``FF``), so the stuffed size is ``len(region) + region.count(FF FF FD)``.
* Receive (stream-correct rule): drop an ``FD`` exactly when the three bytes before it *in the
  received stream* are ``FF FF FD``. This is the inverse of transmit for every region. The
  ROBOTIS Python SDK instead tests bytes it has already rewritten in place and drops a real
  ``FD`` in rare bodies such as ``55 FF FF FD FF FD FD``.

A received region in which some ``FF FF FD`` is *not* followed by ``FD`` cannot be a stuffed
body; :func:`unstuff` rejects it, :func:`unstuff_lenient` takes such a region unchanged (the
Python SDK 4.1.0 sends its instruction packets unstuffed, see :mod:`protocol.dxl.parser`).
"""

from __future__ import annotations

from protocol.dxl.constants import STUFF_BYTE, STUFF_TRIGGER, BytesLike
from protocol.dxl.errors import StuffingError

_TRIGGER_SIZE = len(STUFF_TRIGGER)


def stuffed_size(region: bytes | bytearray) -> int:
    """Size in bytes of ``region`` after stuffing."""
    return len(region) + region.count(STUFF_TRIGGER)


def stuff_into(src: bytes | bytearray, start: int, end: int, dst: bytearray, dst_start: int) -> int:
    """Write ``src[start:end]`` stuffed into ``dst`` at ``dst_start``; return the bytes written.

    ``dst`` must be large enough (at most ``(end - start) * 4 // 3 + 1`` bytes are written).
    Copies go through memoryviews, so nothing that outlives the call is allocated.
    """
    src_view = memoryview(src)
    out = dst_start
    pos = start
    while True:
        hit = src.find(STUFF_TRIGGER, pos, end)
        if hit < 0:
            size = end - pos
            dst[out : out + size] = src_view[pos:end]
            return out + size - dst_start
        cut = hit + _TRIGGER_SIZE
        size = cut - pos
        dst[out : out + size] = src_view[pos:cut]
        out += size
        dst[out] = STUFF_BYTE
        out += 1
        pos = cut


def stuff(region: BytesLike) -> bytes:
    """The stuffed form of ``region`` (a new ``bytes``)."""
    src = bytes(region)
    if STUFF_TRIGGER not in src:
        return src
    dst = bytearray(stuffed_size(src))
    stuff_into(src, 0, len(src), dst, 0)
    return bytes(dst)


def unstuff_into(
    src: bytes | bytearray, start: int, end: int, dst: bytearray, dst_start: int
) -> int:
    """Unstuff ``src[start:end]`` into ``dst`` at ``dst_start``; return the bytes written.

    Returns ``-(offset + 1)`` instead, where ``offset`` is relative to ``start``, if an
    ``FF FF FD`` is not followed by the stuffing ``FD`` (then ``dst`` holds a partial result).
    ``dst`` needs ``end - start`` bytes at most. No allocation outlives the call.
    """
    src_view = memoryview(src)
    out = dst_start
    pos = start
    while True:
        hit = src.find(STUFF_TRIGGER, pos, end)
        if hit < 0:
            size = end - pos
            dst[out : out + size] = src_view[pos:end]
            return out + size - dst_start
        cut = hit + _TRIGGER_SIZE
        if cut >= end or src[cut] != STUFF_BYTE:
            return -(hit - start + 1)
        size = cut - pos
        dst[out : out + size] = src_view[pos:cut]
        out += size
        pos = cut + 1


def find_unstuffed_trigger(
    region: bytes | bytearray, start: int = 0, end: int | None = None
) -> int:
    """Offset (from ``start``) of the first ``FF FF FD`` without its stuffing ``FD``, or -1."""
    if end is None:
        end = len(region)
    pos = start
    while True:
        hit = region.find(STUFF_TRIGGER, pos, end)
        if hit < 0:
            return -1
        cut = hit + _TRIGGER_SIZE
        if cut >= end or region[cut] != STUFF_BYTE:
            return hit - start
        pos = cut + 1


def unstuff(region: BytesLike) -> bytes:
    """The unstuffed form of a stuffed ``region``; :class:`StuffingError` if it is not one."""
    src = bytes(region)
    if STUFF_TRIGGER not in src:
        return src
    dst = bytearray(len(src))
    written = unstuff_into(src, 0, len(src), dst, 0)
    if written < 0:
        offset = -written - 1
        raise StuffingError(
            f"FF FF FD at region offset {offset} is not followed by the stuffing FD",
            data=src,
            offset=offset,
        )
    return bytes(dst[:written])


def unstuff_lenient(region: BytesLike) -> tuple[bytes, bool]:
    """Unstuff if ``region`` is a valid stuffed body, else take it as sent unstuffed.

    Returns ``(body, raw)``: ``raw`` is True when some ``FF FF FD`` lacks its stuffing ``FD``,
    which only an unstuffing sender (the Python SDK 4.1.0) produces; then ``body`` is ``region``
    unchanged. Ambiguity that no receiver can resolve: an unstuffed sender's ``FF FF FD FD`` looks
    exactly like a stuffed ``FF FF FD`` and is read as one.
    """
    src = bytes(region)
    if find_unstuffed_trigger(src) >= 0:
        return src, True
    return unstuff(src), False
