"""The check and the values of one layout's 3-vector frames, fused for a reader's hot loop.

:func:`checker_for` and :func:`values_writer_for` of :mod:`protocol.can.frames` are generic:
a call to ``check_vector_frame``, which calls ``_check``, which calls ``frame_crc``, and a
writer that looks each field's LSB up. For 3-vector frames :func:`fast_vector_reader` makes,
once per layout, the same two steps as single functions:

* ``check(layout, data)`` -> the raw fields and status byte, as ``check_vector_frame`` returns
  them: the CRC-8 continued from the register the frame's arbitration ID leaves (computed once),
  the status's reserved bits and the invalid raw value looked at in one pass. A frame that fails
  any check is handed to ``check_vector_frame`` itself, which raises its error (CanCrcError,
  CanFrameError) with its message: the same outcome for every frame.
* ``write(layout, raw, out)`` -> ``vector_values_into``: ``out[i] = raw[i] * lsb_i``, the LSBs
  read once.

Orientation frames have their own check (the unit sphere) and keep the generic functions.
"""

from __future__ import annotations

import struct
from collections.abc import Callable

from protocol.can.codec import FloatOut, Payload, check_vector_frame
from protocol.can.crc8 import INIT, TABLE, XOR_OUT
from protocol.can.layout import (
    CRC_OFFSET,
    DATA_BYTES,
    QUATERNION_INDEX_MASK,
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


def fast_vector_reader(layout: FrameLayout) -> tuple[Checker, ValuesWriter]:
    """``(check, write)`` for ``layout``'s frames (see the module docstring); ValueError for an
    orientation layout."""
    if layout.kind is FrameKind.QUATERNION:
        raise ValueError(f"{layout.name}: orientation frames keep the generic check")
    aid, table = layout.arbitration_id, TABLE
    start = table[table[INIT ^ (aid & 0xFF)] ^ ((aid >> 8) & 0xFF)]  # frame_crc's first steps
    lsb_x, lsb_y, lsb_z = (field.lsb for field in layout.fields)

    def check(layout: FrameLayout, data: Payload) -> RawFrame:
        if len(data) == DATA_BYTES:
            crc = table[start ^ data[0]]
            crc = table[crc ^ data[1]]
            crc = table[crc ^ data[2]]
            crc = table[crc ^ data[3]]
            crc = table[crc ^ data[4]]
            crc = table[crc ^ data[5]]
            crc = table[crc ^ data[6]]
            if crc ^ XOR_OUT == data[CRC_OFFSET]:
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
