"""CAN bus load of the sensor frames: bits per frame (nominal and worst-case stuffing) x rate.

A classic CAN data frame with ``s`` data bytes has ``g + 8 s`` bits from start-of-frame to the
end of the CRC field, where bit stuffing applies (``g`` = 34 with an 11-bit ID, 54 with a 29-bit
ID), plus 13 bits never stuffed (CRC delimiter, ACK slot and delimiter, 7 bits of end of frame,
3 bits of interframe space). Worst case, one stuff bit follows every 4 bits after the first:
``floor((g + 8 s - 1) / 4)`` more (Davis, Burns, Bril, Lukkien, "Controller Area Network (CAN)
schedulability analysis: refuted, revisited and revised", Real-Time Systems 35, 2007).
For 8 data bytes and an 11-bit ID: 111 bits nominal, 135 bits worst case.
"""

from __future__ import annotations

from dataclasses import dataclass

from protocol.can.layout import DATA_BYTES, FT_RATE_HZ, IMU_RATE_HZ, LAYOUTS, Sensor
from protocol.errors import ProtocolError

BITRATE_BPS = 1_000_000
"""Bit rate of the sensor bus [bit/s]."""


def frame_bits(data_bytes: int = DATA_BYTES, *, extended_id: bool = False, worst_case: bool) -> int:
    """Bits on the wire for one data frame, interframe space included."""
    if not 0 <= data_bytes <= 8:
        raise ProtocolError(f"a classic CAN frame has 0..8 data bytes, not {data_bytes}")
    stuffed_region = (54 if extended_id else 34) + 8 * data_bytes
    stuff_bits = (stuffed_region - 1) // 4 if worst_case else 0
    return stuffed_region + 13 + stuff_bits


@dataclass(frozen=True)
class BusLoad:
    """Load of a set of periodic frames on one bus."""

    frames_per_second: float
    bits_per_second_nominal: float
    bits_per_second_worst_case: float
    bitrate_bps: int

    @property
    def percent_nominal(self) -> float:
        """Load without stuff bits [% of the bit rate]."""
        return 100.0 * self.bits_per_second_nominal / self.bitrate_bps

    @property
    def percent_worst_case(self) -> float:
        """Load with worst-case bit stuffing in every frame [% of the bit rate]."""
        return 100.0 * self.bits_per_second_worst_case / self.bitrate_bps


def bus_load(frames_per_second: float, bitrate_bps: int = BITRATE_BPS) -> BusLoad:
    """Load of ``frames_per_second`` 8-byte, 11-bit-ID frames at ``bitrate_bps``."""
    return BusLoad(
        frames_per_second=frames_per_second,
        bits_per_second_nominal=frames_per_second * frame_bits(worst_case=False),
        bits_per_second_worst_case=frames_per_second * frame_bits(worst_case=True),
        bitrate_bps=bitrate_bps,
    )


def sensor_frames_per_second(
    imu_rate_hz: float = IMU_RATE_HZ, ft_rate_hz: float = FT_RATE_HZ
) -> float:
    """Frames per second of all sensor frames, each IMU frame at ``imu_rate_hz`` and each F/T
    frame at ``ft_rate_hz`` [Hz]."""
    return sum(imu_rate_hz if layout.sensor is Sensor.IMU else ft_rate_hz for layout in LAYOUTS)


def sensor_bus_load(
    imu_rate_hz: float = IMU_RATE_HZ, ft_rate_hz: float = FT_RATE_HZ, bitrate_bps: int = BITRATE_BPS
) -> BusLoad:
    """Load of the IMU's 3 frames and the two F/T sensors' 2 frames each at the given rates."""
    return bus_load(sensor_frames_per_second(imu_rate_hz, ft_rate_hz), bitrate_bps)
