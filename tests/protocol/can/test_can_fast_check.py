"""The fused 3-vector check and writer against the generic codec functions."""

from __future__ import annotations

import numpy as np
import pytest

from protocol.can import IMU_ORIENTATION, LAYOUTS, FrameKind, frame_crc
from protocol.can.codec import check_vector_frame, encode_vector_into, vector_values_into
from protocol.can.fast_check import fast_vector_reader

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
