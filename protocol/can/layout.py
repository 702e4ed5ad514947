"""Declarative layouts of the seven CAN sensor frames (the table is in :mod:`protocol.can`).

Every frame is a classic CAN data frame with an 11-bit ID and 8 data bytes, little-endian:

- bytes 0..5: three ``int16`` fields; a field's value in SI units is ``raw * lsb``. Raw
  ``-32768`` (``0x8000``) is never sent, so every range is symmetric (``+-32767 * lsb``);
- byte 6: status: bits 0..3 a rolling counter (0..15, +1 per frame of that ID, wraps),
  bit 4 ``saturated`` (a value was out of range and was clipped to the range),
  bits 5..6 the index (w=0, x=1, y=2, z=3) of the quaternion component left out of an
  orientation frame (zero in the other frames), bit 7 reserved (zero);
- byte 7: CRC-8/SAE-J1850 over the ID and bytes 0..6 (see :mod:`protocol.can.crc8`).

An orientation frame carries a unit quaternion as its "smallest three": the component of
largest magnitude is made positive (q and -q are the same rotation) and left out; the other
three, each within +-1/sqrt(2), are sent with an LSB of 1/(sqrt(2) * 32767) ~ 2.2e-5 and the
missing one is sqrt(1 - a^2 - b^2 - c^2) on decode.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

RAW_MAX = 32767
"""Largest raw ``int16`` magnitude sent; ``-32768`` is invalid."""
RAW_INVALID = -32768
DATA_BYTES = 8
STATUS_OFFSET = 6
CRC_OFFSET = 7
COUNTER_MASK = 0x0F
COUNTER_MODULO = 16
SATURATED_BIT = 0x10
QUATERNION_INDEX_SHIFT = 5
QUATERNION_INDEX_MASK = 0x60
RESERVED_MASK = 0x80
QUATERNION_LSB = 1.0 / (math.sqrt(2.0) * RAW_MAX)
"""LSB of an orientation frame's three sent quaternion components (dimensionless)."""


class FrameKind(enum.Enum):
    """How bytes 0..5 of a frame are interpreted."""

    VECTOR3 = "vector3"
    QUATERNION = "quaternion"


class Sensor(enum.IntEnum):
    """The three sensor nodes on the CAN bus (values index per-sensor state arrays)."""

    IMU = 0
    FT_LEFT = 1
    FT_RIGHT = 2


@dataclass(frozen=True)
class Field:
    """One ``int16`` field: name, byte offset in the payload, LSB [SI unit per count], unit."""

    name: str
    offset: int
    lsb: float
    unit: str

    @property
    def max_value(self) -> float:
        """Largest magnitude representable [SI unit]: ``32767 * lsb``."""
        return RAW_MAX * self.lsb


@dataclass(frozen=True)
class FrameLayout:
    """One frame: what it carries, under which ID, from which sensor, in which fields."""

    name: str
    arbitration_id: int
    sensor: Sensor
    kind: FrameKind
    fields: tuple[Field, Field, Field]
    stream: int
    """Index of this frame among :data:`LAYOUTS` (used for per-frame state arrays)."""


def _fields(prefix: str, unit: str, lsb_x: float, lsb_y: float, lsb_z: float) -> tuple:
    return (
        Field(f"{prefix}_x", 0, lsb_x, unit),
        Field(f"{prefix}_y", 2, lsb_y, unit),
        Field(f"{prefix}_z", 4, lsb_z, unit),
    )


def _layout(
    name: str,
    aid: int,
    sensor: Sensor,
    fields: tuple,
    stream: int,
    kind: FrameKind = FrameKind.VECTOR3,
) -> FrameLayout:
    return FrameLayout(name, aid, sensor, kind, fields, stream)


_Q = QUATERNION_LSB
_QUATERNION_FIELDS = (Field("q_a", 0, _Q, "1"), Field("q_b", 2, _Q, "1"), Field("q_c", 4, _Q, "1"))
_FORCE_FIELDS = _fields("force", "N", 0.05, 0.05, 0.1)
_TORQUE_FIELDS = _fields("torque", "N m", 0.01, 0.01, 0.005)
_GYRO_FIELDS = _fields("angular_velocity", "rad/s", 1e-3, 1e-3, 1e-3)
_ACCEL_FIELDS = _fields("specific_force", "m/s^2", 5e-3, 5e-3, 5e-3)

IMU_ANGULAR_VELOCITY = _layout("imu_angular_velocity", 0x100, Sensor.IMU, _GYRO_FIELDS, 0)
IMU_SPECIFIC_FORCE = _layout("imu_specific_force", 0x101, Sensor.IMU, _ACCEL_FIELDS, 1)
IMU_ORIENTATION = _layout(
    "imu_orientation", 0x102, Sensor.IMU, _QUATERNION_FIELDS, 2, FrameKind.QUATERNION
)
FT_LEFT_FORCE = _layout("ft_left_force", 0x110, Sensor.FT_LEFT, _FORCE_FIELDS, 3)
FT_LEFT_TORQUE = _layout("ft_left_torque", 0x111, Sensor.FT_LEFT, _TORQUE_FIELDS, 4)
FT_RIGHT_FORCE = _layout("ft_right_force", 0x120, Sensor.FT_RIGHT, _FORCE_FIELDS, 5)
FT_RIGHT_TORQUE = _layout("ft_right_torque", 0x121, Sensor.FT_RIGHT, _TORQUE_FIELDS, 6)

LAYOUTS: tuple[FrameLayout, ...] = (
    IMU_ANGULAR_VELOCITY,
    IMU_SPECIFIC_FORCE,
    IMU_ORIENTATION,
    FT_LEFT_FORCE,
    FT_LEFT_TORQUE,
    FT_RIGHT_FORCE,
    FT_RIGHT_TORQUE,
)
"""All sensor frames, in stream order (``LAYOUTS[i].stream == i``), by rising ID."""

LAYOUT_BY_ID: dict[int, FrameLayout] = {layout.arbitration_id: layout for layout in LAYOUTS}

FT_FRAMES: dict[Sensor, tuple[FrameLayout, FrameLayout]] = {
    Sensor.FT_LEFT: (FT_LEFT_FORCE, FT_LEFT_TORQUE),
    Sensor.FT_RIGHT: (FT_RIGHT_FORCE, FT_RIGHT_TORQUE),
}
"""(force frame, torque frame) of each ankle force/torque sensor."""

IMU_RATE_HZ = 500.0
"""Nominal send rate of each IMU frame [Hz]: 2.5 samples per 5 ms controller cycle."""
FT_RATE_HZ = 500.0
"""Nominal send rate of each force/torque frame [Hz]."""


def streams_of(sensor: Sensor) -> tuple[int, int]:
    """``(first, stop)`` stream indices of ``sensor``'s frames in :data:`LAYOUTS`."""
    streams = [layout.stream for layout in LAYOUTS if layout.sensor is sensor]
    return streams[0], streams[-1] + 1
