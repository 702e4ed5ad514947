"""Start-up of one chain: ping, verify, configure, read back; every problem is collected.

Per motor of the chain's layout, with the synchronous :class:`firmware_py.bus.DxlClient`:

1. ping: it must answer, with the model number the robot description expects;
2. unless read-only: torque off, then Return Delay Time, Operating Mode 0 (torque / current
   control on PRO-R and P series), Torque Limit / Current Limit, Min/Max Position Limit and,
   for the indirect read block, Indirect Address 1..n (all EEPROM, hence torque off first);
3. read everything back and compare; Hardware Error Status must be 0; the Baud Rate register
   of every motor must select the chain's rate.

An exchange that gets no reply or a corrupt one is tried ``startup_attempts`` times (a noisy
line should not need a restart). Nothing raises on a single motor: each failure becomes a
:class:`MotorProblem` and the caller
refuses to start with all of them (:class:`~firmware_py.busmaster.errors.StartupError`).
Torque is never enabled here (that is the READY -> STAND transition).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TypeVar

from firmware_py.bus import BusError, CorruptReplyError, DxlClient, NoReplyError, ReplyTiming
from firmware_py.busmaster.config import BusMasterConfig
from firmware_py.busmaster.errors import MotorProblem
from firmware_py.busmaster.layout import ChainLayout, MotorEntry
from protocol.tables import return_delay_raw_to_s, s_to_return_delay_raw
from protocol.transport import Transport

_T = TypeVar("_T")

#: Operating Mode of torque (PRO-R) / current (P series) control: the same value, 0.
CURRENT_MODE = 0
#: Baud rate assumed for start-up timeouts before the motors' register is read: the factory
#: default 57 600 bit/s, the slowest a configured chain plausibly runs at.
STARTUP_BAUD_BPS = 57_600
#: Return Delay Time assumed before it is read: the largest a PRO allows [s].
STARTUP_RETURN_DELAY_S = 508e-6


@dataclass
class ChainStart:
    """What start-up learned about one chain (problems listed separately)."""

    baud_bps: int | None = None
    return_delay_s: float = 0.0
    temperature_degc: dict[int, float] = field(default_factory=dict)
    retries: int = 0
    lines: list[str] = field(default_factory=list)


def startup_client(transport: Transport, config: BusMasterConfig) -> DxlClient:
    """The request/response client used for start-up and the verified shutdown."""
    timing = ReplyTiming(return_delay_s=STARTUP_RETURN_DELAY_S, margin_s=config.startup_margin_s)
    return DxlClient(transport, baud_bps=config.baud_bps or STARTUP_BAUD_BPS, timing=timing)


class _Checker:
    """Runs the steps for one chain and collects problems."""

    def __init__(self, layout: ChainLayout, client: DxlClient, config: BusMasterConfig) -> None:
        self.layout = layout
        self.client = client
        self.config = config
        self.problems: list[MotorProblem] = []
        self.result = ChainStart()
        self._scratch = bytearray(4096)

    def problem(self, motor: MotorEntry | None, what: str) -> None:
        dxl_id = None if motor is None else motor.dxl_id
        joint = "" if motor is None else motor.joint
        self.problems.append(MotorProblem(self.layout.name, dxl_id, joint, what))

    def retried(self, step: Callable[[], _T]) -> _T:
        """``step()``, again after a lost or corrupt reply, ``startup_attempts`` times in all.

        Before a retry the line is left to settle for one reply margin and then flushed: a
        late reply to the failed request must not be taken for the retry's.
        """
        for _ in range(self.config.startup_attempts - 1):
            try:
                return step()
            except (NoReplyError, CorruptReplyError):
                self.result.retries += 1
                self.settle()
        return step()

    def settle(self) -> None:
        """Swallow whatever arrives within one start-up reply margin, then flush the input."""
        transport = self.client.transport
        transport.read_into(self._scratch, len(self._scratch), self.config.startup_margin_s)
        transport.flush_input()

    def attempt(self, motor: MotorEntry, doing: str, step: Callable[[], object]) -> bool:
        """Run one exchange (retried); a bus error becomes a problem. True if it worked."""
        try:
            self.retried(step)
        except BusError as exc:
            self.problem(motor, f"{doing}: {exc}")
            return False
        return True

    def ping(self, motor: MotorEntry) -> bool:
        try:
            reply = self.retried(lambda: self.client.ping(motor.dxl_id))
        except BusError as exc:
            self.problem(motor, f"ping: {exc}")
            return False
        want = motor.model
        if reply.model_number != want.number:
            self.problem(
                motor,
                f"wrong model: the motor is {reply.model_name} (model number "
                f"{reply.model_number}), the description expects {want.name} ({want.number})",
            )
            return False
        self.client.set_model(motor.dxl_id, want)
        self.result.lines.append(
            f"ID {motor.dxl_id:3d} {motor.joint:22s} {want.name} firmware {reply.firmware_version}"
        )
        return True

    def expected(self, motor: MotorEntry) -> dict[str, int]:
        """The raw values start-up writes and then requires."""
        out = {
            "return_delay_time": s_to_return_delay_raw(self.config.return_delay_s),
            "operating_mode": CURRENT_MODE,
            self.layout.limit_item.name: motor.current_limit_raw,
        }
        if motor.position_limits_raw is not None:
            out["min_position_limit"], out["max_position_limit"] = motor.position_limits_raw
        return out

    def configure(self, motor: MotorEntry) -> None:
        c, i = self.client, motor.dxl_id
        if not self.attempt(motor, "torque off", lambda: c.torque(i, False)):
            return
        for name, raw in self.expected(motor).items():
            self.attempt(
                motor, f"writing {name} = {raw}", lambda n=name, r=raw: c.write_item_raw(i, n, r)
            )
        if self.layout.block.indirect:
            address, data = self.layout.block.indirect_setup()
            self.attempt(motor, "writing Indirect Address", lambda: c.write(i, address, data))

    def verify(self, motor: MotorEntry, read_only: bool) -> None:
        names = ["baud_rate", "return_delay_time", "torque_enable", "hardware_error_status"]
        names += ["present_temperature"] + ([] if read_only else list(self.expected(motor)))
        try:
            values = self.retried(lambda: self.client.read_items_raw(motor.dxl_id, names))
        except BusError as exc:
            self.problem(motor, f"reading back the settings: {exc}")
            return
        if not read_only:
            for name, want in self.expected(motor).items():
                if values[name] != want:
                    self.problem(motor, f"{name} reads back {values[name]}, wrote {want}")
        self.check_state(motor, values, read_only)
        if self.layout.block.indirect:
            self.check_indirect(motor, read_only)

    def check_state(self, motor: MotorEntry, values: dict[str, int], read_only: bool) -> None:
        model, r = motor.model, self.result
        bps = model.baud_bps(values["baud_rate"])
        want_bps = self.config.baud_bps or r.baud_bps or bps
        if bps is None or bps != want_bps:
            self.problem(
                motor,
                f"Baud Rate register {values['baud_rate']} selects {bps} bit/s, "
                f"the chain runs at {want_bps} bit/s",
            )
        elif r.baud_bps is None:
            r.baud_bps = bps
        hes = values["hardware_error_status"]
        if hes:
            names = ", ".join(model.hardware_errors(hes)) or "undefined bits"
            self.problem(motor, f"Hardware Error Status 0x{hes:02X} ({names}): reboot the motor")
        if values["torque_enable"]:
            why = "read-only never switches it off" if read_only else "after writing torque off"
            self.problem(motor, f"torque is on ({why})")
        r.return_delay_s = max(r.return_delay_s, return_delay_raw_to_s(values["return_delay_time"]))
        r.temperature_degc[motor.dxl_id] = model.to_si(
            "present_temperature", values["present_temperature"]
        )

    def check_indirect(self, motor: MotorEntry, read_only: bool) -> None:
        address, data = self.layout.block.indirect_setup()
        try:
            got = self.retried(lambda: self.client.read(motor.dxl_id, address, len(data)))
        except BusError as exc:
            self.problem(motor, f"reading Indirect Address: {exc}")
            return
        if got != data:
            hint = " (read-only: not written)" if read_only else ""
            self.problem(motor, f"Indirect Address 1.. does not map the present block{hint}")


def start_chain(
    layout: ChainLayout, client: DxlClient, config: BusMasterConfig, *, read_only: bool
) -> tuple[ChainStart, list[MotorProblem]]:
    """Run start-up on one chain (see the module docstring): its facts and its problems."""
    checker = _Checker(layout, client, config)
    for motor in layout.motors:
        if not checker.ping(motor):
            continue
        if not read_only:
            checker.configure(motor)
        checker.verify(motor, read_only)
    return checker.result, checker.problems
