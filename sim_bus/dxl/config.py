"""Configuration of an emulated DYNAMIXEL motor: frozen dataclasses with SI defaults.

Everything the sources leave open (dynamixel.md marks it [?]) is a field here, with the choice
this emulator makes by default and why:

* ``undefined_read`` — a Read touching undefined bytes inside the table (PRO-R 619..620, the
  gap inside the 611..622 block that every PRO-R driver reads): ``"zeros"`` (default) returns
  0 for those bytes; ``"access_error"`` answers Access Error without data. A Read past the end
  of the table is always an Access Error, a Write touching an undefined byte always one.
* ``fast_read_unsupported`` — what a motor without Fast Sync/Bulk Read (PRO-R) does with one:
  ``"silence"`` (default: the instruction is broadcast and unknown to it, so it answers
  nothing) or ``"instruction_error"`` (each listed such motor answers an ordinary status with
  ERR 0x02, in list order). ``supports_fast_read`` / ``supports_backup`` default to the
  family: the P series and PRO(A) have both, PRO-R neither.
* ``reply_to_bad_crc`` — a unicast instruction with a wrong CRC is answered with CRC Error
  (0x03, default) or ignored.
* Position/velocity loop gain scaling (:class:`LoopScaling`): the manuals do not say how the
  gain registers map to physical gains. Assumed, per family, so that the default gains give a
  stable, stiff loop (velocity-loop bandwidth about 150 rad/s on an H54-200 joint with the
  default joint model, position loop about 32 1/s).
* Torque from current: ``tau = Kt * efficiency * i``; Kt is the table's estimate (spec
  continuous torque / continuous current, which already contains the gear losses, hence
  ``gear_efficiency = 1.0`` by default; about +-50 %, dynamixel.md 3.5).
* ``speed_torque_limit`` — the supply voltage against the back-EMF: with it, the coil current
  is also kept inside the model's speed-torque line at the joint's speed
  (:mod:`protocol.tables.speed_torque`; an H54 gives no torque toward the motion past its
  33 rpm no-load speed). Off in this default, because the bare emulator serves every model
  and a model without the line in its table cannot be emulated with it on; the simulated
  robot turns it on (:data:`sim_bus.robot.config.ROBOT_MOTORS`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from sim_bus.dxl.errors import DxlSimError

UndefinedRead = Literal["zeros", "access_error"]
FastReadUnsupported = Literal["silence", "instruction_error"]


@dataclass(frozen=True)
class LoopScaling:
    """SI gain per register LSB of the emulated cascade (an assumption, see the module).

    Position loop (velocity setpoint from position error): ``position_p`` [1/s per LSB],
    ``position_i`` [1/s^2 per LSB], ``position_d`` [dimensionless per LSB, on the measured
    velocity]. Velocity loop (coil current from velocity error): ``velocity_p`` [A s/rad per
    LSB], ``velocity_i`` [A/rad per LSB].
    """

    position_p: float
    position_i: float
    position_d: float
    velocity_p: float
    velocity_i: float


#: PRO-R: Position P 32 -> 32 1/s; Velocity P 399 -> 24.9 A s/rad; Velocity I 14 -> 448 A/rad.
PRO_R_SCALING = LoopScaling(1.0, 0.0, 0.0, 1.0 / 16.0, 32.0)
#: P series: Position P 314 -> 31.4 1/s; Velocity P 6153 -> 24.0 A s/rad; I 2209 -> 276 A/rad.
P_SERIES_SCALING = LoopScaling(0.1, 0.001, 0.001, 1.0 / 256.0, 1.0 / 8.0)

#: Firmware Version byte reported when none is configured (illustrative; P series >= 12 is
#: the first firmware with Fast Sync Read, dynamixel.md 1.5).
DEFAULT_FIRMWARE = {"pro_r": 26, "p_series": 12}


@dataclass(frozen=True)
class DeviceConfig:
    """How one emulated motor behaves (SI units; see the module docstring for the choices).

    Electrical and thermal model: coil current noise ``current_noise_a`` [A, 1 sigma] on
    Present Current; input voltage ``supply_voltage_v`` [V] minus ``supply_resistance_ohm``
    [ohm] times the current, plus ``voltage_noise_v`` [V]; temperature first order,
    ``dT/dt = (ambient + heating_c_per_a2 * i^2 - T) / thermal_time_constant_s`` (default:
    +50 degC steady at 9.3 A, the H54-200 continuous current; an estimate). The control loop
    and the owned joint model run at ``control_rate_hz`` [Hz]. ``turnaround_s`` [s] is added
    before the Return Delay Time of each reply (unmeasured on PRO; 0 by default).
    """

    undefined_read: UndefinedRead = "zeros"
    fast_read_unsupported: FastReadUnsupported = "silence"
    supports_fast_read: bool | None = None
    supports_backup: bool | None = None
    supports_clear: bool = True
    reply_to_bad_crc: bool = True
    firmware_version: int | None = None
    control_rate_hz: float = 1000.0
    torque_constant_nm_per_a: float | None = None
    gear_efficiency: float = 1.0
    loop_scaling: LoopScaling | None = None
    current_noise_a: float = 0.016
    voltage_noise_v: float = 0.05
    supply_voltage_v: float = 24.0
    supply_resistance_ohm: float = 0.05
    ambient_temperature_c: float = 25.0
    thermal_time_constant_s: float = 600.0
    heating_c_per_a2: float = 0.58
    turnaround_s: float = 0.0
    speed_torque_limit: bool = False

    def __post_init__(self) -> None:
        positive = ("control_rate_hz", "thermal_time_constant_s")
        bad = [name for name in positive if not getattr(self, name) > 0.0]
        bad += [
            n
            for n in ("current_noise_a", "voltage_noise_v", "turnaround_s")
            if getattr(self, n) < 0
        ]
        if not 0.0 < self.gear_efficiency <= 1.0:
            bad.append("gear_efficiency")
        if self.undefined_read not in ("zeros", "access_error"):
            bad.append("undefined_read")
        if self.fast_read_unsupported not in ("silence", "instruction_error"):
            bad.append("fast_read_unsupported")
        if bad:
            values = ", ".join(f"{name}={getattr(self, name)!r}" for name in bad)
            raise DxlSimError(f"DeviceConfig: invalid {values}")

    def fast_read(self, family: str) -> bool:
        """Whether a motor of ``family`` answers Fast Sync/Bulk Read."""
        return family != "pro_r" if self.supports_fast_read is None else self.supports_fast_read

    def backup(self, family: str) -> bool:
        """Whether a motor of ``family`` supports Control Table Backup (0x20)."""
        return family != "pro_r" if self.supports_backup is None else self.supports_backup

    def firmware(self, family: str) -> int:
        """The Firmware Version byte (address 6)."""
        if self.firmware_version is not None:
            return self.firmware_version
        return DEFAULT_FIRMWARE.get(family, 1)

    def scaling(self, family: str) -> LoopScaling:
        """Gain scaling of the emulated loops."""
        if self.loop_scaling is not None:
            return self.loop_scaling
        return PRO_R_SCALING if family == "pro_r" else P_SERIES_SCALING
