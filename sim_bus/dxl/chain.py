"""A multi-drop RS-485 chain of emulated motors: bytes in, reply bytes out.

:meth:`Chain.process` feeds the host's bytes to the protocol's stream parser (lenient about
the Python SDK's unstuffed instruction bodies) and executes each complete instruction:

* Unicast instructions go to the motor(s) with that ID that hear the bus (connected, and Baud
  Rate register = the chain's baud rate); replies follow Status Return Level (0: Ping only,
  1: Ping and reads, 2: everything).
* Broadcast (0xFE): every motor executes; only Ping (ascending ID order) and the group reads
  are answered. Factory Reset 0xFF on broadcast is refused (nobody executes it).
* Sync/Bulk Read: one status per listed motor, strictly in list order; a missing, silent or
  dropped motor stalls every motor after it (DynamixelSDK#364). Fast reads: see
  :mod:`sim_bus.dxl.reads`.
* Malformed parameters or an unknown instruction: Instruction Error (unicast only); a bad CRC:
  CRC Error if the motor's ``reply_to_bad_crc`` (unicast only), else silence.

Every instruction leaves a :class:`sim_bus.dxl.wire.Transaction` with its simulated wire time
(``last_transaction``, ``wire_time_total_s``, ``transaction_count``). Faults come from
``chain.faults`` (:class:`sim_bus.dxl.faults.FaultInjector`). Not thread-safe.

Hot path (:mod:`sim_bus.dxl.fastpath`): well-formed instruction bytes are split without the
general parser, the decoded read instructions of recent packets are kept by their bytes, and
the motors that hear the bus are kept until an ID, a Baud Rate, the plugged set or the chain's
baud rate changes; the results are those of the general code.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from protocol.dxl import (
    BROADCAST_ID,
    Action,
    BulkRead,
    BulkWrite,
    Clear,
    ControlTableBackup,
    Discard,
    DiscardReason,
    ErrorNumber,
    FactoryReset,
    FactoryResetOption,
    MalformedPacketError,
    Packet,
    Ping,
    Read,
    Reboot,
    RegWrite,
    SyncRead,
    SyncWrite,
    Write,
)
from sim_bus.dxl import reads
from sim_bus.dxl.device import Device, Outcome
from sim_bus.dxl.errors import DxlSimError, UnknownMotorError
from sim_bus.dxl.fastpath import ChainParser, decode_command, status_bytes
from sim_bus.dxl.faults import FaultDecision, FaultInjector
from sim_bus.dxl.wire import Transaction, WireClock
from sim_bus.joint import Joint

#: Reply classes for Status Return Level: the lowest level at which each is answered.
PING, READ, OTHER = 0, 1, 2
#: Instructions whose decoded form is kept by their bytes (a master repeats them every cycle).
_REPEATED = frozenset((0x01, 0x02, 0x82, 0x8A, 0x92, 0x9A))


class Chain:
    """Motors on one RS-485 bus at ``baud_bps`` (see the module docstring)."""

    def __init__(
        self,
        devices: Iterable[Device] = (),
        *,
        baud_bps: int = 1_000_000,
        faults: FaultInjector | None = None,
        fast_delay_compounds: bool = False,
        name: str = "chain",
    ) -> None:
        self.devices: list[Device] = []
        self.baud_bps = baud_bps
        self.faults = faults or FaultInjector(0)
        self.fast_delay_compounds = fast_delay_compounds
        self.name = name
        self.parser = ChainParser()
        self.unplugged: set[int] = set()
        self._hearing_cache: dict[int, list[Device]] = {}
        self._hearing_entries: list[tuple[Device, bytearray, int, int]] = []
        self._hearing_state: tuple[int, frozenset[int]] = (-1, frozenset())
        self.last_transaction: Transaction | None = None
        self.transaction_count = 0
        self.wire_time_total_s = 0.0
        self.discards: list[Discard] = []
        for device in devices:
            self.add(device)

    # --- motors -------------------------------------------------------------------------
    def add(self, device: Device) -> Device:
        """Plug ``device`` into the chain (IDs must be unique when added)."""
        if any(d.dxl_id == device.dxl_id for d in self.devices):
            raise DxlSimError(f"{self.name}: ID {device.dxl_id} is already on the chain")
        self.devices.append(device)
        return device

    def device(self, dxl_id: int) -> Device:
        """The motor whose ID register is ``dxl_id`` (connected or not)."""
        for device in self.devices:
            if device.dxl_id == dxl_id:
                return device
        raise UnknownMotorError(f"{self.name}: no motor with ID {dxl_id} (IDs {self.ids()})")

    def ids(self) -> list[int]:
        return [d.dxl_id for d in self.devices]

    def remove_motor(self, dxl_id: int) -> None:
        """Unplug a motor: it hears and answers nothing (its physics keeps running)."""
        self.unplugged.add(id(self.device(dxl_id)))

    def restore_motor(self, dxl_id: int) -> None:
        """Plug an unplugged motor back in."""
        self.unplugged.discard(id(self.device(dxl_id)))

    def attach_joint(self, dxl_id: int, joint: Joint) -> None:
        """Make motor ``dxl_id`` drive ``joint`` (a physics-plant joint) from now on."""
        self.device(dxl_id).attach_joint(joint)

    def advance(self, dt_s: float) -> None:
        """Run every motor's loops (and own joints) for ``dt_s`` [s]."""
        for device in self.devices:
            device.advance(dt_s)

    # --- bytes --------------------------------------------------------------------------
    def receive(self, data: bytes | bytearray | memoryview) -> bytes:
        """Execute what ``data`` completes; the reply bytes in wire order."""
        return b"".join(r.data for tx in self.process(data) for r in tx.replies)

    def process(self, data: bytes | bytearray | memoryview) -> list[Transaction]:
        """Execute what ``data`` completes; one transaction per instruction."""
        done = []
        for item in self.parser.feed(data):
            if isinstance(item, Discard):
                tx = self._discarded(item)
            elif isinstance(item, Packet) and not item.is_status:
                tx = self._execute(item)
            else:
                continue  # status packets on the bus are other devices' replies
            if tx is not None:
                done.append(tx)
                self.last_transaction = tx
                self.transaction_count += 1
                self.wire_time_total_s += tx.duration_s
        return done

    def flush(self) -> None:
        """The line went idle (inter-byte timeout): drop any partial packet."""
        self.discards += [d for d in self.parser.flush() if isinstance(d, Discard)]

    # --- execution ----------------------------------------------------------------------
    def listeners(self) -> dict[int, list[Device]]:
        """Motors that hear the bus now, by ID."""
        return {dxl_id: list(devices) for dxl_id, devices in self._hearing().items()}

    def _hearing(self) -> dict[int, list[Device]]:
        """:meth:`listeners`, kept while nothing it depends on changed (do not modify it)."""
        entries, devices = self._hearing_entries, self.devices
        if len(entries) == len(devices) and self._hearing_state == (
            self.baud_bps,
            self.unplugged,
        ):
            for device, (known, data, dxl_id, baud) in zip(devices, entries, strict=True):
                if device is not known or data[7] != dxl_id or data[8] != baud:
                    break
            else:
                return self._hearing_cache
        out: dict[int, list[Device]] = {}
        for device in devices:
            if id(device) not in self.unplugged and device.baud_bps == self.baud_bps:
                out.setdefault(device.dxl_id, []).append(device)
        self._hearing_cache = out
        self._hearing_entries = [
            (d, d.memory.data, d.memory.data[7], d.memory.data[8]) for d in devices
        ]
        self._hearing_state = (self.baud_bps, frozenset(self.unplugged))
        return out

    def decide(self, device: Device) -> FaultDecision:
        """This transaction's faults for ``device``; latches injected hardware errors."""
        decision = self.faults.decide(device.dxl_id)
        if decision.hardware_bits and not decision.absent:
            device.raise_hardware_error(decision.hardware_bits)
        return decision

    def send(
        self,
        wire: WireClock,
        device: Device,
        reply_id: int,
        outcome: Outcome,
        decision: FaultDecision,
        kind: int,
    ) -> bool:
        """Put ``device``'s status on the wire unless its level or a fault forbids it."""
        if kind > PING and device.status_return_level < kind:
            return False
        if decision.drop:
            return False
        data = status_bytes(reply_id, outcome.error, outcome.data)
        if decision.corrupt:
            data = self.faults.corrupt(data)
        wire.reply(reply_id, data, device.return_delay_s + decision.delay_s)
        return True

    def _discarded(self, item: Discard) -> Transaction | None:
        self.discards.append(item)
        if item.reason is not DiscardReason.CRC_MISMATCH or len(item.raw) < 8:
            return None
        wire = WireClock(len(item.raw), self.baud_bps)
        dxl_id = item.raw[4]
        for device in self._hearing().get(dxl_id, []) if dxl_id != BROADCAST_ID else []:
            decision = self.decide(device)
            if device.config.reply_to_bad_crc and not decision.absent:
                outcome = device.status(ErrorNumber.CRC)
                self.send(wire, device, dxl_id, outcome, decision, OTHER)
        return Transaction(item.raw[7], dxl_id, len(item.raw), tuple(wire.replies), wire.now_s)

    def _execute(self, packet: Packet) -> Transaction:
        wire = WireClock(len(packet.raw), self.baud_bps)
        known = self.parser.known.get(packet.raw)
        try:
            if known is not None:
                command = known[1]  # a function of the bytes alone
            else:
                command = decode_command(packet)
                if packet.instruction in _REPEATED:
                    self.parser.remember(packet, command)
        except MalformedPacketError:
            self._each(packet.dxl_id, wire, lambda d: d.status(ErrorNumber.INSTRUCTION), OTHER)
        else:
            self._dispatch(command, packet.dxl_id, wire)
        return Transaction(
            packet.instruction, packet.dxl_id, len(packet.raw), tuple(wire.replies), wire.now_s
        )

    def _each(
        self, dxl_id: int, wire: WireClock, run: Callable[[Device], Outcome], kind: int
    ) -> None:
        """Run ``run(device) -> Outcome`` on the addressed motors; unicast ones reply."""
        listening = self._hearing()
        if dxl_id == BROADCAST_ID:
            targets = [d for i in sorted(listening) for d in listening[i]]
        else:
            targets = listening.get(dxl_id, [])
        for device in targets:
            decision = self.decide(device)
            if decision.absent:
                continue
            outcome = run(device)
            if dxl_id != BROADCAST_ID or kind == PING:
                self.send(
                    wire, device, device.dxl_id if kind == PING else dxl_id, outcome, decision, kind
                )

    def _dispatch(self, command: object, dxl_id: int, wire: WireClock) -> None:
        kind = type(command)
        if kind is SyncWrite:  # the cycle's instructions first
            reads.sync_write(self, command.address, command.items)  # type: ignore[attr-defined]
            return
        if kind is SyncRead and not command.fast:  # type: ignore[attr-defined]
            reads.sync_read(self, wire, command)  # type: ignore[arg-type]
            return
        each = self._each
        match command:
            case Ping():
                each(dxl_id, wire, Device.ping, PING)
            case Read(address=address, length=length):
                each(dxl_id, wire, lambda d: d.read(address, length), READ)
            case Write(address=address, data=data):
                each(dxl_id, wire, lambda d: d.write(address, data), OTHER)
            case RegWrite(address=address, data=data):
                each(dxl_id, wire, lambda d: d.reg_write(address, data), OTHER)
            case Action():
                each(dxl_id, wire, Device.action, OTHER)
            case Reboot():
                each(dxl_id, wire, Device.reboot, OTHER)
            case FactoryReset(option=option):
                if not (dxl_id == BROADCAST_ID and option == FactoryResetOption.ALL):
                    each(dxl_id, wire, lambda d: d.factory_reset(option), OTHER)
            case Clear(params=params):
                each(dxl_id, wire, lambda d: d.clear(params), OTHER)
            case ControlTableBackup(restore=restore):
                each(dxl_id, wire, lambda d: d.backup(restore), OTHER)
            case SyncWrite(address=address, items=items):
                reads.sync_write(self, address, items)
            case BulkWrite(items=items):
                reads.group_write(self, list(items))
            case SyncRead(address=address, length=length, ids=ids, fast=fast):
                reads.group_read(self, wire, [(i, address, length) for i in ids], fast)
            case BulkRead(items=items, fast=fast):
                reads.group_read(self, wire, list(items), fast)
