"""Raw <-> bytes and raw <-> SI round trips for every item of every model."""

from __future__ import annotations

import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol import tables
from protocol.errors import ConfigError, ProtocolError
from protocol.tables import Item, Model, model, models

SETTINGS = settings(derandomize=True, max_examples=300, deadline=None)


def _bounds(it: Item) -> tuple[int, int]:
    bits = 8 * it.size
    return (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if it.signed else (0, (1 << bits) - 1)


def _has_scale(m: Model, it: Item) -> bool:
    return m.units[it.unit].scale is not None


PAIRS = [(m, it) for m in models() for it in m.table]


def test_every_item_encodes_edges_little_endian() -> None:
    for m, it in PAIRS:
        lo, hi = _bounds(it)
        for raw in {lo, hi, 0, it.min, it.max, -1 if it.signed else 1}:
            data = it.encode(raw)
            assert data == raw.to_bytes(it.size, "little", signed=it.signed), (m.name, it.name)
            assert it.decode(data) == raw
        for bad in (lo - 1, hi + 1):
            with pytest.raises(ProtocolError, match=it.name):
                it.encode(bad)


@SETTINGS
@given(st.data())
def test_random_raw_bytes_round_trip(data: st.DataObject) -> None:
    _, it = data.draw(st.sampled_from(PAIRS))
    lo, hi = _bounds(it)
    raw = data.draw(st.integers(lo, hi))
    offset = data.draw(st.integers(0, 5))
    buf = bytearray(offset + it.size + 2)
    it.pack_into(buf, offset, raw)
    assert it.decode(buf, offset) == raw
    assert it.decode(memoryview(bytes(buf)), offset) == raw


@SETTINGS
@given(st.data())
def test_random_raw_si_round_trip(data: st.DataObject) -> None:
    m, it = data.draw(st.sampled_from([(m, it) for m, it in PAIRS if _has_scale(m, it)]))
    raw = data.draw(st.integers(it.min, it.max))
    value = m.to_si(it, raw)
    assert math.isfinite(value)
    assert m.from_si(it.name, value) == raw


def test_si_round_trip_at_range_edges_for_every_item() -> None:
    for m, it in PAIRS:
        if not _has_scale(m, it):
            continue
        for raw in (it.min, it.max, 0 if it.min <= 0 <= it.max else it.min):
            assert m.from_si(it, m.to_si(it, raw)) == raw, (m.name, it.name, raw)


def test_signed_edges() -> None:
    gt = model("H54-200-S500-R").item("goal_torque")
    assert gt.encode(-100) == bytes.fromhex("9cff")  # dynamixel.md section 2, packet 10
    assert gt.decode(b"\x00\x80") == -32768 and gt.decode(b"\xff\x7f") == 32767
    pos = model("H54-200-S500-R").item("present_position")
    assert pos.decode(bytes.fromhex("fffffdff")) == -131073  # section 2, packet 4 unstuffed
    assert pos.decode(b"\x00\x00\x00\x80") == -(2**31)
    assert model("H54-200-S500-R").item("model_information").decode(b"\xff" * 4) == 2**32 - 1


def test_decode_needs_enough_bytes() -> None:
    it = model("H54-200-S500-R").item("present_velocity")
    with pytest.raises(ProtocolError, match="present_velocity: need 4 bytes at offset 2") as err:
        it.decode(b"\x00" * 5, 2)
    assert err.value.offset == 2


def test_from_si_range_and_clamp() -> None:
    m = model("H54-200-S500-R")
    assert m.from_si("goal_torque", 1.5) == 93  # 1.5 A / 16.11328125 mA
    too_big = re.escape("goal_torque: 1000.0 A is raw 62061, outside")
    with pytest.raises(ProtocolError, match=too_big):
        m.from_si("goal_torque", 1000.0)
    assert m.from_si("goal_torque", 1000.0, clamp=True) == 32767
    assert m.from_si("goal_torque", -1000.0, clamp=True) == -32767
    assert m.from_si("goal_position", math.pi / 2) == 125481  # 125480.75 pulses


def test_scale_unknown_raises_config_error() -> None:
    with pytest.raises(ConfigError, match="unit 'acceleration' is unknown"):
        model("L42-10-S300-R").to_si("goal_acceleration", 1)


def test_conversion_functions() -> None:
    assert tables.ticks_to_rad(501923, 501923) == pytest.approx(2 * math.pi)
    assert tables.rad_to_ticks(-math.pi / 4, 1003846) == -125481
    assert tables.rad_per_tick(4096) == pytest.approx(2 * math.pi / 4096)
    assert tables.velocity_raw_to_rad_s(100, 0.01) == pytest.approx(2 * math.pi / 60)
    assert tables.rad_s_to_velocity_raw(2 * math.pi / 60, 0.01) == 100
    assert tables.current_raw_to_a(2048, 33000 / 2048) == 33.0
    assert tables.a_to_current_raw(33.0, 33000 / 2048) == 2048
    assert tables.voltage_raw_to_v(240) == pytest.approx(24.0)
    assert tables.v_to_voltage_raw(24.0) == 240
    assert tables.temperature_raw_to_degc(80) == 80.0
    assert tables.return_delay_raw_to_s(250) == pytest.approx(5e-4)
    assert tables.s_to_return_delay_raw(5e-4) == 250
    assert tables.current_to_torque_nm(2.0, 4.81) == pytest.approx(9.62)
    assert tables.torque_to_current_a(9.62, 4.81) == pytest.approx(2.0)


def test_acceleration_unit_pro_r_is_core_motor_over_gear() -> None:
    h42 = model("H42-20-S300-R")
    expected = 58000 * 2 * math.pi / 3600 / 303.75
    assert h42.si_scale("acceleration_limit") == pytest.approx(expected)
    assert model("PH54-200-S500-R").si_scale("acceleration_limit") == pytest.approx(
        2 * math.pi / 3600
    )
