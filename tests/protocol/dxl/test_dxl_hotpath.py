"""Hot path: the preallocated Sync Write encoder and the Sync Read / Fast Sync Read decoder."""

from __future__ import annotations

import gc
import itertools
import struct
import sys
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.dxl import (
    DxlArgumentError,
    Field,
    MotorStatus,
    SyncReadDecoder,
    SyncReadRequest,
    SyncWriteEncoder,
    build_fast_reply,
    build_status,
    build_sync_read,
    build_sync_write,
)

PRO_R = [
    Field("position", 0, 4, True),
    Field("velocity", 4, 4, True),
    Field("current", 10, 2, True),
]
PRO_R_BLOCK = struct.Struct("<ii2xh")  # 611..622 with the 2-byte gap at 619..620
P_SERIES = [
    Field("current", 0, 2, True),
    Field("velocity", 2, 4, True),
    Field("position", 6, 4, True),
]
P_BLOCK = struct.Struct("<hii")  # 574..583
OK, TIMEOUT, CRC, DEVICE, ALERT, MALFORMED = MotorStatus
STUFFY_I32 = st.sampled_from([-131073, -100, 253, -3, 0xFD - 2**8]) | st.integers(
    -(2**31), 2**31 - 1
)


def pro_r_replies(ids: list[int], rows: list[tuple[int, int, int]], error: int = 0) -> bytes:
    return b"".join(
        build_status(i, error, PRO_R_BLOCK.pack(*row)) for i, row in zip(ids, rows, strict=True)
    )


# --- Sync Write encoder ------------------------------------------------------------------------


@settings(max_examples=150, deadline=None, derandomize=True)
@given(
    st.data(),
    st.sampled_from([(1, False), (1, True), (2, False), (2, True), (4, False), (4, True)]),
)
def test_encoder_matches_the_builder(data: st.DataObject, kind: tuple[int, bool]) -> None:
    size, signed = kind
    ids = data.draw(st.lists(st.integers(0, 252), min_size=1, max_size=20, unique=True))
    low, high = (
        (-(2 ** (8 * size - 1)), 2 ** (8 * size - 1) - 1) if signed else (0, 2 ** (8 * size) - 1)
    )
    values = data.draw(
        st.lists(
            STUFFY_I32.filter(lambda v: low <= v <= high) | st.integers(low, high),
            min_size=len(ids),
            max_size=len(ids),
        )
    )
    encoder = SyncWriteEncoder(604, size, ids, signed=signed)
    fmt = {1: "b", 2: "h", 4: "i"}[size]
    fmt = fmt if signed else fmt.upper()
    expected = build_sync_write(
        604, size, [(i, struct.pack("<" + fmt, v)) for i, v in zip(ids, values, strict=True)]
    )
    for form in (values, np.array(values, dtype=np.int64)):
        view = encoder.encode(form)
        assert bytes(view) == expected
        assert encoder.length == len(expected)


def test_encoder_stuffs_when_needed_and_returns_to_plain() -> None:
    encoder = SyncWriteEncoder(596, 4, [1, 2], signed=True)
    stuffed = bytes(encoder.encode([-131073, 5]))  # FF FF FD FF
    assert stuffed == build_sync_write(596, 4, [(1, b"\xff\xff\xfd\xff"), (2, b"\x05\x00\x00\x00")])
    assert b"\xff\xff\xfd\xfd" in stuffed and encoder.length == len(stuffed)
    plain = bytes(encoder.encode([1, 2]))
    assert plain == build_sync_write(596, 4, [(1, b"\x01\0\0\0"), (2, b"\x02\0\0\0")])


