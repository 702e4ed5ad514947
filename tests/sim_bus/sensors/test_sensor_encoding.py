"""The nodes' frame encoders give exactly protocol.can's bytes, flags and errors."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.can import CanEncodeError, encoder_for
from protocol.can.layout import (
    FT_FRAMES,
    IMU_ANGULAR_VELOCITY,
    IMU_ORIENTATION,
    IMU_SPECIFIC_FORCE,
    Sensor,
)
from sim_bus.sensors.encoding import fast_encoder_for

VECTORS = [
    IMU_ANGULAR_VELOCITY,
    IMU_SPECIFIC_FORCE,
    *FT_FRAMES[Sensor.FT_LEFT],
    *FT_FRAMES[Sensor.FT_RIGHT],
]
number = st.one_of(
    st.floats(-1e3, 1e3),
    st.floats(-1e6, 1e6),
    st.sampled_from([0.0, -0.0, 0.0005, -0.0015, 16.38, -16.3835, 1638.35, 1e300]),
)


def both(layout: object, values: tuple[float, ...], counter: int) -> list[object]:
    out = []
    for make in (encoder_for, fast_encoder_for):
        data = bytearray(8)
        try:
            out.append((make(layout)(layout, values, counter, data), bytes(data)))  # type: ignore[arg-type]
        except CanEncodeError as exc:
            out.append(str(exc))
    return out


@settings(max_examples=400, derandomize=True, deadline=None)
@given(st.sampled_from(VECTORS), st.tuples(number, number, number), st.integers(0, 40))
def test_vector_frames_equal_the_protocol_encoder(
    layout: object, values: tuple[float, float, float], counter: int
) -> None:
    expected, got = both(layout, values, counter)
    assert got == expected


@settings(max_examples=400, derandomize=True, deadline=None)
@given(st.tuples(number, number, number, number), st.integers(0, 40))
def test_quaternion_frames_equal_the_protocol_encoder(
    values: tuple[float, float, float, float], counter: int
) -> None:
    expected, got = both(IMU_ORIENTATION, values, counter)
    assert got == expected


@pytest.mark.parametrize(
    "values",
    [(math.nan, 0.0, 0.0), (0.0, math.inf, 0.0), (0.0, 0.0, -math.inf)],
)
def test_refused_values_raise_the_protocol_error(values: tuple[float, ...]) -> None:
    expected, got = both(IMU_ANGULAR_VELOCITY, values, 0)
    assert isinstance(expected, str) and got == expected
    expected, got = both(IMU_ORIENTATION, (*values, 1.0), 0)
    assert isinstance(expected, str) and got == expected
    expected, got = both(IMU_ORIENTATION, (0.0, 0.0, 0.0, 0.0), 0)
    assert isinstance(expected, str) and got == expected


def test_ties_pick_the_first_largest_component() -> None:
    for values in [(0.5, 0.5, 0.5, 0.5), (0.0, -0.6, 0.6, 0.1), (-0.7, 0.7, 0.0, 0.0)]:
        expected, got = both(IMU_ORIENTATION, values, 3)
        assert got == expected
