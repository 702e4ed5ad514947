"""Sensor frames: symmetric round trips, saturation, and decode errors naming ID and offset."""

from __future__ import annotations

import math
import struct

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from protocol.can import (
    IMU_ANGULAR_VELOCITY,
    IMU_ORIENTATION,
    LAYOUTS,
    CanCrcError,
    CanEncodeError,
    CanFrameError,
    FrameKind,
    FrameLayout,
    checker_for,
    decode,
    decoder_for,
    encode,
    frame_crc,
    values_writer_for,
)
from protocol.errors import ProtocolError

# Seeded: the same examples every run (DEVELOPING.md: deterministic tests).
SETTINGS = settings(derandomize=True, deadline=None)

VECTOR_LAYOUTS = [layout for layout in LAYOUTS if layout.kind is FrameKind.VECTOR3]
vector_layouts = st.sampled_from(VECTOR_LAYOUTS)
counters = st.integers(0, 15)


def _in_range(layout: FrameLayout) -> st.SearchStrategy[list[float]]:
    return st.tuples(
        *(st.floats(-f.max_value, f.max_value, allow_nan=False) for f in layout.fields)
    ).map(list)


def _frame(layout: FrameLayout, raws: tuple[int, int, int], status: int) -> bytes:
    head = struct.pack("<hhhB", *raws, status)
    return head + bytes([frame_crc(layout.arbitration_id, head)])


@SETTINGS
@given(st.data(), counters)
def test_vector_round_trip_within_half_an_lsb(data: st.DataObject, counter: int) -> None:
    layout = data.draw(vector_layouts)
    values = data.draw(_in_range(layout))
    payload, saturated = encode(layout, values, counter)
    decoded = decode(layout.arbitration_id, payload)
    assert not saturated and not decoded.saturated
    assert decoded.counter == counter and decoded.layout is layout
    for field, sent, got in zip(layout.fields, values, decoded.values, strict=True):
        assert abs(got - sent) <= 0.5 * field.lsb * (1 + 1e-9)


@SETTINGS
@given(vector_layouts, st.tuples(*[st.integers(-32767, 32767)] * 3), counters)
def test_every_valid_vector_payload_decodes_and_reencodes_to_itself(
    layout: FrameLayout, raws: tuple[int, int, int], counter: int
) -> None:
    payload = _frame(layout, raws, counter)
    decoded = decode(layout.arbitration_id, payload)
    assert encode(layout, decoded.values, decoded.counter) == (payload, False)


def _unit_quaternions() -> st.SearchStrategy[tuple[float, float, float, float]]:
    component = st.floats(-1.0, 1.0, allow_nan=False)
    return st.tuples(component, component, component, component).filter(
        lambda q: math.sqrt(sum(c * c for c in q)) > 0.1
    )


@SETTINGS
@given(_unit_quaternions(), counters)
def test_quaternion_round_trip_is_the_same_rotation(
    q: tuple[float, float, float, float], counter: int
) -> None:
    norm = math.sqrt(sum(c * c for c in q))
    unit = [c / norm for c in q]
    payload, saturated = encode(IMU_ORIENTATION, q, counter)
    decoded = decode(IMU_ORIENTATION.arbitration_id, payload)
    assert not saturated and decoded.counter == counter
    assert math.isclose(sum(c * c for c in decoded.values), 1.0, abs_tol=1e-12)
    sign = 1.0 if sum(a * b for a, b in zip(unit, decoded.values, strict=True)) >= 0 else -1.0
    for sent, got in zip(unit, decoded.values, strict=True):
        assert abs(sign * got - sent) < 1e-4


@SETTINGS
@given(_unit_quaternions(), counters)
def test_quaternion_payload_reencodes_to_itself(
    q: tuple[float, float, float, float], counter: int
) -> None:
    payload, _ = encode(IMU_ORIENTATION, q, counter)
    decoded = decode(IMU_ORIENTATION.arbitration_id, payload)
    ordered = sorted(abs(c) for c in decoded.values)
    assume(ordered[-1] - ordered[-2] > 1e-3)  # a near tie may pick the other largest component
    # The largest component is sent positive: the decoded quaternion is canonical.
    assert max(decoded.values, key=abs) >= 0.0
    assert encode(IMU_ORIENTATION, decoded.values, counter)[0] == payload


def test_counter_wraps_at_sixteen() -> None:
    payload, _ = encode(IMU_ANGULAR_VELOCITY, [0.0, 0.0, 0.0], 17)
    assert decode(0x100, payload).counter == 1


@pytest.mark.parametrize("layout", VECTOR_LAYOUTS, ids=lambda layout: layout.name)
@pytest.mark.parametrize("index", [0, 1, 2])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_out_of_range_saturates_and_flags(layout: FrameLayout, index: int, sign: float) -> None:
    values = [0.0, 0.0, 0.0]
    values[index] = sign * 10.0 * layout.fields[index].max_value
    payload, saturated = encode(layout, values, 3)
    decoded = decode(layout.arbitration_id, payload)
    assert saturated and decoded.saturated
    assert decoded.values[index] == pytest.approx(sign * layout.fields[index].max_value)
    assert [v for i, v in enumerate(decoded.values) if i != index] == [0.0, 0.0]


