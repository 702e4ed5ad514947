"""Encode and decode the sensor frames of :mod:`protocol.can.layout`; pure, allocation-light.

``encode_*_into`` write 8 bytes into a caller's buffer (``struct.pack_into``) and saturate:
a value beyond a field's range is clipped to the range and the frame's ``saturated`` bit set.
``decode_*_into`` check the whole frame (length, CRC, status bits, raw values) before they
write the SI values into the caller's array, so a bad frame never changes the output; they
return the status byte (counter in bits 0..3, see :mod:`protocol.can.layout`). They are
``check_*_frame`` (every check; the raw fields and status, nothing written) then
``*_values_into`` (the SI values of checked raw fields), which a reader that judges a frame's
counter between the two calls uses separately.
"""

from __future__ import annotations

import math
import struct
from typing import Protocol

from protocol.can.crc8 import frame_crc
from protocol.can.errors import CanCrcError, CanEncodeError, CanFrameError
from protocol.can.layout import (
    COUNTER_MASK,
    CRC_OFFSET,
    DATA_BYTES,
    QUATERNION_INDEX_MASK,
    QUATERNION_INDEX_SHIFT,
    QUATERNION_LSB,
    RAW_INVALID,
    RAW_MAX,
    RESERVED_MASK,
    SATURATED_BIT,
    STATUS_OFFSET,
    FrameLayout,
)

_FRAME = struct.Struct("<hhhB")
_UNIT_SUM_TOLERANCE = 4.0 * QUATERNION_LSB
"""Slack on a^2 + b^2 + c^2 <= 1 for the rounding of the three sent components."""

Payload = bytes | bytearray | memoryview


class Indexable(Protocol):
    """Anything indexable by ``int`` that yields a number (a sequence, a numpy array)."""

    def __getitem__(self, index: int, /) -> float: ...


class FloatOut(Protocol):
    """A caller-owned output: ``out[i] = value`` (a numpy array, a list)."""

    def __setitem__(self, index: int, value: float, /) -> None: ...


def _raw(layout: FrameLayout, index: int, value: float) -> tuple[int, bool]:
    """Raw ``int16`` of field ``index`` and whether it had to be clipped."""
    scaled = float(value) / layout.fields[index].lsb
    if not math.isfinite(scaled):
        raise CanEncodeError(
            f"{layout.fields[index].name} is {value!r}, not a finite number",
            arbitration_id=layout.arbitration_id,
            offset=layout.fields[index].offset,
        )
    raw = round(scaled)
    if raw > RAW_MAX:
        return RAW_MAX, True
    if raw < -RAW_MAX:
        return -RAW_MAX, True
    return raw, False


def _finish(layout: FrameLayout, out: bytearray, raws: tuple[int, int, int], status: int) -> None:
    _FRAME.pack_into(out, 0, raws[0], raws[1], raws[2], status)
    out[CRC_OFFSET] = frame_crc(layout.arbitration_id, out)


def encode_vector_into(
    layout: FrameLayout, values: Indexable, counter: int, out: bytearray
) -> bool:
    """Write a 3-vector frame (SI ``values[0..2]``) into ``out[0:8]``; True if it saturated."""
    x, sat_x = _raw(layout, 0, values[0])
    y, sat_y = _raw(layout, 1, values[1])
    z, sat_z = _raw(layout, 2, values[2])
    saturated = sat_x or sat_y or sat_z
    status = (counter & COUNTER_MASK) | (SATURATED_BIT if saturated else 0)
    _finish(layout, out, (x, y, z), status)
    return saturated


def encode_quaternion_into(
    layout: FrameLayout, wxyz: Indexable, counter: int, out: bytearray
) -> bool:
    """Write an orientation frame (quaternion ``w, x, y, z``, normalised here) into ``out``.

    Never saturates (returns False); a non-finite or zero quaternion raises CanEncodeError.
    """
    q = (float(wxyz[0]), float(wxyz[1]), float(wxyz[2]), float(wxyz[3]))
    norm = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if not math.isfinite(norm) or norm < 1e-9:
        raise CanEncodeError(
            f"quaternion {q!r} has no rotation (norm {norm!r})",
            arbitration_id=layout.arbitration_id,
            offset=0,
        )
    largest = max(range(4), key=lambda i: abs(q[i]))
    scale = (1.0 if q[largest] >= 0.0 else -1.0) / (norm * QUATERNION_LSB)
    # Clipping only catches rounding at exactly 1/sqrt(2); it is not out-of-range saturation.
    raws = tuple(max(-RAW_MAX, min(RAW_MAX, round(q[i] * scale))) for i in range(4) if i != largest)
    status = (counter & COUNTER_MASK) | (largest << QUATERNION_INDEX_SHIFT)
    _finish(layout, out, raws, status)  # type: ignore[arg-type]
    return False


