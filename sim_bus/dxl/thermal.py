"""The electrical and thermal state of one emulated motor, stepped at its control rate.

Per step of ``dt`` with coil current ``i`` [A] (:class:`sim_bus.dxl.config.DeviceConfig`)::

    steady = ambient + heating_c_per_a2 * i^2                       [degC]
    T += dt / thermal_time_constant_s * (steady - T)                 (first order)
    V = supply_voltage_v - supply_resistance_ohm * |i|               [V]
    detected = OVERHEATING if T > Temperature Limit, | INPUT_VOLTAGE if V outside the limits

Held steps. With a constant current (torque/current or PWM mode between two writes) nothing
but T and the time changes from one step to the next, and once T and the steady value are
both within the Temperature Limit (and V within its limits) nothing can be detected either: T
moves monotonically toward ``steady`` (``dt / time_constant <= 1/2``). :meth:`Thermal.hold`
then lets the motor count such steps (:meth:`Thermal.count`) and :meth:`Thermal.settle`
integrates them, the same operations in the same order, when T or the time is next looked at.
"""

from __future__ import annotations

from sim_bus.dxl.config import DeviceConfig

BIT_INPUT_VOLTAGE = 0x01
BIT_OVERHEATING = 0x04


class Thermal:
    """Temperature [degC], input voltage [V], time [s] and the errors they show."""

    __slots__ = (
        "_held_current_a",
        "_temperature_c",
        "_time_s",
        "config",
        "detected_errors",
        "held_dt_s",
        "held_steps",
        "voltage_v",
    )

    def __init__(self, config: DeviceConfig) -> None:
        self.config = config
        self._temperature_c = config.ambient_temperature_c
        self._time_s = 0.0
        self.voltage_v = config.supply_voltage_v
        self.detected_errors = 0
        self.held_dt_s = 0.0  # the step of the held steps (0: not holding)
        self.held_steps = 0
        self._held_current_a = 0.0

    @property
    def temperature_c(self) -> float:
        self.settle()
        return self._temperature_c

    @temperature_c.setter
    def temperature_c(self, value: float) -> None:
        self.release()
        self._temperature_c = value

    @property
    def time_s(self) -> float:
        self.settle()
        return self._time_s

    @time_s.setter
    def time_s(self, value: float) -> None:
        self.release()
        self._time_s = value

    def step(
        self,
        current_a: float,
        dt_s: float,
        temp_limit: float,
        volt_range: tuple[float, float],
        hold: bool = False,
    ) -> int:
        """One step at ``current_a``; the errors detected (also in ``detected_errors``).
        With ``hold`` (the current stays constant), :meth:`hold` follows."""
        if self.held_steps:
            self.settle()
        cfg = self.config
        steady = cfg.ambient_temperature_c + cfg.heating_c_per_a2 * current_a**2
        self._temperature_c += dt_s / cfg.thermal_time_constant_s * (steady - self._temperature_c)
        self.voltage_v = cfg.supply_voltage_v - cfg.supply_resistance_ohm * abs(current_a)
        errors = BIT_OVERHEATING if self._temperature_c > temp_limit else 0
        low, high = volt_range
        if not low <= self.voltage_v <= high:
            errors |= BIT_INPUT_VOLTAGE
        self.detected_errors = errors
        self._time_s += dt_s
        if hold and not errors:
            self._hold(current_a, steady, dt_s, temp_limit)
        return errors

    def hold(self, current_a: float, dt_s: float, temp_limit: float) -> bool:
        """After a :meth:`step` at ``current_a``: whether the next steps at the same current
        may be counted (see the module docstring); if so, counting starts."""
        if self.detected_errors:
            return False
        cfg = self.config
        steady = cfg.ambient_temperature_c + cfg.heating_c_per_a2 * current_a**2
        self.settle()
        return self._hold(current_a, steady, dt_s, temp_limit)

    def _hold(self, current_a: float, steady: float, dt_s: float, temp_limit: float) -> bool:
        rate = dt_s / self.config.thermal_time_constant_s
        if not 0.0 < rate <= 0.5 or self._temperature_c > temp_limit or steady > temp_limit:
            return False
        self.held_dt_s, self._held_current_a = dt_s, current_a
        return True

    def count(self) -> None:
        """One held step (same current, same ``dt``, nothing detected)."""
        self.held_steps += 1

    def settle(self) -> None:
        """Integrate the counted steps: exactly what :meth:`step` would have computed."""
        steps = self.held_steps
        if not steps:
            return
        self.held_steps = 0
        cfg, dt = self.config, self.held_dt_s
        steady = cfg.ambient_temperature_c + cfg.heating_c_per_a2 * self._held_current_a**2
        rate = dt / cfg.thermal_time_constant_s
        temperature, time_s = self._temperature_c, self._time_s
        for _ in range(steps):
            temperature += rate * (steady - temperature)
            time_s += dt
        self._temperature_c, self._time_s = temperature, time_s

    def release(self) -> None:
        """Settle and stop holding (the current or a limit is about to change)."""
        self.settle()
        self.held_dt_s = 0.0
