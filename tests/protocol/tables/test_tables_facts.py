"""Bundled control tables against the facts in /work/shared/reference/dynamixel.md (section 3)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from protocol.errors import ConfigError, ProtocolError
from protocol.tables import UnknownNameError, families, family, model, models

PRO_R_NUMBERS = {
    "H54-200-S500-R": 54024,
    "H54-100-S500-R": 53768,
    "H42-20-S300-R": 51200,
    "M54-60-S250-R": 46352,
    "M54-40-S250-R": 46096,
    "M42-10-S260-R": 43288,
    "L54-50-S500-R": 38152,
    "L54-50-S290-R": 38176,
    "L54-30-S500-R": 37896,
    "L54-30-S400-R": 37928,
    "L42-10-S300-R": 35072,
}
P_NUMBERS = {
    "PH42-020-S300-R": 2000,
    "PH54-100-S500-R": 2010,
    "PH54-200-S500-R": 2020,
    "PM42-010-S260-R": 2100,
    "PM54-040-S250-R": 2110,
    "PM54-060-S250-R": 2120,
}
RA = ["H42-20-S300-R", "H54-100-S500-R", "H54-200-S500-R", "M42-10-S260-R"]
RA_NUMBERS = {f"{n}A": PRO_R_NUMBERS[n] + 1 for n in [*RA, "M54-40-S250-R", "M54-60-S250-R"]}
RESOLUTION = {
    "H54-200-S500-R": 501923,
    "H54-100-S500-R": 501923,
    "H42-20-S300-R": 303750,
    "M54-60-S250-R": 251417,
    "M54-40-S250-R": 251417,
    "M42-10-S260-R": 263187,
    "L54-50-S500-R": 361384,
    "L54-50-S290-R": 207692,
    "L54-30-S500-R": 361384,
    "L54-30-S400-R": 288395,
    "L42-10-S300-R": 4096,
    "PH42-020-S300-R": 607500,
    "PH54-100-S500-R": 1003846,
    "PH54-200-S500-R": 1003846,
    "PM42-010-S260-R": 526374,
    "PM54-040-S250-R": 502834,
    "PM54-060-S250-R": 502834,
    "H42-20-S300-RA": 607500,
    "H54-100-S500-RA": 1003846,
    "H54-200-S500-RA": 1003846,
    "M42-10-S260-RA": 526375,
    "M54-40-S250-RA": 502834,
    "M54-60-S250-RA": 502834,
}
ALL_NUMBERS = {**PRO_R_NUMBERS, **P_NUMBERS, **RA_NUMBERS}
MODEL_NAMES = sorted(ALL_NUMBERS)


def test_every_model_is_bundled_once() -> None:
    assert sorted(m.name for m in models()) == MODEL_NAMES
    assert {f.name for f in families()} == {"pro_r", "p_series"}
    assert {m.name for m in family("pro_r").models} == set(PRO_R_NUMBERS)


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_model_loads_with_number_and_resolution(name: str) -> None:
    m = model(name)
    assert m.number == ALL_NUMBERS[name]
    assert m.resolution == RESOLUTION[name]
    assert model(m.number) is m
    assert model(name.lower()) is m
    assert m.item("model_number").initial == m.number
    assert m.goal_current_item.writable
    assert m.present_block.length in (10, 12)
    for it in m.table:
        v = it.initial_value()
        assert v is None or it.in_range(v), it


@pytest.mark.parametrize(
    ("name", "address", "size", "signed", "area"),
    [
        ("return_delay_time", 9, 1, False, "EEPROM"),
        ("operating_mode", 11, 1, False, "EEPROM"),
        ("torque_limit", 30, 2, False, "EEPROM"),
        ("max_position_limit", 36, 4, True, "EEPROM"),
        ("min_position_limit", 40, 4, True, "EEPROM"),
        ("shutdown", 48, 1, False, "EEPROM"),
        ("torque_enable", 562, 1, False, "RAM"),
        ("goal_torque", 604, 2, True, "RAM"),
        ("present_position", 611, 4, True, "RAM"),
        ("present_velocity", 615, 4, True, "RAM"),
        ("present_current", 621, 2, True, "RAM"),
        ("status_return_level", 891, 1, False, "RAM"),
        ("hardware_error_status", 892, 1, False, "RAM"),
    ],
)
def test_pro_r_addresses(name: str, address: int, size: int, signed: bool, area: str) -> None:
    for m in family("pro_r").models:
        it = m.item(name)
        assert (it.address, it.size, it.signed, it.area) == (address, size, signed, area)


@pytest.mark.parametrize(
    ("name", "address", "size", "signed"),
    [
        ("shutdown", 63, 1, False),
        ("torque_enable", 512, 1, False),
        ("hardware_error_status", 518, 1, False),
        ("goal_current", 550, 2, True),
        ("goal_position", 564, 4, True),
        ("present_current", 574, 2, True),
        ("present_velocity", 576, 4, True),
        ("present_position", 580, 4, True),
    ],
)
def test_p_series_addresses(name: str, address: int, size: int, signed: bool) -> None:
    for m in family("p_series").models:
        it = m.item(name)
        assert (it.address, it.size, it.signed) == (address, size, signed)


def test_pro_r_defaults_gap_and_indirect_range() -> None:
    m = model("H54-200-S500-R")
    assert m.item("return_delay_time").initial == 250
    assert m.item("operating_mode").values == (0, 1, 3, 4)
    assert m.item("shutdown").initial == 58
    assert m.item("torque_limit").initial == 620 and m.item("torque_limit").max == 1860
    assert m.item("max_position_limit").initial == 250961
    assert m.item_at(619) is None and m.item_at(620) is None
    assert not m.table.is_defined(611, 12) and m.table.is_defined(611, 8)
    assert m.item_at(622) is m.item("present_current")
    first, last = m.item("indirect_address_1"), m.item("indirect_address_256")
    assert (first.address, first.initial, last.address, last.initial) == (49, 634, 559, 889)
    assert m.item("indirect_data_256").address == 889
    assert m.item("torque_enable").writable and not m.item("torque_enable").eeprom
    assert m.item("id").eeprom and not m.item("present_position").writable
    assert m.item("id").can_write(torque_enabled=False)
    assert not m.item("id").can_write(torque_enabled=True)
    assert m.item("goal_torque").can_write(torque_enabled=True)
    assert not m.item("present_position").can_write(torque_enabled=False)


def test_current_units_exact() -> None:
    for name in ("H54-200-S500-R", "M54-40-S250-R", "L54-30-S400-R"):
        assert model(name).current_unit_ma == 33000 / 2048 == 16.11328125
        assert model(name).si_scale("goal_torque") == 33000 / 2048 / 1000
    for name in ("H42-20-S300-R", "M42-10-S260-R", "L42-10-S300-R"):
        assert model(name).current_unit_ma == 8250 / 2048 == 4.0283203125
    assert model("PH54-200-S500-R").si_scale("goal_current") == 0.001


def test_velocity_and_other_units() -> None:
    h54 = model("H54-200-S500-R")
    assert h54.to_si("present_velocity", 1) == pytest.approx(2.0864e-4, rel=1e-4)
    assert 1 / h54.si_scale("present_velocity") == pytest.approx(4793.01, rel=1e-3)
    assert 1 / model("H42-20-S300-R").si_scale("goal_velocity") == pytest.approx(2900.6, rel=1e-3)
    assert model("PH54-200-S500-R").to_si("present_velocity", 100) == pytest.approx(math.pi / 30)
    assert h54.to_si("present_position", 250961) == pytest.approx(math.pi, abs=2e-5)
    assert h54.to_si("return_delay_time", 250) == pytest.approx(500e-6)
    assert h54.to_si("present_input_voltage", 240) == pytest.approx(24.0)
    assert h54.to_si("present_temperature", 41) == 41.0
    assert h54.unit_of("present_current").si == "A"


def test_torque_constant_estimate_and_override() -> None:
    h54 = model("H54-200-S500-R")
    assert h54.torque_constant_nm_per_a == 4.81
    assert h54.current_to_torque_nm(2.0) == pytest.approx(9.62)
    assert h54.current_to_torque_nm(2.0, torque_constant_nm_per_a=6.83) == pytest.approx(13.66)
    assert h54.torque_to_current_a(9.62) == pytest.approx(2.0)
    calibrated = dataclasses.replace(h54, torque_constant_nm_per_a=5.0)
    assert calibrated.current_to_torque_nm(1.0) == 5.0 and calibrated.item("goal_torque")
    assert model("PH54-200-S500-R").torque_constant_nm_per_a is None
    assert model("PH54-200-S500-R").torque_constant() == 4.81  # the documented assumption
    with pytest.raises(ConfigError, match="L54-50-S500-R: torque_constant_nm_per_a is unknown"):
        model("L54-50-S500-R").current_to_torque_nm(1.0)


def test_unknowns_and_assumptions_stay_visible() -> None:
    h100 = model("H54-100-S500-R").item("torque_limit")
    assert h100.initial is None and h100.assumed_initial == 341 and "5.5 A" in h100.assumption
    assert h100.initial_value() == 341
    accel = model("H54-200-S500-R").item("acceleration_limit")
    assert accel.initial is None and accel.initial_value() is None
    gain = model("H54-200-S500-R").item("velocity_i_gain")
    assert gain.initial == 14 and gain.assumed_initial is None and gain.assumption == ""
    assert model("M54-60-S250-R").item("velocity_i_gain").assumed_initial == 14
    assert "max" in model("H54-200-S500-R").item("baud_rate").uncertain
    assert "size" in model("H54-200-S500-R").item("hardware_error_status").uncertain
    l42 = model("L42-10-S300-R")
    assert l42.velocity_unit_rpm is None and "resolution" in l42.uncertain
    with pytest.raises(ConfigError, match="L42-10-S300-R: item present_velocity: scale"):
        l42.to_si("present_velocity", 1)
    ph = model("PH54-200-S500-R")
    assert ph.gear_ratio is None and ph.assumed_value("gear_ratio") == 501.923
    assert ph.item("shutdown").initial == 52
    assert model("PM42-010-S260-R").item("acceleration_limit").initial is None


def test_baud_rates() -> None:
    h54, ph54 = model("H54-200-S500-R"), model("PH54-200-S500-R")
    assert [h54.baud_bps(v) for v in range(9)] == [
        9600, 57600, 115200, 1_000_000, 2_000_000, 3_000_000, 4_000_000, 4_500_000, 10_500_000
    ]  # fmt: skip
    assert h54.baud_bps(9) is None and h54.baud_bps(13) is None and h54.baud_bps(200) is None
    assert h54.baud_value(3_000_000) == 5
    assert ph54.baud_bps(8) == 6_000_000 and ph54.baud_bps(9) == 10_500_000
    with pytest.raises(UnknownNameError, match="no Baud Rate value for 6000000"):
        h54.baud_value(6_000_000)


def test_hardware_error_bits() -> None:
    for name in ("H54-200-S500-R", "PH54-200-S500-R"):
        m = model(name)
        assert m.hardware_errors(58) == (
            "motor_hall_sensor", "motor_encoder", "electrical_shock", "overload"
        )  # fmt: skip
        assert m.hardware_errors(0b000101) == ("input_voltage", "overheating")
        assert m.hardware_errors(0) == ()


def test_unknown_names_suggest_close_ones() -> None:
    with pytest.raises(UnknownNameError, match="did you mean goal_torque") as err:
        model("H54-200-S500-R").item("goal_torqe")
    assert isinstance(err.value, ProtocolError) and isinstance(err.value, LookupError)
    with pytest.raises(UnknownNameError, match="H54-200-S500-R"):
        model("H54-200-S500")
    with pytest.raises(UnknownNameError, match="model number 12345"):
        model(12345)
    with pytest.raises(UnknownNameError, match="did you mean present"):
        model("H54-200-S500-R").block("presnt")
    with pytest.raises(UnknownNameError, match="did you mean pro_r"):
        family("pro-r")
