"""The physics and firmware loops inside one emulated motor, stepped at its control rate.

Per step (``dt`` = 1 ms by default): the coil current is computed for the operating mode,
clamped, turned into output torque ``tau = Kt * efficiency * i`` on the :class:`Joint`, the
joint is integrated if the motor owns it, and the thermal model advances.

* Mode 0 (torque/current): ``i = Goal Torque|Goal Current``, clamped by Torque/Current Limit.
* Mode 1 (velocity): velocity PI on Goal Velocity (clamped by Velocity Limit).
* Modes 3/4 (position, extended position): the profile (:mod:`sim_bus.dxl.profile`) moves a
  reference toward Goal Position; position PID -> velocity setpoint (capped by Goal Velocity on
  PRO-R if non-zero, else Velocity Limit) -> velocity PI -> current, capped by Goal Torque on
  PRO-R if non-zero, else Torque/Current Limit; the integrator stops while the current is
  saturated. Gains are the table's registers times :class:`sim_bus.dxl.config.LoopScaling`.
* Mode 16 (P-series PWM): a crude stand-in, ``i = Goal PWM / PWM Limit * Current Limit``;
  Present PWM reports ``i / Current Limit * PWM Limit`` in every mode (no winding model).

Torque off: no current (the joint coasts). :meth:`MotorModel.refresh` writes the present
registers: encoder ticks quantised at the model's resolution (plus Homing Offset), velocity in
the model's LSB, current with seeded Gaussian noise, input voltage, temperature, Moving.
The parameters come from the table (:mod:`sim_bus.dxl.parameters`), the electrical and thermal
state is :mod:`sim_bus.dxl.thermal`'s (with its held steps at a constant current).
"""

from __future__ import annotations

import struct
from collections.abc import Callable

import numpy as np

from protocol import tables
from protocol.errors import ProtocolError
from sim_bus.dxl.config import DeviceConfig
from sim_bus.dxl.errors import DxlSimError
from sim_bus.dxl.memory import ControlMemory
from sim_bus.dxl.parameters import MotorParameters
from sim_bus.dxl.profile import profile_step
from sim_bus.dxl.thermal import Thermal
from sim_bus.joint import Joint

#: Present registers every model has, in the order :meth:`MotorModel.refresh` computes them.
PRESENT_BASE = ("present_position", "present_velocity", "present_current")
PRESENT_BASE += ("present_input_voltage", "present_temperature", "moving")
#: The address order of PRESENT_BASE that one struct packs at once (PRO-R).
BLOCK_ORDER = ("moving", "present_position", "present_velocity", "present_current")
BLOCK_ORDER += ("present_input_voltage", "present_temperature")


def _clamp(value: float, limit: float) -> float:
    return -limit if value < -limit else (limit if value > limit else value)


