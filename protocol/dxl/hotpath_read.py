"""Allocation-free decoding of Sync Read and Fast Sync Read replies into numpy arrays.

A :class:`SyncReadDecoder` is made once per chain for a list of IDs, a block length and a
declarative layout of the fields inside the block (:class:`Field`: name, byte offset, size,
signedness). Each cycle :meth:`SyncReadDecoder.decode` takes the bytes received after the
request and writes, per motor in list order, the field values into preallocated int64 arrays
(``values[name]``, raw register units), the ERR byte into ``error`` and a :class:`MotorStatus`
into ``status``. It never raises on received bytes; the bus master decides what a status means.

Example layouts (addresses from the control tables, dynamixel.md §3): PRO-R block 611..622 is
``Field("position", 0, 4, True), Field("velocity", 4, 4, True), Field("current", 10, 2, True)``
with 2 gap bytes at 8..9; P-series 574..583 is ``current`` (0, 2), ``velocity`` (2, 4),
``position`` (6, 4), all signed.

Checks per ordinary reply: header and reserved byte, ID (replies come in list order; a reply from
a later ID means the ones before it are missing), INST 0x55, LEN, CRC over the stuffed bytes,
the ERR byte, and the unstuffed size. Fast Sync Read: one packet from ID 0xFE whose LEN must be
``1 + N (L + 4)``; each segment's ID, ERR and running CRC are checked on its own (a segment's CRC
is checked continuing from the previous segment's *received* CRC, see ``status.split_fast_reply``).
A motor whose data is not fresh keeps its previous values.

Ordinary replies as they nearly always come (complete, in order, unstuffed, no error number)
take :mod:`protocol.dxl.nominal`'s one-pass check and decode first, which writes exactly what
this general pass would; anything else is judged here. The value, status and ERR arrays may be
the caller's (``out``, ``status_out``, ``error_out``: e.g. a chain's place in a larger frame);
``alerts`` counts the good-CRC replies whose ERR has the alert bit.
"""

from __future__ import annotations

import struct
from collections.abc import Mapping, Sequence
from enum import IntEnum
from typing import NamedTuple

import numpy as np

from protocol.dxl.constants import (
    BROADCAST_ID,
    ERROR_ALERT_BIT,
    ERROR_NUMBER_MASK,
    HEADER,
    MAX_LENGTH,
    MIN_STATUS_LENGTH,
    STATUS_INSTRUCTION,
    STUFF_TRIGGER,
)
from protocol.dxl.crc import crc16
from protocol.dxl.errors import DxlArgumentError
from protocol.dxl.nominal import nominal_replies
from protocol.dxl.packet import check_id
from protocol.dxl.stuffing import unstuff_into


class Field(NamedTuple):
    """One item inside a read block: ``offset`` and ``size`` (1, 2 or 4) in bytes."""

    name: str
    offset: int
    size: int
    signed: bool


class MotorStatus(IntEnum):
    """Outcome per motor of one decode; data are fresh for OK and ALERT only."""

    OK = 0
    TIMEOUT = 1  # no complete reply in the bytes given
    CRC_ERROR = 2
    DEVICE_ERROR = 3  # ERR byte carries an error number; no data decoded
    ALERT = 4  # ERR alert bit alone: data valid, the device reports a hardware problem
    MALFORMED = 5  # wrong LEN / ID / stuffing inside a frame with a good CRC


_FORMATS = {
    (1, False): "<B",
    (1, True): "<b",
    (2, False): "<H",
    (2, True): "<h",
    (4, False): "<I",
    (4, True): "<i",
}
_OK, _TIMEOUT, _CRC, _DEVICE, _ALERT, _MALFORMED = (int(s) for s in MotorStatus)


def check_ids(ids: Sequence[int]) -> tuple[int, ...]:
    """``ids`` as a tuple: at least one, each 0..252, no duplicates."""
    out = tuple(ids)
    if not out:
        raise DxlArgumentError("at least one ID is needed")
    for dxl_id in out:
        check_id(dxl_id, broadcast=False)
    if len(set(out)) != len(out):
        raise DxlArgumentError(f"an ID is listed twice in {list(out)}")
    return out


