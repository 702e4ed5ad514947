"""The parameters an emulated motor's loops use, read from its control table.

:class:`MotorParameters` (a part of :class:`sim_bus.dxl.motor.MotorModel`) turns registers into
SI parameters: operating mode and torque, current limit and goal, velocity limit, goal and
profile, goal position, loop gains (times :class:`sim_bus.dxl.config.LoopScaling`), PWM, and the
temperature and voltage limits. Everything is read again when the memory version moved on
(any write, reset or ``set``); a single-item Write the device reports through
:meth:`MotorParameters.note_write` re-reads only the group that depends on that item, the
same computation on the same registers.
"""

from __future__ import annotations

import math
from collections.abc import Callable

_INF = math.inf


class MotorParameters:
    """The loops' parameters (a mixin of MotorModel: it holds the attributes)."""

    __slots__ = ()

    def _loaders(self) -> dict[str, Callable[[], None]]:
        """Item name -> the loader of the parameters that depend on it (see note_write)."""
        groups: list[tuple[Callable[[], None], tuple[str, ...]]] = [
            (self._load_mode, ("operating_mode", "torque_enable")),
            (self._load_current, (self.limit_name, self.goal_current_name)),
            (self._load_velocity, ("velocity_limit", "goal_velocity", "goal_acceleration")),
            (self._load_position, ("homing_offset", "goal_position")),
            (self._load_gains, ("velocity_p_gain", "velocity_i_gain", "position_p_gain")),
            (self._load_limits, ("temperature_limit", "min_voltage_limit", "max_voltage_limit")),
        ]
        if not self.pro_r:
            groups += [
                (self._load_velocity, ("profile_velocity", "profile_acceleration")),
                (self._load_gains, ("position_i_gain", "position_d_gain")),
                (self._load_pwm, ("pwm_limit", "goal_pwm")),
            ]
        groups.append((self._load_limits, ("moving_threshold",)))
        return {name: load for load, names in groups for name in names}

    def _load(self) -> None:
        """Every parameter from the table."""
        self._load_mode()
        self._load_current()
        self._load_velocity()
        self._load_position()
        self._load_gains()
        self._load_pwm()
        self._load_limits()

    def note_write(self, name: str, before: int, value: int | None = None) -> None:
        """Item ``name`` was just stored (raw ``value``, if given), the memory version moving
        on from ``before``: if the parameters were up to date, re-read only those that depend
        on it."""
        if self.version != before:
            return  # already behind: everything is re-read at the next use
        load = self._loader.get(name)
        if load is not None:
            thermal = self.thermal
            if thermal.held_dt_s or thermal.held_steps:
                thermal.release()  # the held steps ran with the old parameters
            if value is not None and name == self.goal_current_name:
                self._set_goal_current(value)  # what _load_current reads back
            else:
                load()
        self.version = self.mem.version

    def _load_mode(self) -> None:
        get = self.mem.get
        self.mode = get("operating_mode")
        self.torque_on = get("torque_enable") == 1

    def _load_current(self) -> None:
        get = self.mem.get
        self.i_limit = get(self.limit_name) * self.i_scale
        self._set_goal_current(get(self.goal_current_name))

    def _set_goal_current(self, raw: int) -> None:
        self.goal_i = raw * self.i_scale
        if self.pro_r:
            self.i_cap = min(abs(self.goal_i), self.i_limit) if self.goal_i else self.i_limit
        else:
            self.i_cap = self.i_limit

    def _load_velocity(self) -> None:
        get = self.mem.get
        self.v_limit = get("velocity_limit") * self.v_scale
        self.goal_w = get("goal_velocity") * self.v_scale
        if self.pro_r:
            accel = get("goal_acceleration") * self.a_scale
            on = accel > 0.0 and self.goal_w != 0.0
            self.prof_v, self.prof_a = (abs(self.goal_w), accel) if on else (_INF, _INF)
            self.v_cap = abs(self.goal_w) or self.v_limit
        else:
            self.prof_v = get("profile_velocity") * self.v_scale or _INF
            self.prof_a = get("profile_acceleration") * self.a_scale or _INF
            self.v_cap = self.v_limit

    def _load_position(self) -> None:
        get = self.mem.get
        self.homing = get("homing_offset")
        self.goal_rad = (
            get("goal_position") - self.homing + self.turn_offset_ticks
        ) * self.tick_rad

    def _load_gains(self) -> None:
        get, cfg = self.mem.get, self.scaling
        self.kvp = get("velocity_p_gain") * cfg.velocity_p
        self.kvi = get("velocity_i_gain") * cfg.velocity_i
        self.kpp = get("position_p_gain") * cfg.position_p
        if self.pro_r:
            self.kpi = self.kpd = 0.0
        else:
            self.kpi = get("position_i_gain") * cfg.position_i
            self.kpd = get("position_d_gain") * cfg.position_d

    def _load_pwm(self) -> None:
        if self.pro_r:
            self.pwm = self.pwm_limit = 0.0
            return
        get = self.mem.get
        self.pwm_limit = get("pwm_limit")
        self.pwm = get("goal_pwm") / self.pwm_limit if self.pwm_limit else 0.0

    def _load_limits(self) -> None:
        get = self.mem.get
        self.temp_limit = get("temperature_limit")
        self.volt_range = (get("min_voltage_limit") * 0.1, get("max_voltage_limit") * 0.1)
        self.moving_threshold = get("moving_threshold")