def test_just_inside_the_range_does_not_saturate() -> None:
    top = IMU_ANGULAR_VELOCITY.fields[0].max_value
    assert encode(IMU_ANGULAR_VELOCITY, [top, -top, 0.0], 0)[1] is False


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_values_cannot_be_encoded(bad: float) -> None:
    with pytest.raises(CanEncodeError, match=r"0x100.*angular_velocity_y.*byte offset 2"):
        encode(IMU_ANGULAR_VELOCITY, [0.0, bad, 0.0], 0)


def test_zero_quaternion_cannot_be_encoded() -> None:
    with pytest.raises(CanEncodeError, match="0x102"):
        encode(IMU_ORIENTATION, [0.0, 0.0, 0.0, 0.0], 0)


def _good() -> bytes:
    return encode(IMU_ANGULAR_VELOCITY, [1.0, 2.0, 3.0], 4)[0]


@pytest.mark.parametrize("length", [0, 5, 7, 9])
def test_wrong_length_names_id_and_offset(length: int) -> None:
    data = (_good() + b"\0")[:length]
    with pytest.raises(CanFrameError, match=r"0x100.*byte offset") as exc:
        decode(0x100, data)
    assert exc.value.arbitration_id == 0x100 and exc.value.offset == min(length, 8)
    assert isinstance(exc.value, ProtocolError)


@SETTINGS
@given(st.integers(0, 7), st.integers(1, 255))
def test_any_corrupted_byte_is_a_crc_error_at_offset_7(offset: int, mask: int) -> None:
    data = bytearray(_good())
    data[offset] ^= mask
    with pytest.raises(CanCrcError, match=r"0x100.*byte offset 7") as exc:
        decode(0x100, data)
    assert exc.value.offset == 7 and exc.value.data == bytes(data)


def test_frame_under_the_wrong_id_fails_its_crc() -> None:
    with pytest.raises(CanCrcError, match="0x110"):
        decode(0x110, _good())


@pytest.mark.parametrize("status", [0x80, 0x20, 0x40])
def test_reserved_status_bits_are_an_error_at_offset_6(status: int) -> None:
    with pytest.raises(CanFrameError, match=r"reserved bits.*byte offset 6") as exc:
        decode(0x101, _frame(LAYOUTS[1], (0, 0, 0), status))
    assert not isinstance(exc.value, CanCrcError)


@pytest.mark.parametrize("index", [0, 1, 2])
def test_raw_minus_32768_is_invalid_at_its_field(index: int) -> None:
    raws = [0, 0, 0]
    raws[index] = -32768
    with pytest.raises(CanFrameError, match=f"byte offset {2 * index}"):
        decode(0x111, _frame(LAYOUTS[4], tuple(raws), 0))


def test_quaternion_beyond_unit_norm_is_an_error_at_offset_0() -> None:
    with pytest.raises(CanFrameError, match=r"0x102.*not a unit quaternion.*byte offset 0"):
        decode(0x102, _frame(IMU_ORIENTATION, (32767, 32767, 32767), 0))


def test_unknown_id_is_an_error_naming_it() -> None:
    with pytest.raises(CanFrameError, match="0x7FF"):
        decode(0x7FF, _good())


def test_a_bad_frame_leaves_the_output_untouched() -> None:
    out = [9.0, 9.0, 9.0]
    data = bytearray(_good())
    data[0] ^= 1
    with pytest.raises(CanCrcError):
        decoder_for(IMU_ANGULAR_VELOCITY)(IMU_ANGULAR_VELOCITY, data, out)
    assert out == [9.0, 9.0, 9.0]


def test_ids_are_distinct_and_eleven_bit() -> None:
    ids = [layout.arbitration_id for layout in LAYOUTS]
    assert len(set(ids)) == len(ids) and all(0 <= i <= 0x7FF for i in ids)
    assert [layout.stream for layout in LAYOUTS] == list(range(len(LAYOUTS)))


@SETTINGS
@given(st.sampled_from(LAYOUTS), st.binary(min_size=0, max_size=10), counters)
def test_checker_then_values_writer_is_the_decoder(
    layout: FrameLayout, junk: bytes, counter: int
) -> None:
    """The reader's two halves (check, then write) agree with the one-call decoder: the same
    values and status for a good frame, the same error for a bad one, nothing written then."""
    good, _ = encode(layout, [0.1, -0.2, 0.3, 0.9][: 4 if layout.kind is not FrameKind.VECTOR3
                                                   else 3], counter)
    for payload in (good, junk):
        whole = [math.nan] * 4
        halves = [math.nan] * 4
        try:
            status = decoder_for(layout)(layout, payload, whole)
        except (CanCrcError, CanFrameError) as error:
            with pytest.raises(type(error)):
                checker_for(layout)(layout, payload)
            continue
        raw = checker_for(layout)(layout, payload)
        assert all(math.isnan(v) for v in halves)
        values_writer_for(layout)(layout, raw, halves)
        assert raw[3] == status
        assert halves == whole
