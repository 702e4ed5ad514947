"""The nominal-replies fast path of the Sync Read decoder against the general pass."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from protocol.dxl import DxlArgumentError, Field, MotorStatus, SyncReadDecoder, build_status
from protocol.dxl.nominal import nominal_replies

PRO_R = (
    Field("position", 0, 4, True),
    Field("velocity", 4, 4, True),
    Field("current", 10, 2, True),
)
P_SERIES = (
    Field("current", 0, 2, True),
    Field("velocity", 2, 4, True),
    Field("position", 6, 4, True),
)
# An even block length (odd CRC words count differs) and unsigned, unordered fields.
ODD_BODY = (Field("b", 4, 1, False), Field("a", 0, 2, False), Field("c", 6, 4, True))
LAYOUTS = ((PRO_R, 12), (P_SERIES, 10), (ODD_BODY, 11))
OK, TIMEOUT, CRC, DEVICE, ALERT, MALFORMED = MotorStatus


def _general(ids: tuple[int, ...], length: int, fields: tuple[Field, ...]) -> SyncReadDecoder:
    decoder = SyncReadDecoder(ids, length, fields)
    decoder._nominal = None  # the general pass alone: the straightforward form
    return decoder


def _block(rng: np.random.Generator, length: int) -> bytes:
    if rng.random() < 0.2:  # values that make FF FF FD inside the data (stuffing)
        return bytes([0xFF, 0xFF, 0xFD, *rng.integers(0, 256, length - 3).tolist()])
    return rng.integers(0, 256, length, dtype=np.uint8).tobytes()


def _replies(rng: np.random.Generator, ids: tuple[int, ...], length: int) -> bytearray:
    """Mostly nominal replies, with an alert, a device error, a corrupt or missing byte, a
    lost or extra reply now and then."""
    parts = []
    for dxl_id in ids:
        error = int(rng.choice([0, 0, 0, 0x80, 0x81, 0x07]))
        data = _block(rng, length) if not error & 0x7F else b""
        if rng.random() < 0.05:
            continue  # a lost reply
        parts.append(bytearray(build_status(dxl_id, error, data)))
    out = bytearray(b"".join(parts))
    if out and rng.random() < 0.3:
        out[int(rng.integers(0, len(out)))] ^= int(rng.integers(1, 256))
    if out and rng.random() < 0.1:
        out = out[: int(rng.integers(0, len(out)))]
    return out + rng.integers(0, 256, int(rng.integers(0, 8)), dtype=np.uint8).tobytes()


def _state(decoder: SyncReadDecoder) -> tuple[object, ...]:
    values = {name: array.tolist() for name, array in decoder.values.items()}
    return values, decoder.status.tolist(), decoder.error.tolist(), decoder.alerts


@pytest.mark.parametrize(("fields", "length"), LAYOUTS)
def test_every_decode_is_the_general_pass_s(fields: tuple[Field, ...], length: int) -> None:
    rng = np.random.default_rng(length)
    fast_paths = 0
    for trial in range(1500):
        n = int(rng.integers(1, 9))
        ids = tuple(int(i) for i in rng.choice(np.arange(1, 253), n, replace=False))
        fast, general = SyncReadDecoder(ids, length, fields), _general(ids, length, fields)
        for _ in range(3):  # stale values from earlier decodes must match too
            data = _replies(rng, ids, length)
            nbytes = -1 if trial % 2 else len(data)
            assert fast.decode(data, nbytes) == general.decode(data, nbytes)
            assert _state(fast) == _state(general)
            assert fast.alerts == int(np.count_nonzero(fast.error & 0x80))
            fast_paths += fast._nominal is not None and fast.status.max(initial=0) in (OK, ALERT)
    assert fast_paths > 500  # the fast path was taken often, and agreed every time


def test_the_fast_path_takes_nominal_replies_and_nothing_else() -> None:
    ids = (1, 2, 3)
    nominal = nominal_replies(ids, 12, PRO_R, (int(OK), int(ALERT)))
    assert nominal is not None
    outs = [memoryview(np.zeros(3, dtype=np.int64)) for _ in PRO_R]
    status, error = memoryview(np.zeros(3, np.uint8)), memoryview(np.zeros(3, np.uint8))
    pack = struct.Struct("<ii2xh").pack
    rows = [(1000, -5, 30), (-2000, 7, -1), (3, 0, 0)]
    good = bytearray(b"".join(build_status(i, 0, pack(*r)) for i, r in zip(ids, rows, strict=True)))
    assert nominal.decode(good, len(good), outs, status, error)
    assert [list(o) for o in outs] == [list(c) for c in zip(*rows, strict=True)]
    alert = bytearray(
        b"".join(
            build_status(i, 0x80 if i == 2 else 0, pack(*r)) for i, r in zip(ids, rows, strict=True)
        )
    )
    assert nominal.decode(alert, len(alert), outs, status, error) and nominal.alerts == 1
    assert list(status) == [OK, ALERT, OK] and list(error) == [0, 0x80, 0]
    before = [list(o) for o in outs]
    bad_crc = bytearray(good)
    bad_crc[-1] ^= 1
    device = bytearray(
        b"".join(
            build_status(i, 0x81 if i == 3 else 0, pack(*r)) for i, r in zip(ids, rows, strict=True)
        )
    )
    stuffed = bytearray(
        b"".join(
            build_status(i, 0, pack(*r)) for i, r in zip(ids, [(0x00FDFFFF, 0, 0)] * 3, strict=True)
        )
    )
    for refused in (bad_crc, device, stuffed, good[:-1], good[23:]):
        assert not nominal.decode(refused, len(refused), outs, status, error)
    assert [list(o) for o in outs] == before  # a refusal writes nothing


def test_no_fast_path_for_overlapping_fields() -> None:
    overlapping = (Field("a", 0, 4, True), Field("b", 2, 2, True))
    assert nominal_replies((1,), 4, overlapping, (0, 4)) is None
    decoder = SyncReadDecoder((1,), 4, overlapping)  # the general pass still decodes them
    assert decoder.decode(build_status(1, 0, struct.pack("<i", 0x01020304))) == 1
    assert decoder.values["b"].tolist() == [0x0102]


def test_the_decoder_writes_into_given_arrays() -> None:
    frame = np.zeros((3, 5), dtype=np.int64)
    status, error = np.zeros(5, np.uint8), np.zeros(5, np.uint8)
    decoder = SyncReadDecoder(
        (7, 8),
        12,
        PRO_R,
        out={"position": frame[0, 1:3], "velocity": frame[1, 1:3], "current": frame[2, 1:3]},
        status_out=status[1:3],
        error_out=error[1:3],
    )
    assert status.tolist() == [0, TIMEOUT, TIMEOUT, 0, 0]  # the decoder's initial statuses
    data = build_status(7, 0x80, struct.pack("<ii2xh", 5, 6, 7)) + build_status(8, 0, bytes(12))
    assert decoder.decode(data) == 2
    assert frame.tolist() == [[0, 5, 0, 0, 0], [0, 6, 0, 0, 0], [0, 7, 0, 0, 0]]
    assert status.tolist() == [0, ALERT, OK, 0, 0] and error.tolist() == [0, 0x80, 0, 0, 0]
    assert decoder.values["position"] is not None and decoder.alerts == 1


def test_given_arrays_are_checked() -> None:
    with pytest.raises(DxlArgumentError, match="position"):
        SyncReadDecoder((1, 2), 12, PRO_R, out={"position": np.zeros(2)})
    with pytest.raises(DxlArgumentError, match="status"):
        SyncReadDecoder((1, 2), 12, PRO_R, status_out=np.zeros(3, np.uint8))
    with pytest.raises(DxlArgumentError, match="error"):
        SyncReadDecoder((1, 2), 12, PRO_R, error_out=np.zeros((2, 2), np.uint8)[:, 0])
    with pytest.raises(DxlArgumentError, match="not in the block"):
        SyncReadDecoder((1, 2), 12, PRO_R, out={"speed": np.zeros(2, np.int64)})


@pytest.mark.parametrize(("fields", "length"), LAYOUTS)
def test_decodes_of_a_bound_buffer_are_the_general_pass(
    fields: tuple[Field, ...], length: int
) -> None:
    """A chain's receive buffer, bound once (CRC views made once) and refilled every decode
    with longer or shorter bytes, decodes as the general pass does the same bytes."""
    rng = np.random.default_rng(100 + length)
    fast_paths = 0
    for _ in range(300):
        n = int(rng.integers(1, 9))
        ids = tuple(int(i) for i in rng.choice(np.arange(1, 253), n, replace=False))
        fast, general = SyncReadDecoder(ids, length, fields), _general(ids, length, fields)
        buffer = bytearray(n * (length + 11) * 2 + 16)
        fast.bind(buffer)
        for _ in range(6):
            data = _replies(rng, ids, length)[: len(buffer)]
            buffer[: len(data)] = data  # same size: the buffer is never resized
            got = len(data)
            assert fast.decode(buffer, got) == general.decode(bytes(buffer), got)
            assert _state(fast) == _state(general)
            fast_paths += fast.status.max(initial=0) in (OK, ALERT) and got > 0
    assert fast_paths > 100


def test_a_bound_buffer_must_hold_the_replies() -> None:
    decoder = SyncReadDecoder((1, 2), 12, PRO_R)
    with pytest.raises(ValueError, match="buffer"):
        decoder.bind(bytearray(10))
