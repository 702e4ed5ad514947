"""The models' speed-torque lines: the e-manual's two points, the line, and bad entries."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from test_tables_validation import _broken, _load_error

from protocol import tables
from protocol.tables.speed_torque import SpeedTorque

H54_200_LINE = ("no_load_speed_rpm = 33.1, continuous_speed_rpm = 29.0, "
                "continuous_torque_nm = 44.7")


def test_the_line_passes_through_no_load_and_the_continuous_rating() -> None:
    line = tables.model("H54-200-S500-R").speed_torque
    assert line is not None and line.source.startswith("e-manual")
    w0 = 33.1 * 2 * math.pi / 60
    assert line.no_load_speed_rad_s == pytest.approx(w0)
    assert line.gradient_nm_s_per_rad == pytest.approx(44.7 / ((33.1 - 29.0) * 2 * math.pi / 60))
    wc = 29.0 * 2 * math.pi / 60
    assert line.torque_bounds_nm(wc)[1] == pytest.approx(44.7)  # the continuous rating
    assert line.torque_bounds_nm(w0)[1] == pytest.approx(0.0, abs=1e-9)
    low, high = line.torque_bounds_nm(-wc)  # turning backward: the same line, mirrored
    assert low == pytest.approx(-44.7) and high == pytest.approx(-line.torque_bounds_nm(wc)[0])


def test_the_strider_motors_all_have_a_line() -> None:
    for name, no_load in (("H54-200-S500-R", 33.1), ("H54-100-S500-R", 33.3),
                          ("H42-20-S300-R", 32.7), ("M42-10-S260-R", 28.0)):
        line = tables.model(name).speed_torque
        assert isinstance(line, SpeedTorque) and line.no_load_speed_rpm == no_load, name
    assert tables.model("L54-50-S500-R").speed_torque is None  # no speeds printed


@pytest.mark.parametrize(
    ("new", "message"),
    [
        (H54_200_LINE.replace("29.0", "33.1"),
         "pro_r.toml: model H54-200-S500-R: speed_torque: continuous_speed_rpm 33.1 must be "
         "below no_load_speed_rpm 33.1"),
        (H54_200_LINE.replace("44.7", "-1"),
         "pro_r.toml: model H54-200-S500-R: speed_torque: continuous_torque_nm must be a "
         "positive number, got -1"),
        (H54_200_LINE + ", stall_torque_nm = 300",
         "pro_r.toml: model H54-200-S500-R: speed_torque: unknown key 'stall_torque_nm'"),
        (H54_200_LINE.replace("no_load_speed_rpm = 33.1, ", ""),
         "pro_r.toml: model H54-200-S500-R: speed_torque: missing key 'no_load_speed_rpm'"),
    ],
)
def test_a_bad_line_names_the_file_model_and_key(tmp_path: Path, new: str, message: str) -> None:
    assert message in _load_error(_broken(tmp_path, H54_200_LINE, new))
