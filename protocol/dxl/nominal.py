"""The replies of an ordinary Sync Read as they come when nothing went wrong, in one pass.

Every cycle a chain's replies normally arrive complete, in list order, back to back, unstuffed,
each with its expected header, ID, LEN and INST and an ERR byte without an error number. For
exactly that case :class:`NominalReplies` checks and decodes them with a few calls instead of a
search for each header and a call per field: one count of ``FF FF FD`` (the headers' only:
nothing stuffed), one ``struct`` unpack of every reply (its 8-byte prefix ``FF FF FD 00``, ID,
LEN, INST 0x55 as one little-endian word, compared with the constant one of its motor; ERR;
every field; the received CRC), and the CRC of each reply's ERR and data bytes continued from
the CRC of its constant prefix (computed once per motor; over views of the receive buffer made
once by :meth:`NominalReplies.bind`, so that a chain's every-cycle decode slices nothing).
:meth:`NominalReplies.decode` either finds every reply nominal and writes every motor's values,
ERR byte and status (what :class:`~protocol.dxl.hotpath_read.SyncReadDecoder`'s general pass
writes for such bytes, bit for bit), or writes nothing and returns False: the general pass then
judges the bytes, as it always did. Nothing that outlives a call is allocated.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import NamedTuple

from protocol.dxl.constants import PACKET_START, STATUS_INSTRUCTION, STUFF_TRIGGER
from protocol.dxl.crc import crc16, crc16_continued

#: Bytes of a status packet around its data: header 4, ID, LEN 2, INST, ERR, CRC 2.
_OVERHEAD = 11
_PREFIX = 8  # header, ID, LEN, INST: constant for a motor's replies; ERR follows
_ALERT_BIT = 0x80


class _Field(NamedTuple):
    offset: int
    size: int
    signed: bool


_CODES = {(1, False): "B", (1, True): "b", (2, False): "H", (2, True): "h", (4, False): "I",
          (4, True): "i"}  # fmt: skip


def _block_format(length: int, fields: Sequence[_Field]) -> str | None:
    """``struct`` codes of one block's fields in offset order with pad bytes between, or None
    if two fields overlap."""
    codes, at = [], 0
    for field in fields:
        if field.offset < at:
            return None
        codes.append("x" * (field.offset - at) + _CODES[(field.size, field.signed)])
        at = field.offset + field.size
    return "".join(codes) + "x" * (length - at)


def nominal_replies(
    ids: Sequence[int],
    length: int,
    fields: Sequence[tuple[str, int, int, bool]],
    statuses: tuple[int, int],
) -> NominalReplies | None:
    """The fast path for ordinary replies of ``length``-byte blocks (``statuses``: the codes
    of OK and ALERT), or None where it does not apply (overlapping fields)."""
    by_offset = sorted((_Field(f[1], f[2], bool(f[3])), k) for k, f in enumerate(fields))
    block = _block_format(length, [f for f, _ in by_offset])
    if block is None:
        return None
    return NominalReplies(ids, length, block, tuple(k for _, k in by_offset), statuses)


class NominalReplies:
    """Check-and-decode of nominal replies (see the module docstring).

    ``block`` is one block's ``struct`` codes, ``order[j]`` the index (in the decoder's field
    list) of its j-th field; ``statuses`` the codes of OK and ALERT. ``alerts`` is the number
    of replies whose ERR has the alert bit, after a successful :meth:`decode`.
    """

    def __init__(
        self,
        ids: Sequence[int],
        length: int,
        block: str,
        order: tuple[int, ...],
        statuses: tuple[int, int],
    ) -> None:
        self.ids = tuple(ids)
        self._ok, self._alert = statuses
        self.alerts = 0
        n = len(self.ids)
        self.reply_size = _OVERHEAD + length
        self.size = n * self.reply_size
        status_length = (length + 4).to_bytes(2, "little")
        self._prefixes = tuple(
            PACKET_START + bytes((dxl_id,)) + status_length + bytes((STATUS_INSTRUCTION,))
            for dxl_id in self.ids
        )
        # The CRC covers header to data (9 + length bytes); the first eight (the prefix) are the
        # same for every reply of a motor: their CRC is computed once and continued.
        self._registers = tuple(crc16(p) for p in self._prefixes)
        self._crc_at = _PREFIX + 1 + length
        # One unpack of every reply: its prefix as one little-endian word (compared with the
        # expected prefix's: one int comparison instead of a startswith), ERR, the block's
        # fields and the received CRC.
        self._values = struct.Struct("<" + f"QB{block}H" * n).unpack_from
        self._words = tuple(int.from_bytes(p, "little") for p in self._prefixes)
        per_reply = len(order) + 3
        self._at = tuple(i * per_reply for i in range(n))  # each reply's prefix word
        self._crc_offset = per_reply - 1  # from a reply's prefix word to its received CRC
        self._ranges = tuple((i * self.reply_size + _PREFIX, i * self.reply_size + self._crc_at)
                             for i in range(n))  # fmt: skip
        # (field index, motor, index of the value in the unpacked tuple), every store.
        self._stores = tuple(
            (field, i, self._at[i] + 2 + j) for j, field in enumerate(order) for i in range(n)
        )
        self._zeros = bytes(n)
        self._headers = n
        self._bound: bytearray | None = None
        self._crc_views: tuple[memoryview, ...] = ()

    def bind(self, buffer: bytearray) -> None:
        """Make the CRC ranges of every reply in ``buffer`` once: decodes of this buffer then
        slice nothing (a chain decodes into the same receive buffer every cycle). ``buffer``
        can no longer be resized (views of it are held)."""
        if len(buffer) < self.size:
            raise ValueError(f"buffer of {len(buffer)} bytes for replies of {self.size}")
        view = memoryview(buffer)
        self._crc_views = tuple(view[start:stop] for start, stop in self._ranges)
        self._bound = buffer

    def decode(
        self,
        buf: bytes | bytearray,
        end: int,
        outs: Sequence[memoryview],
        status: memoryview,
        error: memoryview,
    ) -> bool:
        """If ``buf[:end]`` starts with every motor's nominal reply, write each field into
        ``outs`` (decoder field order, one entry per motor), ERR into ``error`` and OK or
        ALERT into ``status`` and return True; else write nothing and return False."""
        if end < self.size:
            return False
        # Every reply's header holds one FF FF FD, and occurrences cannot overlap (FD is not
        # FF): one more anywhere means a stuffed (or malformed) body, for the general pass to
        # unstuff or reject (it may also be only a CRC byte next to data: the general pass's
        # answer is the same then).
        if buf.count(STUFF_TRIGGER, 0, self.size) != self._headers:
            return False
        values = self._values(buf, 0)
        if buf is self._bound:
            views: tuple[memoryview, ...] = self._crc_views
        else:  # any other buffer: its CRC ranges made here (allocates; not the chains' path)
            view = memoryview(buf)
            views = tuple(view[start:stop] for start, stop in self._ranges)
        crc_offset = self._crc_offset
        alerts = 0
        for word, register, crc_view, at in zip(
            self._words, self._registers, views, self._at, strict=True
        ):
            if values[at] != word:  # header, reserved byte, ID, LEN, INST
                return False
            if crc16_continued(crc_view, register) != values[at + crc_offset]:
                return False
            err = values[at + 1]
            if err:
                if err & ~_ALERT_BIT:  # an error number: a DEVICE status, the general pass's
                    return False
                alerts += 1
        # Element stores by index: no slices of the values (a small tuple made per cycle can
        # be recycled by the interpreter into objects that live on, which the allocation
        # check then counts as the firmware's).
        for field, i, index in self._stores:
            outs[field][i] = values[index]
        self.alerts = alerts
        if alerts or self._ok:
            ok, alert = self._ok, self._alert
            for i, at in enumerate(self._at):
                err = values[at + 1]
                error[i] = err
                status[i] = alert if err else ok
        else:  # no alert: every ERR 0, every status OK (0)
            error[:] = self._zeros
            status[:] = self._zeros
        return True
