"""Bits per CAN frame (nominal, worst-case stuffing) and the sensor bus load at 1 Mbit/s."""

from __future__ import annotations

import pytest

from protocol.can.busload import bus_load, frame_bits, sensor_bus_load, sensor_frames_per_second
from protocol.errors import ProtocolError


def test_bits_per_frame_match_the_literature() -> None:
    # Davis et al. 2007: 55 + 10 s bits worst case for 11-bit IDs, 80 + 10 s for 29-bit IDs.
    assert frame_bits(8, worst_case=False) == 111
    assert frame_bits(8, worst_case=True) == 135
    assert frame_bits(0, worst_case=True) == 55
    assert frame_bits(8, extended_id=True, worst_case=True) == 160
    assert frame_bits(8, extended_id=True, worst_case=False) == 131


def test_more_than_eight_data_bytes_is_not_classic_can() -> None:
    with pytest.raises(ProtocolError, match=r"0\.\.8 data bytes"):
        frame_bits(9, worst_case=True)


def test_default_sensor_rates_stay_under_half_the_bus() -> None:
    load = sensor_bus_load()
    assert load.frames_per_second == 3500.0
    assert load.percent_nominal == pytest.approx(38.85)
    assert load.percent_worst_case == pytest.approx(47.25)
    assert load.percent_worst_case < 50.0


def test_every_frame_at_one_kilohertz_would_not_fit() -> None:
    assert sensor_bus_load(1000.0, 1000.0).percent_worst_case > 90.0


def test_frames_per_second_counts_three_imu_and_four_ft_frames() -> None:
    assert sensor_frames_per_second(100.0, 10.0) == 3 * 100.0 + 4 * 10.0


def test_load_scales_with_bitrate() -> None:
    assert bus_load(1000.0, 500_000).percent_worst_case == pytest.approx(27.0)
