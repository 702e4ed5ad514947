"""Raw register units <-> SI, as small pure functions.

These are the formulas behind :meth:`protocol.tables.Model.to_si` / ``from_si``; they take the
per-model constant explicitly so a caller can precompute scales for the 5 ms loop.

- position: ``q [rad] = ticks * 2*pi / resolution`` (resolution in pulses per output rev)
- velocity: ``w [rad/s] = raw * unit_rpm * 2*pi / 60`` (``unit_rpm``: output rev/min per LSB,
  e.g. 0.00199234 for H54 PRO-R, 0.01 for the P series)
- current: ``i [A] = raw * unit_ma / 1000`` (PRO-R 54-size 33000/2048 mA, 42-size 8250/2048 mA,
  P series 1 mA)
- voltage 0.1 V, temperature 1 degC, Return Delay Time 2 us per LSB
- torque from current: ``tau [N m] = i [A] * kt [N m/A]`` where ``kt`` is an *estimate*
  (spec continuous torque / continuous current, dynamixel.md section 3.5, about +-50 %).

Functions returning raw values round to the nearest integer and do not clamp.
"""

from __future__ import annotations

import math

TWO_PI = 2.0 * math.pi
RPM_TO_RAD_S = TWO_PI / 60.0
RPM2_TO_RAD_S2 = TWO_PI / 3600.0
VOLT_PER_LSB = 0.1
DEGC_PER_LSB = 1.0
RETURN_DELAY_S_PER_LSB = 2e-6


def rad_per_tick(resolution: int) -> float:
    """Radians per position pulse for ``resolution`` pulses per output revolution."""
    return TWO_PI / resolution


def ticks_to_rad(ticks: int, resolution: int) -> float:
    """Position in rad from pulses: ``ticks * 2*pi / resolution``."""
    return ticks * TWO_PI / resolution


def rad_to_ticks(rad: float, resolution: int) -> int:
    """Position in pulses (nearest) from rad."""
    return round(rad * resolution / TWO_PI)


def velocity_raw_to_rad_s(raw: int, unit_rpm: float) -> float:
    """Velocity in rad/s from raw LSBs of ``unit_rpm`` output rev/min each."""
    return raw * unit_rpm * RPM_TO_RAD_S


def rad_s_to_velocity_raw(rad_s: float, unit_rpm: float) -> int:
    """Raw velocity LSBs (nearest) from rad/s."""
    return round(rad_s / (unit_rpm * RPM_TO_RAD_S))


def current_raw_to_a(raw: int, unit_ma: float) -> float:
    """Current in A from raw LSBs of ``unit_ma`` mA each."""
    return raw * unit_ma / 1000.0


def a_to_current_raw(amps: float, unit_ma: float) -> int:
    """Raw current LSBs (nearest) from A."""
    return round(amps * 1000.0 / unit_ma)


def voltage_raw_to_v(raw: int) -> float:
    """Input voltage in V from raw (0.1 V per LSB)."""
    return raw * VOLT_PER_LSB


def v_to_voltage_raw(volts: float) -> int:
    """Raw voltage (nearest 0.1 V) from V."""
    return round(volts / VOLT_PER_LSB)


def temperature_raw_to_degc(raw: int) -> float:
    """Temperature in degC from raw (1 degC per LSB)."""
    return raw * DEGC_PER_LSB


def return_delay_raw_to_s(raw: int) -> float:
    """Return Delay Time in s from raw (2 us per LSB; 250 -> 0.0005 s)."""
    return raw * RETURN_DELAY_S_PER_LSB


def s_to_return_delay_raw(seconds: float) -> int:
    """Raw Return Delay Time (nearest 2 us) from s."""
    return round(seconds / RETURN_DELAY_S_PER_LSB)


def current_to_torque_nm(amps: float, torque_constant_nm_per_a: float) -> float:
    """Output torque estimate in N m from motor current in A (``tau = kt * i``)."""
    return amps * torque_constant_nm_per_a


def torque_to_current_a(torque_nm: float, torque_constant_nm_per_a: float) -> float:
    """Motor current in A for an output torque in N m (``i = tau / kt``)."""
    return torque_nm / torque_constant_nm_per_a


def unit_scale(
    kind: str,
    *,
    resolution: int,
    velocity_unit_rpm: float | None,
    current_unit_ma: float,
    acceleration_unit_rad_s2: float | None,
) -> float | None:
    """SI per raw LSB for a per-model unit kind (``None`` if a constant is unknown).

    Kinds: ``position`` (rad), ``velocity`` (rad/s), ``current`` (A), ``acceleration``
    (rad/s^2 at the output).
    """
    if kind == "position":
        return rad_per_tick(resolution)
    if kind == "velocity":
        return None if velocity_unit_rpm is None else velocity_unit_rpm * RPM_TO_RAD_S
    if kind == "current":
        return current_unit_ma / 1000.0
    if kind == "acceleration":
        return acceleration_unit_rad_s2
    raise ValueError(f"unknown per-model unit kind {kind!r}")


PER_MODEL_KINDS = ("position", "velocity", "current", "acceleration")
