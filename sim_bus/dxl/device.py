"""One emulated DYNAMIXEL motor: control table, instruction semantics, motor model.

A :class:`Device` executes the instructions addressed to it (the chain decides who is
addressed, whether a reply goes out and in which order) and returns an :class:`Outcome`:
the ERR byte of its status (error number 1..7, with the alert bit 0x80 while Hardware Error
Status is non-zero) and the reply data. Rules beyond the table checks of
:mod:`sim_bus.dxl.memory`:

* Reg Write checks and stores one pending write (Registered Instruction = 1); Action executes
  it (checked again) and clears it; Action with nothing pending is an Instruction Error.
* Reboot: RAM back to its initial values (torque off, Status Return Level 2...), Hardware
  Error Status and the pending write cleared, Goal Position = Present Position. EEPROM kept.
* Factory Reset 0xFF / 0x01 / 0x02: EEPROM to the table's initial values (keeping the ID, or
  the ID and the Baud Rate), then reboot. (The chain refuses 0xFF on broadcast.)
* Clear (multi-turn reset, ``01 44 58 4C 22``): Result Fail while moving; other parameters are
  a Data Range Error; Instruction Error if ``supports_clear`` is off.
* Control Table Backup (P series): store / restore the EEPROM area; Result Fail with torque on
  or (restore) without a stored backup; restore reboots. PRO-R: Instruction Error.
* Hardware errors (injected, or detected: overheating, input voltage) are latched in Hardware
  Error Status until Reboot; bits enabled in Shutdown drop the torque, and Torque Enable = 1 is
  then refused with Result Fail (a choice: the manual only says "recover by Reboot").
* A write to ID or Baud Rate takes effect at once; the reply still carries the old ID.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from protocol import tables
from protocol.dxl import ErrorNumber, FactoryResetOption
from protocol.dxl.constants import CLEAR_MULTI_TURN_PARAMS
from protocol.tables import Model
from sim_bus.dxl.config import DeviceConfig
from sim_bus.dxl.errors import DxlSimError
from sim_bus.dxl.fastpath import status_bytes
from sim_bus.dxl.joint_model import JointModel, JointModelConfig, default_joint_config
from sim_bus.dxl.memory import OK, ControlMemory, Slot
from sim_bus.dxl.motor import MotorModel
from sim_bus.joint import Joint

ALERT = 0x80


@dataclass(frozen=True, slots=True)
class Outcome:
    """What a device answers: the whole ERR byte and the data bytes."""

    error: int
    data: bytes = b""


_DONE = Outcome(OK)
_ALERT = Outcome(ALERT)


def gear_ratio_of(model: Model) -> float:
    """The model's gear ratio (or its documented assumption); DxlSimError if unknown."""
    ratio = model.gear_ratio or model.assumed_value("gear_ratio")
    if ratio is None:
        raise DxlSimError(f"model {model.name}: gear ratio unknown; give a JointModelConfig")
    return ratio