def _check(layout: FrameLayout, data: Payload, reserved: int) -> tuple[int, int, int, int]:
    """Validate a received frame; the raw fields and the status byte."""
    aid = layout.arbitration_id
    if len(data) != DATA_BYTES:
        offset = min(len(data), DATA_BYTES)
        raise CanFrameError(
            f"{layout.name} has {len(data)} data bytes, expected {DATA_BYTES}",
            arbitration_id=aid,
            data=data,
            offset=offset,
        )
    expected = frame_crc(aid, data)
    if data[CRC_OFFSET] != expected:
        raise CanCrcError(
            f"{layout.name} CRC-8 is 0x{data[CRC_OFFSET]:02X}, expected 0x{expected:02X}",
            arbitration_id=aid,
            data=data,
            offset=CRC_OFFSET,
        )
    x, y, z, status = _FRAME.unpack_from(data)
    if status & reserved:
        raise CanFrameError(
            f"{layout.name} status 0x{status:02X} has reserved bits 0x{status & reserved:02X} set",
            arbitration_id=aid,
            data=data,
            offset=STATUS_OFFSET,
        )
    if x == RAW_INVALID or y == RAW_INVALID or z == RAW_INVALID:
        index = (x, y, z).index(RAW_INVALID)
        raise CanFrameError(
            f"{layout.fields[index].name} is the invalid raw value -32768",
            arbitration_id=aid,
            data=data,
            offset=layout.fields[index].offset,
        )
    return x, y, z, status


def check_vector_frame(layout: FrameLayout, data: Payload) -> tuple[int, int, int, int]:
    """Check a received 3-vector frame; its raw fields and status byte (nothing written)."""
    return _check(layout, data, RESERVED_MASK | QUATERNION_INDEX_MASK)


def vector_values_into(layout: FrameLayout, raw: tuple[int, int, int, int], out: FloatOut) -> None:
    """The SI values of a checked 3-vector frame's ``raw`` fields into ``out[0..2]``."""
    fields = layout.fields
    out[0] = raw[0] * fields[0].lsb
    out[1] = raw[1] * fields[1].lsb
    out[2] = raw[2] * fields[2].lsb


def decode_vector_into(layout: FrameLayout, data: Payload, out: FloatOut) -> int:
    """Check a 3-vector frame and write its SI values into ``out[0..2]``; the status byte."""
    raw = check_vector_frame(layout, data)
    vector_values_into(layout, raw, out)
    return raw[3]


def check_quaternion_frame(layout: FrameLayout, data: Payload) -> tuple[int, int, int, int]:
    """Check a received orientation frame (its three components within the unit sphere);
    its raw fields and status byte (nothing written)."""
    raw = _check(layout, data, RESERVED_MASK)
    a = raw[0] * QUATERNION_LSB
    b = raw[1] * QUATERNION_LSB
    c = raw[2] * QUATERNION_LSB
    sum_sq = a * a + b * b + c * c
    if sum_sq > 1.0 + _UNIT_SUM_TOLERANCE:
        raise CanFrameError(
            f"{layout.name} components square to {sum_sq:.6f} > 1: not a unit quaternion",
            arbitration_id=layout.arbitration_id,
            data=data,
            offset=0,
        )
    return raw


def quaternion_values_into(
    layout: FrameLayout, raw: tuple[int, int, int, int], out: FloatOut
) -> None:
    """The unit quaternion of a checked orientation frame's ``raw`` fields into ``out[0..3]``
    (w, x, y, z)."""
    a = raw[0] * QUATERNION_LSB
    b = raw[1] * QUATERNION_LSB
    c = raw[2] * QUATERNION_LSB
    sum_sq = a * a + b * b + c * c
    dropped = math.sqrt(max(0.0, 1.0 - sum_sq))
    largest = (raw[3] & QUATERNION_INDEX_MASK) >> QUATERNION_INDEX_SHIFT
    # Write the three sent components around the one that was left out (no temporaries kept).
    out[0 if largest > 0 else 1] = a
    out[1 if largest > 1 else 2] = b
    out[2 if largest > 2 else 3] = c
    out[largest] = dropped


def decode_quaternion_into(layout: FrameLayout, data: Payload, out: FloatOut) -> int:
    """Check an orientation frame and write the unit quaternion into ``out[0..3]`` (w, x, y, z)."""
    raw = check_quaternion_frame(layout, data)
    quaternion_values_into(layout, raw, out)
    return raw[3]