class MotorModel(MotorParameters):
    """Control loops, electrical and thermal state of one motor (see the module docstring)."""

    __slots__ = (
        "_block",
        "_bounds",
        "_homing",
        "_loader",
        "_normals",
        "_present",
        "_present_base",
        "_speed_gradient_a",
        "_speed_no_load_rad_s",
        "_torque_per_a",
        "a_scale",
        "config",
        "current_a",
        "goal_current_name",
        "goal_i",
        "goal_rad",
        "goal_w",
        "held_torque",
        "homing",
        "i_cap",
        "i_limit",
        "i_scale",
        "int_position",
        "int_velocity",
        "joint",
        "kpd",
        "kpi",
        "kpp",
        "kt",
        "kvi",
        "kvp",
        "limit_name",
        "mem",
        "mode",
        "moving_threshold",
        "owns_joint",
        "pro_r",
        "prof_a",
        "prof_v",
        "profiling",
        "pwm",
        "pwm_limit",
        "ref_rad",
        "ref_rad_s",
        "resolution",
        "rng",
        "scaling",
        "temp_limit",
        "thermal",
        "tick_rad",
        "torque_on",
        "turn_offset_ticks",
        "v_cap",
        "v_limit",
        "v_scale",
        "version",
        "volt_range",
    )

    def __init__(
        self,
        memory: ControlMemory,
        config: DeviceConfig,
        joint: Joint,
        rng: np.random.Generator,
        *,
        owns_joint: bool,
    ) -> None:
        model = memory.model
        self.mem, self.config, self.joint, self.rng = memory, config, joint, rng
        self.owns_joint = owns_joint
        self.pro_r = model.family == "pro_r"
        self.goal_current_name = model.goal_current_name
        self.limit_name = "torque_limit" if self.pro_r else "current_limit"
        try:
            self.kt = model.torque_constant(config.torque_constant_nm_per_a)
            self.i_scale = model.si_scale(self.goal_current_name)
            self.v_scale = model.si_scale("present_velocity")
            self.a_scale = model.si_scale(
                "goal_acceleration" if self.pro_r else "profile_acceleration"
            )
        except ProtocolError as exc:
            raise DxlSimError(f"model {model.name} cannot be emulated: {exc}") from None
        self.tick_rad = tables.rad_per_tick(model.resolution)
        self.resolution = model.resolution
        self.scaling = config.scaling(model.family)
        self._present_base = tuple(
            (item.struct.pack_into, item.address, item.min, item.max)
            for item in (model.item(n) for n in PRESENT_BASE)
        )
        self._present = [
            (name, item.struct.pack_into, item.address, item.min, item.max)
            for name, item in ((n, model.item(n)) for n in self._present_names(memory))
        ]
        self._bounds = tuple(v for pack, at, low, high in self._present_base for v in (low, high))
        self._block = self._present_block(model)
        self._normals = np.zeros(2)
        homing = model.item("homing_offset")
        self._homing = (homing.struct.unpack_from, homing.address)
        self._torque_per_a = self.kt * config.gear_efficiency
        self._speed_gradient_a, self._speed_no_load_rad_s = self._speed_line(model, config)
        self._loader = self._loaders()
        self.current_a = 0.0
        self.thermal = Thermal(config)
        #: The joint torque a held step applies again (see step).
        self.held_torque = 0.0
        self.turn_offset_ticks = 0
        self.reset_loops()
        #: The memory version the parameters in use were read at.
        self.version = -1

    # --- electrical and thermal state (sim_bus.dxl.thermal) -----------------------------
    @property
    def temperature_c(self) -> float:
        return self.thermal.temperature_c

    @temperature_c.setter
    def temperature_c(self, value: float) -> None:
        self.thermal.temperature_c = value

    @property
    def time_s(self) -> float:
        return self.thermal.time_s

    @time_s.setter
    def time_s(self, value: float) -> None:
        self.thermal.time_s = value

    @property
    def voltage_v(self) -> float:
        return self.thermal.voltage_v

    @property
    def detected_errors(self) -> int:
        return self.thermal.detected_errors

    def _speed_line(self, model: tables.Model, config: DeviceConfig) -> tuple[float, float]:
        """``(gradient [A s/rad], no-load speed [rad/s])`` of the speed-torque line in coil
        current, or ``(0, 0)`` when ``config.speed_torque_limit`` is off."""
        if not config.speed_torque_limit:
            return 0.0, 0.0
        line = model.speed_torque
        if line is None:
            raise DxlSimError(f"model {model.name}: speed_torque_limit is on, but the model's "
                              "table has no speed_torque line")
        return line.gradient_nm_s_per_rad / self._torque_per_a, line.no_load_speed_rad_s

    @property
    def speed_limited(self) -> bool:
        """Whether the speed-torque line bounds the current (``speed_torque_limit``)."""
        return self._speed_gradient_a > 0.0

    def holds_at_speed(self) -> bool:
        """Whether the held current is still inside the speed-torque line (always without
        the line): a held step may apply the same torque again."""
        return not self._speed_gradient_a or self._speed_bounded(self.current_a) == self.current_a

    def _speed_bounded(self, current_a: float) -> float:
        """``current_a`` [A] kept inside what the supply leaves at the joint's speed (the
        line's :meth:`~protocol.tables.speed_torque.SpeedTorque.torque_bounds_nm` over the
        torque per ampere, on plain floats: it runs every step of every motor)."""
        w = self.joint.velocity()
        g, w0 = self._speed_gradient_a, self._speed_no_load_rad_s
        high, low = g * (w0 - w), -g * (w0 + w)
        return high if current_a > high else (low if current_a < low else current_a)

    @staticmethod
    def _present_block(model: tables.Model) -> tuple[Callable[..., None], int] | None:
        """``(pack_into, address)`` of one struct over the base present registers when they lie
        in :data:`BLOCK_ORDER` with only undefined bytes between them (PRO-R 610..625)."""
        items = sorted((model.item(n) for n in PRESENT_BASE), key=lambda it: it.address)
        if tuple(it.name for it in items) != BLOCK_ORDER:
            return None
        layout, at = "<", items[0].address
        for item in items:
            if any(model.table.item_at(a) is not None for a in range(at, item.address)):
                return None
            layout += "x" * (item.address - at) + item.struct.format[-1]
            at = item.end
        return struct.Struct(layout).pack_into, items[0].address

    @staticmethod
    def _present_names(memory: ControlMemory) -> list[str]:
        """The present registers besides :data:`PRESENT_BASE` that the model has."""
        extra = ["realtime_tick", "moving_status", "present_pwm"]
        extra += ["velocity_trajectory", "position_trajectory"]
        return [n for n in extra if memory.has(n)]

    def reset_loops(self) -> None:
        """Forget integrators and profile: the reference restarts at the joint's position."""
        self.ref_rad = self.joint.position()
        self.ref_rad_s = 0.0
        self.profiling = False
        self.int_velocity = 0.0
        self.int_position = 0.0

    # --- one control step ------------------------------------------------------------
    def step(self, dt_s: float) -> int:
        """Advance the loops, the joint (if owned) and the thermal model by ``dt_s`` [s];
        the hardware error bits detected (overheating, input voltage).

        A step at a constant current that cannot detect anything (see
        :mod:`sim_bus.dxl.thermal`) only applies the same joint torque again and is counted.
        """
        thermal = self.thermal
        if self.version != self.mem.version:
            thermal.release()
            self._load()
            self.version = self.mem.version
        elif dt_s == thermal.held_dt_s and self.holds_at_speed():
            self.joint.apply_torque(self.held_torque)
            thermal.held_steps += 1
            return 0
        elif thermal.held_dt_s:
            thermal.release()
        if not self.torque_on:
            current = 0.0
            self.reset_loops()
        elif self.mode == 0:
            current = _clamp(self.goal_i, self.i_limit)
        elif self.mode == 16:
            current = _clamp(self.pwm, 1.0) * self.i_limit
        elif self.mode == 1:
            current = self._velocity_loop(_clamp(self.goal_w, self.v_limit), dt_s)
        else:
            current = self._velocity_loop(self._position_loop(dt_s), dt_s)
        commanded = current
        if self._speed_gradient_a:
            current = self._speed_bounded(current)
        self.current_a = current
        torque = self._torque_per_a * current
        self.joint.apply_torque(torque)
        if self.owns_joint:
            self.joint.step(dt_s)  # type: ignore[attr-defined]
        # A current the speed bound changed is not held: the bound moves with the speed.
        constant = (self.torque_on and self.mode in (0, 16) and not self.owns_joint
                    and current == commanded)
        errors = thermal.step(current, dt_s, self.temp_limit, self.volt_range, constant)
        if thermal.held_dt_s:
            self.held_torque = torque
        return errors

    def _position_loop(self, dt_s: float) -> float:
        self.ref_rad, self.ref_rad_s, self.profiling = profile_step(
            self.ref_rad, self.ref_rad_s, self.goal_rad, self.prof_v, self.prof_a, dt_s
        )
        error = self.ref_rad - self.joint.position()
        self.int_position += error * dt_s
        command = self.kpp * error + self.kpi * self.int_position - self.kpd * self.joint.velocity()
        return _clamp(command, self.v_cap)

    def _velocity_loop(self, setpoint_rad_s: float, dt_s: float) -> float:
        error = setpoint_rad_s - self.joint.velocity()
        current = self.kvp * error + self.kvi * (self.int_velocity + error * dt_s)
        if abs(current) <= self.i_cap:
            self.int_velocity += error * dt_s  # anti-windup: integrate only when unsaturated
            return current
        return _clamp(self.kvp * error + self.kvi * self.int_velocity, self.i_cap)

    # --- registers ----------------------------------------------------------------------
    def position_ticks(self) -> int:
        """Present Position as the encoder reports it [pulse]."""
        ticks = round(self.joint.position() / self.tick_rad)
        return ticks + self.mem.get("homing_offset") - self.turn_offset_ticks

    def clear_turns(self) -> None:
        """Clear (0x10): bring Present Position within one turn; Goal Position follows."""
        ticks = self.position_ticks()
        half = self.resolution // 2
        wrapped = (ticks + half) % self.resolution - half
        shift = ticks - wrapped
        self.turn_offset_ticks += shift
        goal = self.mem.item("goal_position")
        self.mem.set(
            "goal_position", max(goal.min, min(goal.max, self.mem.get("goal_position") - shift))
        )

    def refresh(self) -> None:
        """Write the present registers into the table (before a read)."""
        if self.version != self.mem.version:
            self.thermal.release()
            self._load()
            self.version = self.mem.version
        thermal = self.thermal
        if thermal.held_steps:
            thermal.settle()
        cfg, rng, joint = self.config, self.rng, self.joint
        velocity = round(joint.velocity() / self.v_scale)
        moving = abs(velocity) > self.moving_threshold or self.profiling
        if cfg.current_noise_a and cfg.voltage_noise_v:  # both draws in one call, same order
            normal_a, normal_v = rng.standard_normal(out=self._normals).tolist()
            noise_a, noise_v = cfg.current_noise_a * normal_a, cfg.voltage_noise_v * normal_v
        else:
            noise_a = cfg.current_noise_a * rng.standard_normal() if cfg.current_noise_a else 0.0
            noise_v = cfg.voltage_noise_v * rng.standard_normal() if cfg.voltage_noise_v else 0.0
        data = self.mem.data
        homing_unpack, homing_at = self._homing
        position = round(joint.position() / self.tick_rad)
        position += homing_unpack(data, homing_at)[0] - self.turn_offset_ticks
        current = round((self.current_a + noise_a) / self.i_scale)
        volts = round((thermal.voltage_v + noise_v) * 10.0)
        temperature = round(thermal._temperature_c)
        moved = int(moving)
        lo_p, hi_p, lo_v, hi_v, lo_c, hi_c, lo_u, hi_u, lo_t, hi_t, lo_m, hi_m = self._bounds
        if not lo_p <= position <= hi_p:
            position = lo_p if position < lo_p else hi_p
        if not lo_v <= velocity <= hi_v:
            velocity = lo_v if velocity < lo_v else hi_v
        if not lo_c <= current <= hi_c:
            current = lo_c if current < lo_c else hi_c
        if not lo_u <= volts <= hi_u:
            volts = lo_u if volts < lo_u else hi_u
        if not lo_t <= temperature <= hi_t:
            temperature = lo_t if temperature < lo_t else hi_t
        if not lo_m <= moved <= hi_m:
            moved = lo_m if moved < lo_m else hi_m
        if self._block is not None:
            pack, at = self._block
            pack(data, at, moved, position, velocity, current, volts, temperature)
        else:
            values = (position, velocity, current, volts, temperature, moved)
            for (pack, address, _, _), value in zip(self._present_base, values, strict=True):
                pack(data, address, value)
        if self._present:
            self._refresh_extras(data, moving)

    def _refresh_extras(self, data: bytearray, moving: bool) -> None:
        """The present registers only some models have (P series)."""
        duty = self.current_a / self.i_limit if self.i_limit else 0.0
        values = {
            "realtime_tick": int(self.time_s * 1000.0) % 32768,
            "moving_status": (2 if self.profiling else 0) | (0 if moving else 1),
            "present_pwm": round(duty * self.pwm_limit),
            "velocity_trajectory": round(self.ref_rad_s / self.v_scale),
            "position_trajectory": round(self.ref_rad / self.tick_rad)
            + self.homing
            - self.turn_offset_ticks,
        }
        for name, pack, address, low, high in self._present:
            pack(data, address, max(low, min(high, values[name])))