class Device:
    """An emulated motor with ID ``dxl_id`` (see the module docstring).

    ``joint``: what the motor drives (a physics-plant joint); by default the motor owns and
    integrates a :class:`JointModel` built from ``joint_config``. ``baud_bps`` and
    ``return_delay_raw`` set the Baud Rate and Return Delay Time registers as a configured
    robot has them (the factory values stay the table's). ``rng`` draws the sensor noise.
    """

    def __init__(
        self,
        model: Model | str,
        dxl_id: int,
        *,
        config: DeviceConfig | None = None,
        joint: Joint | None = None,
        joint_config: JointModelConfig | None = None,
        rng: np.random.Generator | None = None,
        baud_bps: int = 1_000_000,
        return_delay_raw: int | None = None,
    ) -> None:
        self.model = tables.model(model) if isinstance(model, str) else model
        self.config = config or DeviceConfig()
        family = self.model.family
        self.memory = ControlMemory(
            self.model,
            firmware=self.config.firmware(family),
            undefined_read=self.config.undefined_read,
        )
        self._configure(dxl_id, baud_bps, return_delay_raw)
        owns = joint is None
        if joint is None:
            ratio = gear_ratio_of(self.model)
            joint = JointModel(joint_config or default_joint_config(self.model.name, ratio))
        self.joint = joint
        self.motor = MotorModel(
            self.memory, self.config, joint, rng or np.random.default_rng(dxl_id), owns_joint=owns
        )
        self.fast_read = self.config.fast_read(family)
        self.backup_supported = self.config.backup(family)
        self._step_ns = round(1e9 / self.config.control_rate_hz)
        self._step_s = self._step_ns * 1e-9
        # advance(dt) with this dt and nothing pending is exactly one step (the lockstep case)
        self._one_step_s = self._step_s if round(self._step_s * 1e9) == self._step_ns else -1.0
        self._advance_ns: tuple[float, int] = (0.0, 0)  # last dt_s and its ns (advance)
        memory = self.memory
        self._at = tuple(
            memory.byte_address(n)
            for n in ("hardware_error_status", "torque_enable", "operating_mode", "shutdown")
        )
        if None in self._at:
            raise DxlSimError(f"model {self.model.name}: status registers are not single bytes")
        self._srl_at = memory.byte_address("status_return_level")
        self._loop_resets = frozenset(("torque_enable", "operating_mode"))
        self._pending_ns = 0
        self._registered: tuple[int, bytes] | None = None
        self._backup: bytes | None = None
        self.boot()

    def _configure(self, dxl_id: int, baud_bps: int, return_delay_raw: int | None) -> None:
        if not 0 <= dxl_id <= 252:
            raise DxlSimError(f"model {self.model.name}: ID {dxl_id} outside 0..252")
        try:
            baud_value = self.model.baud_value(baud_bps)
        except LookupError as exc:
            raise DxlSimError(str(exc)) from None
        self.memory.set("id", dxl_id)
        self.memory.set("baud_rate", baud_value)
        if return_delay_raw is not None:
            if not self.memory.item("return_delay_time").in_range(return_delay_raw):
                raise DxlSimError(f"ID {dxl_id}: Return Delay Time {return_delay_raw} out of range")
            self.memory.set("return_delay_time", return_delay_raw)

    # --- state seen by the chain ------------------------------------------------------
    @property
    def dxl_id(self) -> int:
        """The ID register (address 7)."""
        return self.memory.data[7]

    @property
    def baud_bps(self) -> int | None:
        """The bit rate the Baud Rate register selects (``None`` if undefined)."""
        return self.model.baud_bps(self.memory.data[8])

    @property
    def return_delay_s(self) -> float:
        """Return Delay Time [s] (2 us per LSB) plus the configured turnaround."""
        return self.memory.data[9] * 2e-6 + self.config.turnaround_s

    @property
    def status_return_level(self) -> int:
        if self._srl_at is None:
            return self.memory.get("status_return_level")
        return self.memory.data[self._srl_at]

    @property
    def hardware_error_status(self) -> int:
        return self.memory.data[self._at[0]]

    @property
    def torque_on(self) -> bool:
        return self.memory.data[self._at[1]] == 1

    def status(self, error: int = OK, data: bytes = b"") -> Outcome:
        """An outcome with the alert bit added while a hardware error is latched."""
        if self.memory.data[self._at[0]]:
            return Outcome(error | ALERT, data)
        if error == OK and not data:
            return _DONE
        return Outcome(error, data)

    def attach_joint(self, joint: Joint) -> None:
        """Drive ``joint`` (e.g. a physics-plant joint, integrated by the plant) from now on."""
        self.joint = joint
        self.motor.joint = joint
        self.motor.owns_joint = False
        self.motor.reset_loops()

    # --- time ---------------------------------------------------------------------------
    def advance(self, dt_s: float) -> None:
        """Run the motor (and its own joint) for ``dt_s`` [s] in whole control steps."""
        motor = self.motor
        if dt_s == self._one_step_s and not self._pending_ns:  # one step (the lockstep case)
            thermal = motor.thermal
            if (dt_s == thermal.held_dt_s and motor.version == self.memory.version
                    and motor.holds_at_speed()):
                motor.joint.apply_torque(motor.held_torque)  # MotorModel.step's held step
                thermal.held_steps += 1
                return
            steps = 1
        else:
            last_s, last_ns = self._advance_ns
            if dt_s != last_s:
                last_ns = round(dt_s * 1e9)
                self._advance_ns = (dt_s, last_ns)
            steps, self._pending_ns = divmod(self._pending_ns + last_ns, self._step_ns)
        dt = self._step_s
        for _ in range(steps):
            detected = motor.step(dt)
            if detected and detected & ~self.memory.data[self._at[0]]:
                self.raise_hardware_error(detected)

    def raise_hardware_error(self, bits: int) -> None:
        """Latch ``bits`` in Hardware Error Status; shutdown bits drop the torque."""
        status = self.hardware_error_status | (bits & 0xFF)
        self.memory.set("hardware_error_status", status)
        if status & self.memory.get("shutdown"):
            self.memory.set("torque_enable", 0)
            self.motor.reset_loops()

    def boot(self) -> None:
        """Power-on / Reboot state (see the module docstring)."""
        self.memory.reset("RAM")
        self._registered = None
        self.motor.reset_loops()
        goal = self.memory.item("goal_position")
        self.memory.set("goal_position", max(goal.min, min(goal.max, self.motor.position_ticks())))
        if self.memory.has("backup_ready"):
            self.memory.set("backup_ready", int(self._backup is not None))

    # --- instructions -------------------------------------------------------------------
    def ping(self) -> Outcome:
        """Model number (2 bytes, little-endian) and firmware version."""
        return self.status(OK, bytes(self.memory.data[0:2]) + bytes(self.memory.data[6:7]))

    def read(self, address: int, length: int) -> Outcome:
        """Read (0x02): present registers refreshed first, then the table rules."""
        self.motor.refresh()
        error, data = self.memory.read(address, length)
        return self.status(error, data)

    def read_reply(self, address: int, length: int, reply_id: int) -> bytes | None:
        """:meth:`read`, then its status packet from ``reply_id`` as :meth:`Chain.send`
        builds it without faults; ``None`` when Status Return Level 0 keeps it silent."""
        self.motor.refresh()
        memory = self.memory
        error, data = memory.read(address, length)
        mem, srl_at = memory.data, self._srl_at
        if (mem[srl_at] if srl_at is not None else self.status_return_level) < 1:
            return None
        if mem[self._at[0]]:
            error |= ALERT
        return status_bytes(reply_id, error, data)

    def _plan(self, address: int, data: bytes) -> tuple[int, list]:
        memory = self.memory
        hes_at, torque_at, mode_at, shutdown_at = self._at
        error, plan = memory.plan_write(
            address,
            data,
            torque_on=memory.data[torque_at] == 1,
            position_limited=memory.data[mode_at] == 3,
        )
        if error:
            return error, plan
        shutdown = memory.data[hes_at] & memory.data[shutdown_at]
        if shutdown and any(it.name == "torque_enable" and v == 1 for it, v in plan):
            return ErrorNumber.RESULT_FAIL, []
        return OK, plan

    def write(self, address: int, data: bytes) -> Outcome:
        """Write (0x03): checked as a whole (memory rules, shutdown latch), then stored."""
        memory = self.memory
        slot = memory.slots.get(address)
        if slot is not None and slot.size == len(data):
            return self._write_item(slot, data)
        error, plan = self._plan(address, data)
        if error:
            return self.status(error)
        before = memory.version
        memory.commit(plan)
        if len(plan) == 1:
            self.motor.note_write(plan[0][0].name, before)
        if any(it.name in self._loop_resets for it, _ in plan):
            self.motor.reset_loops()
        return self.status()

    def _write_item(self, slot: Slot, data: bytes) -> Outcome:
        """:meth:`write` of exactly one whole item (the Sync Write of goals): same rules."""
        memory = self.memory
        mem = memory.data
        hes_at, torque_at, mode_at, shutdown_at = self._at
        error, value = memory.check_item_write(
            slot, data, torque_on=mem[torque_at] == 1, position_limited=mem[mode_at] == 3
        )
        if error:
            return self.status(error)
        if value == 1 and slot.name == "torque_enable" and mem[hes_at] & mem[shutdown_at]:
            return self.status(ErrorNumber.RESULT_FAIL)
        before = memory.version
        slot.pack(mem, slot.address, value)  # stored, a new memory version
        memory.version = before + 1
        self.motor.note_write(slot.name, before, value)
        if slot.name in self._loop_resets:
            self.motor.reset_loops()
        return _ALERT if mem[hes_at] else _DONE

    def reg_write(self, address: int, data: bytes) -> Outcome:
        """Reg Write (0x04): checked now, stored for the next Action."""
        error, _ = self._plan(address, data)
        if error:
            return self.status(error)
        self._registered = (address, bytes(data))
        self.memory.set("registered_instruction", 1)
        return self.status()

    def action(self) -> Outcome:
        """Action (0x05): execute the registered write."""
        if self._registered is None:
            return self.status(ErrorNumber.INSTRUCTION)
        address, data = self._registered
        self._registered = None
        self.memory.set("registered_instruction", 0)
        return self.write(address, data)

    def reboot(self) -> Outcome:
        """Reboot (0x08): clear Hardware Error Status, then the power-on state."""
        self.memory.set("hardware_error_status", 0)
        self.boot()
        return self.status()

    def factory_reset(self, option: int) -> Outcome:
        """Factory Reset (0x06) with option 0xFF, 0x01 or 0x02, then reboot."""
        keep = {FactoryResetOption.ALL: (), FactoryResetOption.ALL_EXCEPT_ID: ("id",)}
        names = keep.get(FactoryResetOption(option), ("id", "baud_rate"))
        self.memory.reset("EEPROM", frozenset(names))
        return self.reboot()

    def clear(self, params: bytes) -> Outcome:
        """Clear (0x10): reset the multi-turn count (only the defined parameters)."""
        if not self.config.supports_clear:
            return self.status(ErrorNumber.INSTRUCTION)
        if params != CLEAR_MULTI_TURN_PARAMS:
            return self.status(ErrorNumber.DATA_RANGE)
        self.motor.refresh()
        if self.memory.get("moving"):
            return self.status(ErrorNumber.RESULT_FAIL)
        self.motor.clear_turns()
        return self.status()

    def backup(self, restore: bool) -> Outcome:
        """Control Table Backup (0x20): store, or restore and reboot."""
        if not self.backup_supported:
            return self.status(ErrorNumber.INSTRUCTION)
        if self.torque_on or (restore and self._backup is None):
            return self.status(ErrorNumber.RESULT_FAIL)
        eeprom = [it for it in self.model.table if it.eeprom and it.writable]
        if not restore:
            self._backup = bytes(self.memory.data)
            self.memory.set("backup_ready", 1)
            return self.status()
        saved = self._backup or b""
        for it in eeprom:
            self.memory.data[it.address : it.end] = saved[it.address : it.end]
        return self.reboot()

    def __repr__(self) -> str:
        return f"Device({self.model.name!r}, id={self.dxl_id})"