def _output(given: np.ndarray | None, n: int, dtype: type, name: str) -> np.ndarray:
    """A new zero array of ``n`` ``dtype`` entries, or ``given`` checked to be one (a view
    the caller keeps, e.g. its place in a larger frame)."""
    if given is None:
        return np.zeros(n, dtype=dtype)
    if given.shape != (n,) or given.dtype != dtype or not given.flags.c_contiguous:
        raise DxlArgumentError(
            f"output array for {name} is {given.dtype} {given.shape}, not {n} contiguous "
            f"{np.dtype(dtype)}"
        )
    return given


class SyncReadDecoder:
    """Decoder of the replies to one (Fast) Sync Read; see the module docstring."""

    def __init__(
        self,
        ids: Sequence[int],
        length: int,
        fields: Sequence[Field],
        *,
        fast: bool = False,
        out: Mapping[str, np.ndarray] | None = None,
        status_out: np.ndarray | None = None,
        error_out: np.ndarray | None = None,
    ) -> None:
        self.ids = check_ids(ids)
        if not 1 <= length <= MAX_LENGTH:
            raise DxlArgumentError(f"block length {length} out of range 1..{MAX_LENGTH}")
        self.length = length
        self.fast = fast
        n = len(self.ids)
        given = dict(out) if out is not None else {}
        self.values: dict[str, np.ndarray] = {}
        plan = []
        for field in fields:
            name, offset, size, signed = field
            fmt = _FORMATS.get((size, bool(signed)))
            if fmt is None or name in self.values or not 0 <= offset <= length - size:
                raise DxlArgumentError(f"field {field} does not fit a {length}-byte block")
            self.values[name] = _output(given.pop(name, None), n, np.int64, name)
            plan.append((struct.Struct(fmt).unpack_from, offset, memoryview(self.values[name])))
        if given:
            raise DxlArgumentError(f"output arrays for fields not in the block: {sorted(given)}")
        self._plan = tuple(plan)
        self._outs = tuple(out for _, _, out in plan)
        self.status = _output(status_out, n, np.uint8, "status")
        self.status.fill(_TIMEOUT)
        self.error = _output(error_out, n, np.uint8, "error")
        self.error.fill(0)
        self._status = memoryview(self.status)
        self._error = memoryview(self.error)
        self._index = {dxl_id: i for i, dxl_id in enumerate(self.ids)}
        self._scratch = bytearray(MAX_LENGTH)  # holds any unstuffed body LEN allows
        self._fast_length = 1 + n * (length + 4)
        # Ordinary replies as they nearly always come, checked and decoded in one pass.
        self._nominal = None if fast else nominal_replies(self.ids, length, fields, (_OK, _ALERT))
        #: Motors whose ERR byte (of a reply with a good CRC) has the alert bit, last decode.
        self.alerts = 0

    def field(self, name: str) -> np.ndarray:
        """The preallocated array of one field (raw register units), indexed like ``ids``."""
        return self.values[name]

    def bind(self, buffer: bytearray) -> None:
        """Prepare the decodes of ``buffer`` (the caller's receive buffer, every cycle): the
        nominal path then makes no views of it per call. ``buffer`` (at least one nominal
        reply set long) can no longer be resized; any other buffer still decodes."""
        if self._nominal is not None:
            self._nominal.bind(buffer)

    def decode(self, data: bytes | bytearray, nbytes: int = -1) -> int:
        """Decode ``data[:nbytes]`` (all of it if ``nbytes < 0``); return the fresh motor count."""
        end = len(data) if nbytes < 0 else min(nbytes, len(data))
        nominal = self._nominal
        if nominal is not None and nominal.decode(data, end, self._outs, self._status, self._error):
            self.alerts = nominal.alerts
            return len(self.ids)
        self.alerts = 0
        self.status.fill(_TIMEOUT)
        self.error.fill(0)
        if self.fast:
            return self._decode_fast(data, end)
        return self._decode_replies(data, end)

    def _store(self, src: bytes | bytearray, base: int, i: int) -> None:
        for unpack, offset, out in self._plan:
            out[i] = unpack(src, base + offset)[0]

    def _decode_replies(self, buf: bytes | bytearray, end: int) -> int:
        ids, status, error, index = self.ids, self._status, self._error, self._index
        n, data_length = len(ids), self.length
        fresh = i = pos = 0
        while i < n:
            p = buf.find(HEADER, pos, end)
            if p < 0 or p + 11 > end:
                break
            pos = p + 1
            length = buf[p + 5] | buf[p + 6] << 8
            if buf[p + 3] or buf[p + 7] != STATUS_INSTRUCTION or length < MIN_STATUS_LENGTH:
                continue
            k = i
            dxl_id = buf[p + 4]
            if dxl_id != ids[i]:
                k = index.get(dxl_id, -1)
                if k < i:
                    continue  # not a reply expected here: an echo, a stale reply, garbage
            stop = p + 7 + length
            if length > MAX_LENGTH or stop > end:
                continue  # truncated or a corrupt LEN: a later header may still be good
            # From here the frame decides: replies of the IDs before it are missing (TIMEOUT).
            i = k
            if crc16(buf, p, stop - 2) != buf[stop - 2] | buf[stop - 1] << 8:
                status[i] = _CRC
                i += 1
                continue
            pos = stop
            err = buf[p + 8]
            error[i] = err
            if err & ERROR_ALERT_BIT:
                self.alerts += 1
            if err & ERROR_NUMBER_MASK:
                status[i] = _DEVICE
            elif length == data_length + 4 and buf.find(STUFF_TRIGGER, p + 7, stop - 2) < 0:
                self._store(buf, p + 9, i)
                status[i] = _ALERT if err else _OK
                fresh += 1
            elif unstuff_into(buf, p + 7, stop - 2, self._scratch, 0) == data_length + 2:
                self._store(self._scratch, 2, i)
                status[i] = _ALERT if err else _OK
                fresh += 1
            else:
                status[i] = _MALFORMED
            i += 1
        return fresh

    def _find_fast(self, buf: bytes | bytearray, end: int) -> int:
        """Position of the first fast-reply header (ID 0xFE, INST 0x55) in ``buf``, or -1."""
        pos = 0
        while True:
            p = buf.find(HEADER, pos, end)
            if p < 0 or p + 8 > end:
                return -1
            if not buf[p + 3] and buf[p + 4] == BROADCAST_ID and buf[p + 7] == STATUS_INSTRUCTION:
                return p
            pos = p + 1

    def _decode_fast(self, buf: bytes | bytearray, end: int) -> int:
        ids, status, error = self.ids, self._status, self._error
        data_length = self.length
        p = self._find_fast(buf, end)
        if p < 0:
            return 0
        if buf[p + 5] | buf[p + 6] << 8 != self._fast_length:
            self.status.fill(_MALFORMED)
            return 0
        fresh = 0
        crc_from = p
        register = 0
        seg = p + 8
        for i in range(len(ids)):
            crc_at = seg + 2 + data_length
            if crc_at + 2 > end:
                break
            received = buf[crc_at] | buf[crc_at + 1] << 8
            computed = crc16(buf, crc_from, crc_at, register)
            crc_from, register = crc_at, received
            err = buf[seg]
            if computed == received and buf[seg + 1] == ids[i] and err & ERROR_ALERT_BIT:
                self.alerts += 1
            if computed != received:
                status[i] = _CRC
            elif buf[seg + 1] != ids[i]:
                status[i] = _MALFORMED
            elif err & ERROR_NUMBER_MASK:
                error[i] = err
                status[i] = _DEVICE
            else:
                error[i] = err
                self._store(buf, seg + 2, i)
                status[i] = _ALERT if err else _OK
                fresh += 1
            seg = crc_at + 2
        return fresh
