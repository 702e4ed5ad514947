"""The fused 3-vector check and writer against the generic codec functions."""

from __future__ import annotations

import fastcrc
import numpy as np
import pytest

from protocol.can import IMU_ORIENTATION, LAYOUTS, FrameKind, frame_crc
from protocol.can.codec import (
    check_quaternion_frame,
    check_vector_frame,
    encode_vector_into,
    vector_values_into,
)
from protocol.can.fast_check import fast_quaternion_check, fast_vector_reader, frame_crc_start

VECTORS = [layout for layout in LAYOUTS if layout.kind is not FrameKind.QUATERNION]


def _outcome(check, layout, data):  # type: ignore[no-untyped-def]
    try:
        return check(layout, data)
    except Exception as exc:  # the generic check's errors, compared by type and text
        return type(exc), str(exc)


@pytest.mark.parametrize("layout", VECTORS, ids=lambda layout: layout.name)
def test_the_fused_check_and_writer_are_the_generic_ones(layout) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(layout.arbitration_id)
    check, write = fast_vector_reader(layout)
    lsb = [field.lsb for field in layout.fields]
    for k in range(4000):
        frame = bytearray(8)
        values = rng.normal(0.0, 1.0, 3) * np.array(lsb) * 10.0 ** rng.integers(0, 6)
        encode_vector_into(layout, values, k, frame)
        kind = k % 6
        if kind == 1:
            frame[int(rng.integers(0, 8))] ^= int(rng.integers(1, 256))  # a corrupt byte
        elif kind == 2:
            frame = bytearray(rng.integers(0, 256, 8, dtype=np.uint8).tobytes())  # noise
        elif kind == 3:
            frame = frame[: int(rng.integers(0, 8))]  # too short
        elif kind == 4:  # the invalid raw value or reserved bits, with a good CRC
            at = 2 * int(rng.integers(0, 3))
            if rng.random() < 0.5:
                frame[at : at + 2] = b"\x00\x80"
            frame[6] |= int(rng.choice([0x80, 0x20, 0x40, 0]))
            frame[7] = frame_crc(layout.arbitration_id, frame)
        data = bytes(frame) if k % 2 else frame
        fast, generic = _outcome(check, layout, data), _outcome(check_vector_frame, layout, data)
        assert fast == generic
        if isinstance(fast, tuple) and len(fast) == 4:
            out_fast, out_generic = np.zeros(3), np.zeros(3)
            write(layout, fast, memoryview(out_fast))
            vector_values_into(layout, generic, out_generic)
            assert out_fast.tobytes() == out_generic.tobytes()


def test_orientation_frames_keep_the_generic_check() -> None:
    with pytest.raises(ValueError, match="orientation"):
        fast_vector_reader(IMU_ORIENTATION)


def _random_frames(rng: np.random.Generator, layout, count: int):  # type: ignore[no-untyped-def]
    """Good frames and each kind of bad one (corrupt byte, noise, short, reserved bits or the
    invalid raw value under a good CRC, components off the unit sphere), as bytes/bytearray."""
    for k in range(count):
        frame = bytearray(rng.integers(0, 256, 8, dtype=np.uint8).tobytes())
        kind = k % 6
        if kind in (0, 1, 4, 5):
            frame[6] &= int(rng.choice([0xFF, 0x1F, 0x0F, 0x03]))
            if kind == 4:
                at = 2 * int(rng.integers(0, 3))
                frame[at : at + 2] = b"\x00\x80"
            if kind == 5:  # small components: on or inside the unit sphere
                small = rng.integers(-16000, 16000, 3).astype("<i2").tobytes()
                frame[0:6] = small
            frame[7] = frame_crc(layout.arbitration_id, frame)
            if kind == 1:
                frame[int(rng.integers(0, 8))] ^= int(rng.integers(1, 256))
        elif kind == 3:
            frame = frame[: int(rng.choice([0, 3, 7, 9]))] if rng.random() < 0.5 else frame + b"\0"
        yield bytes(frame) if k % 2 else frame


@pytest.mark.parametrize("layout", LAYOUTS, ids=lambda layout: layout.name)
def test_the_fast_checks_are_the_generic_ones_on_random_frames(layout) -> None:  # type: ignore[no-untyped-def]
    """Both fast checks (one fastcrc call over all eight bytes) against the generic checks."""
    rng = np.random.default_rng(7 + layout.arbitration_id)
    if layout.kind is FrameKind.QUATERNION:
        fast_check, generic = fast_quaternion_check(layout), check_quaternion_frame
    else:
        fast_check, generic = fast_vector_reader(layout)[0], check_vector_frame
    good = 0
    for data in _random_frames(rng, layout, 6000):
        fast, plain = _outcome(fast_check, layout, data), _outcome(generic, layout, data)
        assert fast == plain
        good += len(fast) == 4
    assert good > 500


def test_the_crc_residue_holds_for_every_id() -> None:
    """The eight-byte CRC is the residue exactly when the CRC byte is frame_crc's."""
    rng = np.random.default_rng(3)
    crc8 = fastcrc.crc8.sae_j1850
    for aid in range(0x800):
        id_crc, residue = frame_crc_start(aid)
        payload = bytearray(rng.integers(0, 256, 8, dtype=np.uint8).tobytes())
        right = frame_crc(aid, payload)
        for byte in range(256):
            payload[7] = byte
            assert (crc8(payload, id_crc) == residue) == (byte == right)


def test_the_quaternion_check_is_for_orientation_frames_only() -> None:
    with pytest.raises(ValueError, match="orientation"):
        fast_quaternion_check(VECTORS[0])