def test_encoder_value_errors_name_the_motor() -> None:
    encoder = SyncWriteEncoder(604, 2, [4, 5, 6], signed=True)
    with pytest.raises(DxlArgumentError, match="ID 5: value 40000 does not fit int16") as exc:
        encoder.encode([0, 40000, 0])
    assert exc.value.dxl_id == 5
    with pytest.raises(DxlArgumentError, match=r"ID 4: value 0\.0 is not an integer"):
        encoder.encode(np.array([0.0, 1.0, 2.5]))
    with pytest.raises(DxlArgumentError, match="2 values for 3 IDs"):
        encoder.encode([1, 2])
    with pytest.raises(DxlArgumentError, match="ID 253"):
        SyncWriteEncoder(604, 2, [253])
    with pytest.raises(DxlArgumentError, match="size 3"):
        SyncWriteEncoder(604, 3, [1])
    with pytest.raises(DxlArgumentError, match="twice"):
        SyncWriteEncoder(604, 2, [1, 1])


def test_sync_read_request() -> None:
    request = SyncReadRequest(611, 12, [1, 2, 3])
    assert request.packet == build_sync_read(611, 12, [1, 2, 3])
    assert request.reply_size == 3 * (11 + 12)
    fast = SyncReadRequest(574, 10, [1, 2], fast=True)
    assert fast.packet == build_sync_read(574, 10, [1, 2], fast=True)
    assert fast.reply_size == 8 + 2 * 14
    assert fast.decoder(P_SERIES).fast


# --- Sync Read decoder: ordinary replies ---------------------------------------------------------


@settings(max_examples=100, deadline=None, derandomize=True)
@given(st.data())
def test_decoder_reads_every_value(data: st.DataObject) -> None:
    ids = data.draw(st.lists(st.integers(0, 252), min_size=1, max_size=10, unique=True))
    rows = [
        (data.draw(STUFFY_I32), data.draw(STUFFY_I32), data.draw(st.integers(-(2**15), 2**15 - 1)))
        for _ in ids
    ]
    decoder = SyncReadDecoder(ids, 12, PRO_R)
    assert decoder.decode(pro_r_replies(ids, rows)) == len(ids)
    assert decoder.status.tolist() == [OK] * len(ids)
    assert decoder.values["position"].tolist() == [r[0] for r in rows]
    assert decoder.values["velocity"].tolist() == [r[1] for r in rows]
    assert decoder.field("current").tolist() == [r[2] for r in rows]


def test_decoder_p_series_layout_and_unsigned_fields() -> None:
    layout = [*P_SERIES, Field("current_raw", 0, 2, False), Field("lsb", 0, 1, False)]
    decoder = SyncReadDecoder([3, 4], 10, layout)
    data = build_status(3, 0, P_BLOCK.pack(-50, 10, -2000)) + build_status(
        4, 0, P_BLOCK.pack(7, -1, 3)
    )
    assert decoder.decode(bytearray(data)) == 2
    assert decoder.values["current"].tolist() == [-50, 7]
    assert decoder.values["current_raw"].tolist() == [65486, 7]
    assert decoder.values["lsb"].tolist() == [0xCE, 7]
    assert decoder.values["position"].tolist() == [-2000, 3]


def test_decoder_statuses_per_motor() -> None:
    ids = [1, 2, 3, 4, 5, 6]
    rows = [(100 * i, -i, i) for i in ids]
    replies = [build_status(i, 0, PRO_R_BLOCK.pack(*r)) for i, r in zip(ids, rows, strict=True)]
    replies[1] = bytes(bytearray(replies[1])[:-1]) + bytes((replies[1][-1] ^ 0x55,))  # bad CRC
    replies[2] = build_status(3, 0x87)  # Access Error with alert, no data
    replies[3] = build_status(4, 0x80, PRO_R_BLOCK.pack(*rows[3]))  # alert only: data valid
    replies[4] = build_status(5, 0)  # no error but no data: wrong LEN
    decoder = SyncReadDecoder(ids, 12, PRO_R)
    decoder.values["position"][:] = -1
    echo = build_sync_read(611, 12, ids)
    data = b"\x00\x13" + echo + b"".join(replies)[:-3]  # the last reply is cut short
    assert decoder.decode(data) == 2
    assert decoder.status.tolist() == [OK, CRC, DEVICE, ALERT, MALFORMED, TIMEOUT]
    assert decoder.error.tolist() == [0, 0, 0x87, 0x80, 0, 0]
    assert decoder.values["position"].tolist() == [100, -1, -1, 400, -1, -1]  # stale ones kept


