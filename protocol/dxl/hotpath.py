"""The per-cycle bus work, preallocated: Sync Write encoding and Sync Read requests/decoding.

* :class:`SyncWriteEncoder` — one Sync Write of an ``size``-byte item (1, 2 or 4 bytes, signed
  or not) at ``address`` for a fixed list of IDs. :meth:`SyncWriteEncoder.encode` packs the
  values with ``struct.Struct.pack_into`` into a preallocated ``bytearray``, stuffs only when an
  ``FF FF FD`` actually occurs (which changes LEN and the size), and returns a ``memoryview`` of
  the packet, valid until the next ``encode``. Nothing that outlives the call is allocated.
* :class:`SyncReadRequest` — a (Fast) Sync Read packet built once, and the sizes of its replies.
* :class:`protocol.dxl.hotpath_read.SyncReadDecoder` (re-exported here) — the replies decoded
  into preallocated arrays, with a status per motor instead of exceptions.

Values are raw register units (e.g. PRO-R Goal Torque, 16.11328 mA per LSB); conversion from SI
happens once, in the bus driver, with the control-table data.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np

from protocol.dxl.constants import MAX_LENGTH, PREFIX_SIZE, STUFF_TRIGGER
from protocol.dxl.crc import PrefixedCrc, crc16
from protocol.dxl.errors import DxlArgumentError
from protocol.dxl.hotpath_read import Field, MotorStatus, SyncReadDecoder, check_ids
from protocol.dxl.instructions import build_sync_read, build_sync_write
from protocol.dxl.status import SEGMENT_OVERHEAD
from protocol.dxl.stuffing import stuff_into

__all__ = ["Field", "MotorStatus", "SyncReadDecoder", "SyncReadRequest", "SyncWriteEncoder"]

_PACK_FORMATS = {
    (1, False): "<B",
    (1, True): "<b",
    (2, False): "<H",
    (2, True): "<h",
    (4, False): "<I",
    (4, True): "<i",
}
# Sync Write parameters before the first item: address (2) and item length (2).
_ITEMS_AT = PREFIX_SIZE + 1 + 4


class SyncWriteEncoder:
    """Preallocated Sync Write of one item for fixed IDs; see the module docstring."""

    def __init__(self, address: int, size: int, ids: Sequence[int], *, signed: bool = True) -> None:
        fmt = _PACK_FORMATS.get((size, bool(signed)))
        if fmt is None:
            raise DxlArgumentError(f"item size {size} is not 1, 2 or 4 bytes")
        self.ids = check_ids(ids)
        self.address = address
        self.size = size
        self.signed = bool(signed)
        # Zero values never need stuffing (IDs are <= 0xFC, the length byte <= 4), so this is
        # the plain packet with every constant byte in place.
        self._stage = bytearray(build_sync_write(address, size, [(i, bytes(size)) for i in ids]))
        self._crc_at = len(self._stage) - 2
        # Header, ID, LEN, INST, address and size never change in the plain packet.
        self._crc = PrefixedCrc(self._stage[:_ITEMS_AT], self._crc_at)
        self._offsets = tuple(_ITEMS_AT + k * (1 + size) + 1 for k in range(len(self.ids)))
        self._pack = struct.Struct(fmt).pack_into
        region = self._crc_at - PREFIX_SIZE
        self._out = bytearray(PREFIX_SIZE + region + region // 3 + 1 + 2)
        self._plain = memoryview(self._stage)
        self._out_view = memoryview(self._out)
        #: Size in bytes of the packet returned by the last :meth:`encode`.
        self.length = len(self._stage)

    def encode(self, values: np.ndarray | Sequence[int]) -> memoryview:
        """The Sync Write packet carrying ``values`` (one int per ID, raw units).

        Raises :class:`DxlArgumentError` naming the motor if a value is not an int that fits the
        item (clamp before encoding). The returned view is overwritten by the next call.
        """
        if len(values) != len(self._offsets):
            raise DxlArgumentError(f"{len(values)} values for {len(self._offsets)} IDs")
        if isinstance(values, np.ndarray):
            values = values.tolist()
        pack, stage = self._pack, self._stage
        try:
            for offset, value in zip(self._offsets, values, strict=True):
                pack(stage, offset, value)
        except struct.error:
            raise self._bad_value(values) from None
        crc_at = self._crc_at
        if stage.find(STUFF_TRIGGER, PREFIX_SIZE, crc_at) >= 0:
            return self._encode_stuffed()
        crc = self._crc(stage)
        stage[crc_at] = crc & 0xFF
        stage[crc_at + 1] = crc >> 8
        self.length = crc_at + 2
        return self._plain

    def _encode_stuffed(self) -> memoryview:
        """The rare path: copy the staged packet stuffed into the output buffer."""
        out = self._out
        out[:PREFIX_SIZE] = self._plain[:PREFIX_SIZE]
        end = PREFIX_SIZE + stuff_into(self._stage, PREFIX_SIZE, self._crc_at, out, PREFIX_SIZE)
        length = end - PREFIX_SIZE + 2
        if length > MAX_LENGTH:
            raise DxlArgumentError(f"stuffed Sync Write LEN {length} exceeds {MAX_LENGTH}")
        out[5] = length & 0xFF
        out[6] = length >> 8
        crc = crc16(out, 0, end)
        out[end] = crc & 0xFF
        out[end + 1] = crc >> 8
        self.length = end + 2
        return self._out_view[: end + 2]

    def _bad_value(self, values: Sequence[object]) -> DxlArgumentError:
        kind = "int" if self.signed else "uint"
        for dxl_id, value in zip(self.ids, values, strict=True):
            try:
                self._pack(bytearray(self.size), 0, value)
            except struct.error:
                problem = f"does not fit {kind}{8 * self.size}"
                if not isinstance(value, int):
                    problem = "is not an integer"
                return DxlArgumentError(f"ID {dxl_id}: value {value!r} {problem}", dxl_id=dxl_id)
        return DxlArgumentError(f"values {values!r} cannot be packed")


class SyncReadRequest:
    """A (Fast) Sync Read of ``length`` bytes at ``address`` for ``ids``, built once."""

    def __init__(
        self, address: int, length: int, ids: Sequence[int], *, fast: bool = False
    ) -> None:
        self.ids = check_ids(ids)
        self.address = address
        self.length = length
        self.fast = fast
        #: The instruction packet to send every cycle.
        self.packet: bytes = build_sync_read(address, length, self.ids, fast=fast)

    @property
    def reply_size(self) -> int:
        """Bytes of all replies without stuffing (stuffing may add a few)."""
        n = len(self.ids)
        if self.fast:
            return PREFIX_SIZE + 1 + n * (self.length + SEGMENT_OVERHEAD)
        return n * (PREFIX_SIZE + 4 + self.length)

    def decoder(self, fields: Sequence[Field]) -> SyncReadDecoder:
        """A decoder for this request's replies with the given field layout."""
        return SyncReadDecoder(self.ids, self.length, fields, fast=self.fast)
