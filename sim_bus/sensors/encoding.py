"""The sensor nodes' frame encoders: :mod:`protocol.can.codec`'s, with per-layout constants.

:func:`fast_encoder_for` gives a callable with the signature and the results of
``protocol.can.encoder_for(layout)`` (the same 8 bytes, the same saturation flag, the same
operations on the same floats): the field LSBs and the CRC-8 register after the arbitration ID
are looked up once, and the frame is packed and its CRC computed inline. A value the protocol
encoder refuses (not finite, a zero quaternion) is handed to it, so it raises its own error.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Sequence

from protocol.can import FrameLayout, encoder_for
from protocol.can.crc8 import INIT, TABLE, XOR_OUT
from protocol.can.layout import (
    COUNTER_MASK,
    QUATERNION_INDEX_SHIFT,
    QUATERNION_LSB,
    RAW_MAX,
    SATURATED_BIT,
    FrameKind,
)

Encoder = Callable[[FrameLayout, Sequence[float], int, bytearray], bool]
_PACK = struct.Struct("<hhhB").pack_into
_isfinite = math.isfinite


def _id_register(arbitration_id: int) -> int:
    """The CRC-8 register after the ID's low and high bytes (``frame_crc``'s first steps)."""
    crc = TABLE[INIT ^ (arbitration_id & 0xFF)]
    return TABLE[crc ^ ((arbitration_id >> 8) & 0xFF)]


def _finish(out: bytearray, register: int, x: int, y: int, z: int, status: int) -> None:
    """Pack the three raw fields and the status byte, then the CRC-8 over ID + bytes 0..6."""
    _PACK(out, 0, x, y, z, status)
    table = TABLE
    crc = table[register ^ out[0]]
    crc = table[crc ^ out[1]]
    crc = table[crc ^ out[2]]
    crc = table[crc ^ out[3]]
    crc = table[crc ^ out[4]]
    crc = table[crc ^ out[5]]
    crc = table[crc ^ status]
    out[7] = crc ^ XOR_OUT


class _VectorEncoder:
    def __init__(self, layout: FrameLayout) -> None:
        self.lsb = tuple(field.lsb for field in layout.fields[:3])
        self.register = _id_register(layout.arbitration_id)

    def __call__(
        self, layout: FrameLayout, values: Sequence[float], counter: int, out: bytearray
    ) -> bool:
        x, y, z = values[0], values[1], values[2]
        lx, ly, lz = self.lsb
        sx, sy, sz = float(x) / lx, float(y) / ly, float(z) / lz
        if not (_isfinite(sx) and _isfinite(sy) and _isfinite(sz)):
            return encoder_for(layout)(layout, values, counter, out)  # raises
        rx, ry, rz = round(sx), round(sy), round(sz)
        saturated = False
        if not -RAW_MAX <= rx <= RAW_MAX:
            rx, saturated = (RAW_MAX if rx > 0 else -RAW_MAX), True
        if not -RAW_MAX <= ry <= RAW_MAX:
            ry, saturated = (RAW_MAX if ry > 0 else -RAW_MAX), True
        if not -RAW_MAX <= rz <= RAW_MAX:
            rz, saturated = (RAW_MAX if rz > 0 else -RAW_MAX), True
        status = (counter & COUNTER_MASK) | (SATURATED_BIT if saturated else 0)
        _finish(out, self.register, rx, ry, rz, status)
        return saturated


class _QuaternionEncoder:
    def __init__(self, layout: FrameLayout) -> None:
        self.register = _id_register(layout.arbitration_id)

    def __call__(
        self, layout: FrameLayout, wxyz: Sequence[float], counter: int, out: bytearray
    ) -> bool:
        q = (float(wxyz[0]), float(wxyz[1]), float(wxyz[2]), float(wxyz[3]))
        norm = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
        if not _isfinite(norm) or norm < 1e-9:
            return encoder_for(layout)(layout, wxyz, counter, out)  # raises
        largest, size = 0, abs(q[0])
        for i in (1, 2, 3):  # the first largest |component|, as max() picks it
            if abs(q[i]) > size:
                largest, size = i, abs(q[i])
        scale = (1.0 if q[largest] >= 0.0 else -1.0) / (norm * QUATERNION_LSB)
        raws = [max(-RAW_MAX, min(RAW_MAX, round(q[i] * scale))) for i in range(4) if i != largest]
        status = (counter & COUNTER_MASK) | (largest << QUATERNION_INDEX_SHIFT)
        _finish(out, self.register, raws[0], raws[1], raws[2], status)
        return False


def fast_encoder_for(layout: FrameLayout) -> Encoder:
    """The encoder of ``layout``'s kind (see the module docstring)."""
    if layout.kind is FrameKind.QUATERNION:
        return _QuaternionEncoder(layout)
    return _VectorEncoder(layout)