def test_decoder_missing_and_out_of_order_replies() -> None:
    ids = [1, 2, 3]
    rows = [(1, 2, 3)] * 3
    decoder = SyncReadDecoder(ids, 12, PRO_R)
    assert decoder.decode(pro_r_replies([1, 3], rows[:2])) == 2  # ID 2 did not answer
    assert decoder.status.tolist() == [OK, TIMEOUT, OK]
    # Like the SDK, replies must come in list order: ID 1 after ID 2 is not taken.
    assert decoder.decode(pro_r_replies([2, 1, 3], rows)) == 2
    assert decoder.status.tolist() == [TIMEOUT, OK, OK]
    assert decoder.decode(b"") == 0 and decoder.status.tolist() == [TIMEOUT] * 3
    # A limit on the bytes to look at (a receive buffer larger than what was read).
    buffer = bytearray(pro_r_replies(ids, rows)) + bytearray(50)
    assert decoder.decode(buffer, nbytes=23) == 1
    assert decoder.status.tolist() == [OK, TIMEOUT, TIMEOUT]


def test_decoder_corrupt_len_does_not_hide_later_replies() -> None:
    ids = [1, 2]
    first = bytearray(build_status(1, 0, bytes(12)))
    first[5] = 0xF0  # LEN points far beyond the data
    data = bytes(first) + build_status(2, 0, PRO_R_BLOCK.pack(9, 9, 9))
    decoder = SyncReadDecoder(ids, 12, PRO_R)
    assert decoder.decode(data) == 1
    assert decoder.status.tolist() == [TIMEOUT, OK]


# --- Fast Sync Read ------------------------------------------------------------------------------


def fast_reply(
    ids: list[int], rows: list[tuple[int, int, int]], errors: list[int] | None = None
) -> bytes:
    errors = errors or [0] * len(ids)
    return build_fast_reply(
        [(i, e, P_BLOCK.pack(*r)) for i, e, r in zip(ids, errors, rows, strict=True)]
    )


def test_fast_decoder() -> None:
    ids = [1, 2, 3, 4]
    rows = [(100, 0, 1000), (-50, 10, -2000), (1, 2, 3), (4, 5, 6)]
    decoder = SyncReadDecoder(ids, 10, P_SERIES, fast=True)
    wire = fast_reply(ids, rows, [0, 0x80, 0x06, 0])
    assert decoder.decode(wire) == 3
    assert decoder.status.tolist() == [OK, ALERT, DEVICE, OK]
    assert decoder.values["position"].tolist() == [1000, -2000, 0, 6]
    corrupt = bytearray(wire)
    corrupt[8 + 14 + 4] ^= 0x10  # a data byte of segment 2
    assert decoder.decode(bytes(corrupt)) == 2
    assert decoder.status.tolist() == [OK, CRC, DEVICE, OK]
    assert decoder.decode(wire[:-1]) == 2
    assert decoder.status.tolist() == [OK, ALERT, DEVICE, TIMEOUT]
    assert decoder.decode(fast_reply([1, 3, 2, 4], rows)) == 2  # segments in the wrong order
    assert decoder.status.tolist() == [OK, MALFORMED, MALFORMED, OK]
    assert decoder.decode(fast_reply([1, 2, 3], rows[:3])) == 0  # LEN for 3 devices, not 4
    assert decoder.status.tolist() == [MALFORMED] * 4
    assert decoder.decode(build_sync_read(574, 10, ids, fast=True) + wire) == 3  # echo skipped


