"""The check and the values of one layout's 3-vector frames, fused for a reader's hot loop.

:func:`checker_for` and :func:`values_writer_for` of :mod:`protocol.can.frames` are generic:
a call to ``check_vector_frame``, which calls ``_check``, which calls ``frame_crc``, and a
writer that looks each field's LSB up. For 3-vector frames :func:`fast_vector_reader` makes,
once per layout, the same two steps as single functions:

* ``check(layout, data)`` -> the raw fields and status byte, as ``check_vector_frame`` returns
  them: the CRC-8 by one ``fastcrc`` call over all eight bytes, continued from the CRC the
  frame's arbitration ID leaves (computed once), the status's reserved bits and the invalid raw
  value looked at in one pass. A frame that fails any check is handed to ``check_vector_frame``
  itself, which raises its error (CanCrcError, CanFrameError) with its message: the same outcome
  for every frame.
* ``write(layout, raw, out)`` -> ``vector_values_into``: ``out[i] = raw[i] * lsb_i``, the LSBs
  read once.

Orientation frames keep the generic values writer; :func:`fast_quaternion_check` is their
check the same way (the same CRC, then ``check_quaternion_frame``'s unit-sphere test with its
arithmetic, the generic check for any frame that fails).

The CRC over the data *and* the received CRC byte: the register after a frame's seven data
bytes is ``r``, its CRC byte ``r ^ XOR_OUT`` if good; shifting the CRC byte in then leaves
``TABLE[r ^ byte]``, which is ``TABLE[XOR_OUT]`` exactly when the byte is good (the table is a
bijection: the polynomial has a constant term). So the eight-byte CRC equals one constant, the
residue, for every good frame and only for them: one call of about 0.1 us instead of seven table
steps in Python (0.5 us), with no slice of the payload.
"""

from __future__ import annotations

import struct
from collections.abc import Callable

import fastcrc

from protocol.can.codec import (
    _UNIT_SUM_TOLERANCE,
    FloatOut,
    Payload,
    check_quaternion_frame,
    check_vector_frame,
)
from protocol.can.crc8 import TABLE, XOR_OUT, frame_crc
from protocol.can.layout import (
    DATA_BYTES,
    QUATERNION_INDEX_MASK,
    QUATERNION_LSB,
    RAW_INVALID,
    RESERVED_MASK,
    FrameKind,
    FrameLayout,
)

RawFrame = tuple[int, int, int, int]
_FIELDS = struct.Struct("<hhhB").unpack_from  # codec._FRAME: x, y, z, status
_VECTOR_RESERVED = RESERVED_MASK | QUATERNION_INDEX_MASK


Checker = Callable[[FrameLayout, Payload], RawFrame]
ValuesWriter = Callable[[FrameLayout, RawFrame, FloatOut], None]
#: CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF); ``initial`` is a CRC to continue.
_CRC8 = fastcrc.crc8.sae_j1850
_UNIT_SUM_LIMIT = 1.0 + _UNIT_SUM_TOLERANCE  # check_quaternion_frame's bound, the same float


def frame_crc_start(arbitration_id: int) -> tuple[int, int]:
    """``(id_crc, residue)``: the CRC of the ID's two bytes (low, high), which ``_CRC8``
    continues over a payload, and the CRC of a good eight-byte payload from there (see the
    module docstring; both made from ``frame_crc`` itself, not from constants)."""
    id_crc = _CRC8(bytes((arbitration_id & 0xFF, (arbitration_id >> 8) & 0xFF)))
    good = bytearray(DATA_BYTES)
    good[DATA_BYTES - 1] = frame_crc(arbitration_id, good)
    residue = _CRC8(good, id_crc)
    if residue != TABLE[XOR_OUT] ^ XOR_OUT:  # the algebra above, held to the table
        raise AssertionError(f"CRC-8 residue 0x{residue:02X} of ID 0x{arbitration_id:03X}")
    return id_crc, residue


def fast_vector_reader(layout: FrameLayout) -> tuple[Checker, ValuesWriter]:
    """``(check, write)`` for ``layout``'s frames (see the module docstring); ValueError for an
    orientation layout."""
    if layout.kind is FrameKind.QUATERNION:
        raise ValueError(f"{layout.name}: orientation frames keep the generic check")
    id_crc, residue = frame_crc_start(layout.arbitration_id)
    crc8 = _CRC8
    lsb_x, lsb_y, lsb_z = (field.lsb for field in layout.fields)

    def check(layout: FrameLayout, data: Payload) -> RawFrame:
        if len(data) == DATA_BYTES and crc8(data, id_crc) == residue:
            raw = _FIELDS(data)
            x, y, z, status = raw
            if not (
                status & _VECTOR_RESERVED
                or x == RAW_INVALID
                or y == RAW_INVALID
                or z == RAW_INVALID
            ):
                return raw
        return check_vector_frame(layout, data)  # raises the error the generic check raises

    def write(layout: FrameLayout, raw: RawFrame, out: FloatOut) -> None:
        out[0] = raw[0] * lsb_x
        out[1] = raw[1] * lsb_y
        out[2] = raw[2] * lsb_z

    return check, write


def fast_quaternion_check(layout: FrameLayout) -> Checker:
    """``check(layout, data)`` of ``layout``'s orientation frames: ``check_quaternion_frame``'s
    result, the CRC as for 3-vector frames (module docstring); ValueError for another kind."""
    if layout.kind is not FrameKind.QUATERNION:
        raise ValueError(f"{layout.name}: not an orientation frame")
    id_crc, residue = frame_crc_start(layout.arbitration_id)
    crc8, lsb, limit = _CRC8, QUATERNION_LSB, _UNIT_SUM_LIMIT

    def check(layout: FrameLayout, data: Payload) -> RawFrame:
        if len(data) == DATA_BYTES and crc8(data, id_crc) == residue:
            raw = _FIELDS(data)
            x, y, z, status = raw
            if not (
                status & RESERVED_MASK or x == RAW_INVALID or y == RAW_INVALID or z == RAW_INVALID
            ):
                a = x * lsb  # check_quaternion_frame's numbers, in its order
                b = y * lsb
                c = z * lsb
                if a * a + b * b + c * c <= limit:
                    return raw
        return check_quaternion_frame(layout, data)  # raises the generic check's error

    return check
