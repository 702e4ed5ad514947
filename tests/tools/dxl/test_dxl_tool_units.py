"""``dxl`` option and value parsing: units, bit rates, ID lists, printed values."""

from __future__ import annotations

import math

import pytest

from tools.dxl.session import parse_bauds, parse_ids
from tools.dxl.units import format_value, parse_value, raw_of, to_si
from tools.errors import CliError


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("0.5rad", (0.5, "rad")),
        ("30deg", (30.0, "deg")),
        ("1.2A", (1.2, "A")),
        ("-150mA", (-150.0, "mA")),
        ("2 rpm", (2.0, "rpm")),
        ("1e-3s", (0.001, "s")),
        ("500raw", (500.0, None)),
        ("500", (500.0, None)),
        ("0x1F", (31.0, None)),
    ],
)
def test_values_with_units(text: str, expected: tuple[float, str | None]) -> None:
    assert parse_value(text) == expected


def test_units_convert_to_the_item_si_unit() -> None:
    assert to_si("goal_position", "30deg", "rad") == pytest.approx(math.pi / 6)
    assert to_si("goal_torque", "150mA", "A") == pytest.approx(0.15)
    assert to_si("goal_velocity", "60rpm", "rad/s") == pytest.approx(2 * math.pi)
    assert to_si("goal_position", "500", "rad") is None
    assert raw_of("goal_position", "500raw") == 500


def test_wrong_unknown_and_fractional_units_are_clear() -> None:
    with pytest.raises(CliError, match=r"goal_position is in rad \(give rad, deg or raw\), not A"):
        to_si("goal_position", "1.2A", "rad")
    with pytest.raises(CliError, match="unknown unit 'furlong'"):
        parse_value("3furlong")
    with pytest.raises(CliError, match="is not a value"):
        parse_value("fast")
    with pytest.raises(CliError, match="whole numbers"):
        raw_of("goal_position", "1.5")
    with pytest.raises(CliError, match="led_red has no unit"):
        to_si("led_red", "3rad", "")


def test_printed_values_show_one_raw_step() -> None:
    rad_per_tick = 2 * math.pi / 501923
    assert format_value(39945, "rad", rad_per_tick) == "0.5000 rad (39945 raw)"
    assert format_value(74, "A", 33.0 / 2048) == "1.19 A (74 raw)"
    assert format_value(240, "V", 0.1) == "24.0 V (240 raw)"
    assert format_value(1, "", None) == "1"
    assert format_value(39945, "rad", rad_per_tick, raw_only=True) == "39945"


def test_bit_rates_and_id_lists() -> None:
    assert parse_bauds("57600,1M,3m,57.6k") == [57600, 1_000_000, 3_000_000, 57600]
    assert parse_ids("1,3,5-7,3") == [1, 3, 5, 6, 7]
    with pytest.raises(CliError, match="not a bit rate"):
        parse_bauds("fast")
    with pytest.raises(CliError, match=r"outside 0\.\.252"):
        parse_ids("250-260")