def test_fast_decoder_data_containing_headers() -> None:
    rows = [(-3, -1, -131073), (0, 0, 0)]  # FD FF FF FF FF FF FF FF FD FF: never stuffed
    decoder = SyncReadDecoder([1, 2], 10, P_SERIES, fast=True)
    assert decoder.decode(fast_reply([1, 2], rows)) == 2
    assert decoder.values["position"].tolist() == [-131073, 0]


def test_decoder_arguments() -> None:
    with pytest.raises(DxlArgumentError, match="does not fit"):
        SyncReadDecoder([1], 10, [Field("x", 8, 4, True)])
    with pytest.raises(DxlArgumentError, match="does not fit"):
        SyncReadDecoder([1], 10, [Field("x", 0, 3, True)])
    with pytest.raises(DxlArgumentError, match="does not fit"):
        SyncReadDecoder([1], 10, [Field("x", 0, 2, True), Field("x", 2, 2, True)])
    with pytest.raises(DxlArgumentError, match="at least one ID"):
        SyncReadDecoder([], 10, P_SERIES)


# --- No allocation that grows ---------------------------------------------------------------


def allocation_growth(work: Callable[[], object], calls: int) -> int:
    """Growth of sys.getallocatedblocks() over ``calls`` calls, after warm-up, gc frozen.

    Counts land in a preallocated array and the loop yields None, so the measurement itself
    keeps no new block alive.
    """
    for _ in range(200):
        work()
    counts = np.zeros(2, dtype=np.int64)
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        for _ in range(200):  # refill the free lists that gc.collect() emptied
            work()
        loop = itertools.repeat(None, calls)
        counts[0] = sys.getallocatedblocks()
        for _ in loop:
            work()
        counts[1] = sys.getallocatedblocks()
    finally:
        gc.enable()
        gc.unfreeze()
    return int(counts[1] - counts[0])


def test_hot_path_allocation_does_not_grow() -> None:
    ids = list(range(1, 9))
    encoder = SyncWriteEncoder(604, 2, ids)
    encoder4 = SyncWriteEncoder(596, 4, ids)
    goals = np.arange(-4, 4, dtype=np.int64)
    stuffy = np.array([-131073, 1, 2, 3, 4, 5, 6, 7], dtype=np.int64)  # takes the stuffing path
    rows = [(-131073, 253, -3)] + [(-100, 253, 7)] * 7  # both need stuffing
    replies = pro_r_replies(ids, rows)
    decoder = SyncReadDecoder(ids, 12, PRO_R)
    fast_decoder = SyncReadDecoder(ids, 10, P_SERIES, fast=True)
    fast = fast_reply(ids, [(1, 2, 3)] * 8)

    def cycle() -> None:
        encoder.encode(goals)
        encoder4.encode(stuffy)
        decoder.decode(replies)
        fast_decoder.decode(fast)

    cycle()
    assert decoder.status.tolist() == [OK] * 8 and fast_decoder.status.tolist() == [OK] * 8
    growth_small = allocation_growth(cycle, 1_000)
    growth_large = allocation_growth(cycle, 10_000)
    # Measured 0 and 0 on CPython 3.11. Growth must not scale with the number of calls (a leak
    # of one block per call would read >= 10 000); a few blocks of interpreter noise (free lists,
    # caches) are tolerated so the test does not depend on CPython internals.
    assert growth_large <= growth_small + 4, (growth_small, growth_large)
    assert growth_large <= 8, (growth_small, growth_large)


def test_decoder_takes_the_control_table_block_layouts() -> None:
    # protocol.tables describes blocks with the same (name, offset, size, signed) fields.
    from protocol import tables

    block = tables.model("H54-200-S500-R").present_block
    request = SyncReadRequest(block.address, block.length, [1, 2])
    decoder = request.decoder(block.fields)
    rows = [(-131073, 253, -3), (250961, -17000, 620)]
    assert decoder.decode(pro_r_replies([1, 2], rows)) == 2
    assert decoder.values["present_position"].tolist() == [-131073, 250961]
    assert decoder.values["present_current"].tolist() == [-3, 620]
