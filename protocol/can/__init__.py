"""CAN sensor frames of Strider: the pelvis IMU and the two ankle force/torque sensors.

Classic CAN, 11-bit IDs, 8 data bytes, 1 Mbit/s. Every frame: three little-endian ``int16``
fields (bytes 0..5, value = raw * LSB, raw -32768 never sent), a status byte (byte 6: rolling
counter in bits 0..3, ``saturated`` in bit 4, the quaternion's left-out component in bits
5..6, bit 7 zero) and a CRC-8/SAE-J1850 over the ID and bytes 0..6 (byte 7). Details in
:mod:`protocol.can.layout`; vectors are in the sensor's own frame.

======  =====================  ==================================  ==============  =============
ID      frame                  fields (bytes 0..5)                 LSB             range
======  =====================  ==================================  ==============  =============
0x100   imu_angular_velocity   angular velocity x, y, z            1e-3 rad/s      +-32.767 rad/s
0x101   imu_specific_force     specific force x, y, z (f = a - g)  5e-3 m/s^2      +-163.8 m/s^2
0x102   imu_orientation        quaternion IMU->world, the three    2.16e-5         +-0.7071
                               smallest of w, x, y, z
0x110   ft_left_force          force x, y / z                      0.05 / 0.1 N    +-1638 / 3277 N
0x111   ft_left_torque         torque x, y / z                     0.01 / 0.005    +-327.7 / 163.8
                                                                   N m             N m
0x120   ft_right_force         as 0x110                            as 0x110        as 0x110
0x121   ft_right_torque        as 0x111                            as 0x111        as 0x111
======  =====================  ==================================  ==============  =============

Ranges, for a 45 kg humanoid: the gyro covers +-1877 deg/s (a falling pelvis turns at a few
rad/s), the accelerometer +-16.7 g (foot impacts), the vertical force about 7 body weights
(441 N standing), the lateral forces beyond any friction cone, the ankle torques a 3 kN
vertical load at 0.1 m from the sensor axis. Orientation resolution is ~4e-5 rad.

Rates: every frame at 500 Hz (decimation 2 of the 1 kHz physics tick), so the 200 Hz
controller gets 2 or 3 fresh samples of every frame each cycle and a single lost frame never
leaves it without one. Load at 1 Mbit/s: 7 frames x 500 Hz = 3500 frames/s; 111 bits per frame
nominal = 38.85 %, 135 bits with worst-case stuffing = 47.25 % (< 50 %). Nothing else shares
this bus (the motors are on RS-485). Any further node would need the F/T frames at 250 Hz
(then 33.75 % worst case; still one fresh sample per cycle). See :mod:`protocol.can.busload`.
"""

from protocol.can.busload import BusLoad, bus_load, frame_bits, sensor_bus_load
from protocol.can.crc8 import crc8, frame_crc
from protocol.can.errors import CanCrcError, CanEncodeError, CanFrameError, SlcanError
from protocol.can.frames import (
    DecodedFrame,
    RawFrame,
    checker_for,
    decode,
    decoder_for,
    encode,
    encoder_for,
    layout_of,
    value_count,
    values_writer_for,
)
from protocol.can.layout import (
    COUNTER_MASK,
    COUNTER_MODULO,
    FT_FRAMES,
    FT_LEFT_FORCE,
    FT_LEFT_TORQUE,
    FT_RATE_HZ,
    FT_RIGHT_FORCE,
    FT_RIGHT_TORQUE,
    IMU_ANGULAR_VELOCITY,
    IMU_ORIENTATION,
    IMU_RATE_HZ,
    IMU_SPECIFIC_FORCE,
    LAYOUT_BY_ID,
    LAYOUTS,
    SATURATED_BIT,
    Field,
    FrameKind,
    FrameLayout,
    Sensor,
)

__all__ = [
    "COUNTER_MASK",
    "COUNTER_MODULO",
    "FT_FRAMES",
    "FT_LEFT_FORCE",
    "FT_LEFT_TORQUE",
    "FT_RATE_HZ",
    "FT_RIGHT_FORCE",
    "FT_RIGHT_TORQUE",
    "IMU_ANGULAR_VELOCITY",
    "IMU_ORIENTATION",
    "IMU_RATE_HZ",
    "IMU_SPECIFIC_FORCE",
    "LAYOUTS",
    "LAYOUT_BY_ID",
    "SATURATED_BIT",
    "BusLoad",
    "CanCrcError",
    "CanEncodeError",
    "CanFrameError",
    "DecodedFrame",
    "Field",
    "FrameKind",
    "FrameLayout",
    "RawFrame",
    "Sensor",
    "SlcanError",
    "bus_load",
    "checker_for",
    "crc8",
    "decode",
    "decoder_for",
    "encode",
    "encoder_for",
    "frame_bits",
    "frame_crc",
    "layout_of",
    "sensor_bus_load",
    "value_count",
    "values_writer_for",
]
